"""Brain: translation of the position estimate, label readout, determinism, copy, learning."""

from __future__ import annotations

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.brain import EMOTIONAL_VALUES, Brain, BrainParams, WhereParams
from berenson.neural.saw import SAWParams
from berenson.vision.frontend import FrontEndParams

NEURON_PX = 320 / 60  # one where-neuron (5.33 px; 240 / 45 on y is the same)


def _toy_brain(params: BrainParams | None = None, labels=("a", "b")) -> Brain:
    b = Brain(params, labels)
    for _ in range(2):
        b.learn(IM.scene("cameraman", 160, 120), labels[0])
        b.learn(IM.scene("coins", 160, 120), labels[1])
    return b


def _same_answer(x, y) -> None:
    assert x.label == y.label and x.label_index == y.label_index
    assert x.position == y.position and x.activity == y.activity
    for f in ("competition", "competition_y", "points", "views", "point_labels", "point_values",
              "votes", "neurons", "feeling"):  # fmt: skip
        np.testing.assert_array_equal(getattr(x, f), getattr(y, f), err_msg=f)


def test_defaults_follow_the_seeds():
    p = BrainParams()
    assert p.model == "nm" and p.eps1 == 0.3 and p.neutral_factor == 1e-4
    assert Brain().labels == EMOTIONAL_VALUES == ("positive", "negative", "neutral", "surprise")


@pytest.mark.parametrize("kw,field", [({"model": "xm"}, "model"), ({"eps1": 0.0}, "eps1"),
                                      ({"neutral_factor": 2.0}, "neutral_factor"),
                                      ({"value_readout": "max"}, "value_readout"),
                                      ({"ambiguity_margin": -0.1}, "ambiguity_margin")])  # fmt: skip
def test_params_validated(kw, field):
    with pytest.raises(ValueError, match=field):
        BrainParams(**kw)


def test_view_size_must_match_saw_inputs():
    with pytest.raises(ValueError, match="n_inputs"):
        BrainParams(frontend=FrontEndParams(n_rings=10))


def test_labels_validated():
    with pytest.raises(ValueError):
        Brain(labels=())
    with pytest.raises(ValueError):
        Brain(labels=("a", "a"))
    with pytest.raises(ValueError, match="unknown label"):
        Brain(labels=("a", "b")).learn(IM.scene("coins", 160, 120), "c")


def test_params_dict_round_trip():
    p = BrainParams(model="om", eps1=0.6, where=WhereParams(normalisation_a=0.7))
    assert BrainParams.from_dict(p.to_dict()) == p
    with pytest.raises(TypeError):
        BrainParams.from_dict({**p.to_dict(), "bogus": 1})


def test_learning_recruits_five_views_per_new_image():
    b = Brain(labels=("a", "b"))
    assert b.learn(IM.scene("cameraman", 160, 120), "a") == 5
    assert b.n_neurons == 5
    assert b.learn(IM.scene("cameraman", 160, 120), "a") == 0  # same views: adapt
    assert b.n_neurons == 5 and b.n_learned_ == 2


def test_value_learned_for_each_view():
    b = Brain(labels=("a", "b", "neutral"))
    b.learn(IM.scene("cameraman", 160, 120), "b")
    w = b.values.weights_[:5]
    # one first step: eps1 VF (EV - 0) with VF = 1 on the new neuron; neutral constant 0.3e-4
    np.testing.assert_allclose(w, np.tile([0.0, 0.3, 0.3e-4], (5, 1)), rtol=1e-12)


@pytest.mark.parametrize("field", ["separable", "joint"])
@pytest.mark.parametrize("obj", ["cameraman", "coins"])
def test_translated_input_translates_the_position(obj, field):
    b = _toy_brain(BrainParams(where=WhereParams(field=field)))
    ref = b.answer(IM.scene(obj, 160, 120))
    assert ref.position is not None
    for dx, dy in [(40, 20), (-50, -30), (30, -40), (-16, 32)]:
        ans = b.answer(IM.scene(obj, 160 + dx, 120 + dy))
        assert ans.label == ref.label
        moved = np.subtract(ans.position, ref.position)
        assert abs(moved[0] - dx) <= NEURON_PX + 1e-9, (dx, dy, moved)
        assert abs(moved[1] - dy) <= NEURON_PX + 1e-9, (dx, dy, moved)
        # and the estimate is the true centre within one neuron and a half
        assert np.hypot(
            ans.position[0] - 160 - dx, ans.position[1] - 120 - dy
        ) <= 1.5 * NEURON_PX * np.sqrt(2)


def test_rolled_image_translates_the_position():
    b = _toy_brain()
    img = IM.scene("coins", 160, 120)
    ref = b.answer(img).position
    got = b.answer(np.roll(img, (25, -35), axis=(0, 1))).position
    assert abs(got[0] - ref[0] + 35) <= NEURON_PX and abs(got[1] - ref[1] - 25) <= NEURON_PX


@pytest.mark.parametrize("saliency", ["off-centre", "on-centre"])
def test_label_readout_on_two_objects(saliency):
    params = BrainParams(frontend=FrontEndParams(saliency_filter=saliency))
    b = _toy_brain(params, labels=("cameraman", "coins"))
    for obj in ("cameraman", "coins"):
        for dx, dy in IM.TEST_SHIFTS:
            ans = b.answer(IM.scene(obj, 160 + dx, 120 + dy))
            assert ans.label == obj
            assert ans.label_index == b.labels.index(obj)
            assert ans.feeling.sum() == pytest.approx(1.0)
            # the label is the summed OEV; the share of views (feeling) may tie: off-centre
            # points on coins are recognised as cameraman views half the time
            assert ans.feeling[b.labels.index(obj)] >= ans.feeling.max() - 1e-12


@pytest.mark.parametrize("model", ["nm", "npvi", "pvi", "pi", "om", "om-valence"])
def test_answer_fields(model):
    b = _toy_brain(BrainParams(model=model))
    a = b.answer(IM.scene("coins", 200, 140))
    k = len(a.points)
    assert k == 15
    assert a.views.shape == (k, 400) and a.point_labels.shape == (k,)
    assert a.point_values.shape == (k, 2) and a.votes.shape == (k, 2) and a.neurons.shape == (k,)
    assert a.competition.shape == (2, 60) and a.competition_y.shape == (2, 45)
    assert a.point_label_names().count("b") == int(np.sum(a.point_labels == 1))
    unrec = a.neurons < 0
    assert np.all(a.point_labels[unrec] == -1) and np.all(np.isnan(a.votes[unrec]))
    assert 0 <= a.position[0] < 320 and 0 <= a.position[1] < 240


def test_answer_models_share_one_perception():
    b = _toy_brain()
    img = IM.scene("cameraman", 180, 100)
    models = ("nm", "npvi", "pvi", "pi", "om", "om-valence", "nm/where-winner")
    every = b.answer_models(img, models=models)
    for m in models:
        model, _, readout = m.partition("/")
        want = (
            b.answer(img, model=model)
            if not readout
            else Brain.answer(_with(b, readout=readout), img, model=model)
        )
        _same_answer(every[m], want)
    np.testing.assert_array_equal(every["nm"].votes, every["pi"].votes)
    _same_answer(every["om"], every["pi"])  # om is the seeds' old model: an alias of pi


def _with(b: Brain, **changes) -> Brain:
    """The same learned brain with other params (readout only changes how it answers)."""
    c = b.copy()
    c.params = b.params.replace(**changes)
    return c


def test_label_is_the_what_channel_answer_for_every_model():
    """The seeds count one set of recognised images for OM and NM: the label is the WTA over
    the summed OEV of the recognised views, whatever the where readout."""
    b = _toy_brain(labels=("cameraman", "coins"))
    for obj in ("cameraman", "coins"):
        for dx, dy in IM.TEST_SHIFTS:
            img = IM.scene(obj, 160 + dx, 120 + dy)
            every = b.answer_models(img, models=("nm", "npvi", "pvi", "pi"))
            a = every["nm"]
            ok = a.point_labels >= 0
            oev = b.values.output_sparse(a.neurons, b.saw.recognise_two(a.views)[1])
            want = b.labels[int(np.argmax(oev[ok].sum(axis=0)))]
            assert {x.label for x in every.values()} == {want}


def test_where_winner_readout_is_the_first_implementation():
    """``readout="where-winner"`` with nm, and ``om-valence``, read the overall winner of
    their field: its row is the label."""
    b = _with(_toy_brain(), readout="where-winner")
    img = IM.scene("coins", 170, 130)
    for m in ("nm", "om-valence"):
        a = b.answer(img, model=m)
        e, x = divmod(int(np.argmax(a.competition)), a.competition.shape[1])
        assert a.label_index == e and a.activity == pytest.approx(a.competition.max())


def test_old_om_name_is_pi():
    assert BrainParams(model="om").model == "pi"
    with pytest.raises(ValueError, match="readout"):
        BrainParams(readout="both")


def test_untrained_brain_answers_nothing():
    a = Brain().answer(IM.textured())
    assert a.label is None and a.position is None and a.label_index == -1
    assert np.all(a.point_labels == -1) and not a.feeling.any()


def test_centre_given_when_learning():
    """Learned off-centre with its centre given: the object is still found where it is."""
    b = Brain(labels=("a", "b"))
    for _ in range(2):
        b.learn(IM.scene("cameraman", 100, 80), "a", centre=(100, 80))
        b.learn(IM.scene("coins", 200, 150), "b", centre=(200, 150))
    for obj, (x, y) in (("cameraman", (210, 150)), ("coins", (110, 90))):
        a = b.answer(IM.scene(obj, x, y))
        assert a.label == ("a" if obj == "cameraman" else "b")
        assert np.hypot(a.position[0] - x, a.position[1] - y) <= 2 * NEURON_PX


def test_centre_is_in_pixels_of_the_given_image():
    """A 640x480 teaching image with the centre in its own pixels."""
    big = IM.scene(IM._big("coins"), 400, 260, size=(640, 480))
    b = Brain(labels=("coins",))
    b.learn(big, "coins", centre=(400, 260))
    a = b.answer(IM.scene("coins", 160, 120))
    assert np.hypot(a.position[0] - 160, a.position[1] - 120) <= 2 * NEURON_PX


def test_scan_takes_more_points():
    b = _toy_brain()
    a = b.scan(IM.textured(), n_points=60)
    assert 15 < len(a.points) <= 60


def test_same_inputs_give_identical_results():
    imgs = [IM.scene("cameraman", 150, 110), IM.scene("coins", 170, 130), IM.textured()]
    b1, b2 = _toy_brain(), _toy_brain()
    for img in imgs:
        b1.learn(img, "a")
        b2.learn(img, "b")
        b2.learn(img, "a")
        b1.learn(img, "b")
    b1.learn(imgs[0], "a")
    b2.learn(imgs[0], "a")
    assert not np.array_equal(b1.values.weights_, b2.values.weights_)  # order matters...
    b3 = _toy_brain()  # ...and the same order gives the same brain, bit for bit
    for img in imgs:
        b3.learn(img, "a")
        b3.learn(img, "b")
    b3.learn(imgs[0], "a")
    np.testing.assert_array_equal(b1.values.weights_, b3.values.weights_)
    np.testing.assert_array_equal(b1.theta_lx.weights_, b3.theta_lx.weights_)
    for img in imgs:
        _same_answer(b1.answer(img), b3.answer(img))


def test_copy_is_independent():
    b = _toy_brain()
    c = b.copy()
    img = IM.scene("coins", 190, 100)
    before = b.answer(img)
    _same_answer(before, c.answer(img))
    for _ in range(3):
        c.learn(IM.textured(), "a")
        c.learn(img, "a", eps1=0.6)
    c.observe(img, neutral_speedup=1e3)
    assert c.n_neurons > b.n_neurons
    _same_answer(before, b.answer(img))
    assert c.answer(img).label == "a"


def test_observe_drifts_seen_views_to_neutral():
    b = Brain(labels=("positive", "neutral"))
    img = IM.scene("cameraman", 160, 120)
    b.learn(img, "positive")
    w0 = b.values.weights_[: b.n_neurons].copy()
    seen = b.answer(img).neurons
    b.observe(img)
    w1 = b.values.weights_[: b.n_neurons]
    np.testing.assert_array_equal(w1[:, 0], w0[:, 0])  # the taught link is untouched
    views_per_neuron = np.bincount(seen[seen >= 0], minlength=b.n_neurons)
    moved = w1[:, 1] > w0[:, 1]
    np.testing.assert_array_equal(moved, views_per_neuron > 0)
    # at most eps1 * 1e-4 per view that recognised the neuron
    assert np.all(w1[:, 1] - w0[:, 1] <= 0.3e-4 * views_per_neuron + 1e-15)


def test_recycled_neurons_forget_their_associations():
    p = BrainParams(saw=SAWParams(n_max=5, when_full="replace"))
    b = Brain(p, labels=("a", "b"))
    b.learn(IM.scene("cameraman", 160, 120), "a")
    assert b.saw.full
    b.learn(IM.scene("coins", 160, 120), "b")
    # all five neurons recycled for the coins: their value is b only
    np.testing.assert_allclose(b.values.weights_[:5, 0], 0.0)
    np.testing.assert_allclose(b.values.weights_[:5, 1], 0.3)


def test_associate_when_full_teaches_the_nearest_neuron_without_moving_it():
    """``when_full="associate"``: a new view's value goes to its nearest neuron, by the LMS rule
    with ``VF = net``, and no prototype moves."""
    p = BrainParams(saw=SAWParams(n_max=5, when_full="associate"))
    b = Brain(p, labels=("a", "b"))
    b.learn(IM.scene("cameraman", 160, 120), "a")
    assert b.saw.full
    w_saw = b.saw.weights_.copy()
    v0 = b.values.weights_[:5].copy()
    views = b.frontend.extract(IM.scene("coins", 160, 120), learning=True)
    win, net = b.saw.nearest(views.views)
    b.learn(IM.scene("coins", 160, 120), "b")
    np.testing.assert_array_equal(b.saw.weights_, w_saw)
    v1 = b.values.weights_[:5]
    assert np.all(v1[np.unique(win), 1] > v0[np.unique(win), 1])  # toward b
    untouched = np.setdiff1d(np.arange(5), win)
    np.testing.assert_array_equal(v1[untouched], v0[untouched])


@pytest.mark.parametrize("centre", [None, (150.0, 100.0)])
def test_theta_l_stores_the_learned_position(centre):
    """One teaching image: theta_L of each new neuron is eps1 * theta(position as if the object
    were centred), i.e. dW = eps1 VF (theta - theta_L) from zero with VF = 1."""
    b = Brain(labels=("a",))
    img = IM.scene("cameraman", 150, 100) if centre else IM.scene("cameraman", 160, 120)
    views = b.frontend.extract(img, learning=True)
    b.learn(img, "a", centre=centre)
    cx, cy = centre or (159.5, 119.5)
    rel_x = views.points[:, 0] - cx + 159.5
    rel_y = views.points[:, 1] - cy + 119.5
    np.testing.assert_allclose(b.theta_lx.weights_[:5], 0.3 * b.code_x.encode(rel_x), rtol=1e-12)
    np.testing.assert_allclose(b.theta_ly.weights_[:5], 0.3 * b.code_y.encode(rel_y), rtol=1e-12)
    # tested on the same image, the learned views vote for the object's centre
    a = b.answer(img)
    same = np.flatnonzero(
        (a.points[:, None, :] == views.points[None, :, :]).all(axis=2).any(axis=1)
    )
    assert len(same) >= 3 and np.all(a.neurons[same] >= 0)
    truth = np.array(centre or (160.0, 120.0))
    assert np.all(np.abs(a.votes[same] - truth) <= NEURON_PX)


def _two_neuron_brain(offset: float, values: tuple[int, int], margin: float = 0.01) -> Brain:
    """A brain whose SAW holds a view ``p`` (all 0.5) and ``p + offset``, with the given values."""
    b = Brain(BrainParams(ambiguity_margin=margin))
    n = b.saw.params.n_inputs
    b.saw.set_weights(np.stack([np.full(n, 0.5), np.full(n, 0.5 + offset)]).astype(np.float32))
    for j, e in enumerate(values):
        b.values.weights_[j] = 0.0
        b.values.weights_[j, e] = 1.0
    return b


def _one_view():
    from berenson.vision.frontend import Views

    n = BrainParams().saw.n_inputs
    return Views(points=np.array([[160.0, 120.0]]), saliency=np.ones(1),
                 views=np.full((1, n), 0.5, np.float32), scale=np.ones(2))  # fmt: skip


@pytest.mark.parametrize(
    ("offset", "values", "margin", "expected"),
    [
        (0.004, (0, 1), 0.01, True),  # runner-up 0.996 vs 1.0, another value: ambiguous
        (0.004, (0, 0), 0.01, False),  # the same value: nothing to doubt
        (0.004, (0, 1), 0.001, False),  # outside the margin
        (0.1, (0, 1), 0.2, True),  # net 0.9: still above the test vigilance 0.78
        (0.3, (0, 1), 0.5, False),  # runner-up net 0.7: below the vigilance, not recognised
    ],
)
def test_view_ambiguity_known_answers(offset, values, margin, expected) -> None:
    b = _two_neuron_brain(offset, values, margin)
    ans = b.answer_views(_one_view())
    assert ans.neurons.tolist() == [0] and ans.point_labels.tolist() == [values[0]]
    assert ans.ambiguous.tolist() == [expected]
    assert ans.ambiguity == (1.0 if expected else 0.0)


def test_ambiguity_leaves_the_answer_alone() -> None:
    a = _two_neuron_brain(0.004, (0, 1), 0.01).answer_views(_one_view())
    c = _two_neuron_brain(0.004, (0, 1), 0.0).answer_views(_one_view())
    assert a.ambiguity == 1.0 and c.ambiguity == 0.0
    assert a.label == c.label and a.position == c.position
    assert np.array_equal(a.competition, c.competition)


def test_a_view_taught_two_values_carries_both():
    """Re-teaching the same image with another value trains the same neurons (net = 1 >
    0.98): their OEV spreads over both values, as the seeds' dissociation needs."""
    b = Brain(labels=("positive", "negative", "neutral"))
    img = IM.scene("coins", 160, 120)
    b.learn(img, "positive")
    n = b.n_neurons
    b.learn(img, "negative")
    assert b.n_neurons == n  # no new neuron: the same views
    w = b.values.weights_[:n]
    np.testing.assert_allclose(w[:, 0], 0.3 * 0.7, atol=1e-9)  # 0.3, then - 0.3 * 0.3
    np.testing.assert_allclose(w[:, 1], 0.3, atol=1e-9)
