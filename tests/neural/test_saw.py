"""SAW: net / VF equations, recruit vs adapt at the vigilance boundary, the 500-neuron cap."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.neural.saw import SAW, SAWParams, net_activity, visual_feature


def _saw(n_inputs: int = 4, **kw) -> SAW:
    return SAW(SAWParams(n_inputs=n_inputs, **kw))


# -- equations ------------------------------------------------------------------------------
def test_net_activity_known_answer():
    w = np.array([[0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0], [0.0, 0.5, 1.0, 0.5]])
    i = np.array([0.0, 0.5, 1.0, 0.5])
    # 1 - mean |W - I|: (0 + .5 + 1 + .5)/4 = .5 ; (1 + .5 + 0 + .5)/4 = .5 ; 0
    np.testing.assert_allclose(net_activity(w, i), [0.5, 0.5, 1.0])
    batch = net_activity(w, np.stack([i, np.ones(4)]))
    np.testing.assert_allclose(batch, [[0.5, 0.5, 1.0], [0.0, 1.0, 0.5]])


def test_visual_feature_is_strict_heaviside():
    net = np.array([0.5, 0.78, 0.78 + 1e-12, 0.99])
    np.testing.assert_array_equal(visual_feature(net, 0.78), [0.0, 0.0, 0.78 + 1e-12, 0.99])


def test_seed_defaults():
    p = SAWParams()
    assert (p.n_inputs, p.n_max, p.vigilance_learn, p.vigilance_test) == (400, 500, 0.98, 0.78)


@pytest.mark.parametrize(
    "field,value",
    [("n_inputs", 0), ("n_max", 0), ("eps", 0.0), ("eps", 1.5), ("vigilance_learn", 1.2),
     ("vigilance_test", -0.1), ("when_full", "drop")],
)  # fmt: skip
def test_params_validated(field, value):
    with pytest.raises(ValueError, match=field):
        SAWParams(**{field: value})


def test_first_pattern_recruits_with_w_equal_input():
    s = _saw()
    x = np.array([0.1, 0.2, 0.3, 0.4])
    step = s.learn(x)
    assert step.recruited and step.winner == 0 and s.n_used == 1
    np.testing.assert_allclose(s.weights_[0], x, atol=1e-7)


# -- vigilance boundary (default N = 400, gamma = 0.98) ------------------------------------
def _boundary_pair(extra: float) -> tuple[np.ndarray, np.ndarray]:
    """W = 0.25 everywhere; I differs on 16 components by 0.5 (+ ``extra`` on one):
    mean |W - I| = (8 + extra) / 400, so net = 0.98 exactly when extra = 0."""
    w = np.full(400, 0.25, dtype=np.float32)
    x = w.copy()
    x[:16] = 0.75
    x[0] += extra
    return w, x


def test_net_exactly_at_gamma_adapts_with_vf_zero():
    s = SAW()
    w, x = _boundary_pair(0.0)
    s.learn(w)
    step = s.learn(x)
    assert step.net == 0.98  # exactly the boundary
    assert not step.recruited and step.winner == 0 and step.vf == 0.0 and s.n_used == 1
    # VF = 0: the full eps (I - W) step (eps = 1: the winner becomes the input)
    np.testing.assert_allclose(s.weights_[0], x, atol=1e-7)


def test_net_just_below_gamma_recruits():
    s = SAW()
    w, x = _boundary_pair(2.0**-10)
    s.learn(w)
    step = s.learn(x)
    assert step.net == 1.0 and step.recruited and step.winner == 1 and s.n_used == 2
    np.testing.assert_allclose(s.weights_[0], w)  # the old neuron is untouched
    np.testing.assert_allclose(s.weights_[1], x)


def test_net_just_above_gamma_adapts_with_one_minus_vf():
    s = SAW()
    w, x = _boundary_pair(-(2.0**-10))
    s.learn(w)
    step = s.learn(x)
    net = 1.0 - (8.0 - 2.0**-10) / 400.0
    assert step.net == pytest.approx(net, abs=1e-12) and step.net > 0.98
    assert not step.recruited and step.vf == pytest.approx(net, abs=1e-12) and s.n_used == 1
    expected = w + (x.astype(float) - w) * (1.0 - net)
    np.testing.assert_allclose(s.weights_[0], expected, atol=1e-6)


@pytest.mark.parametrize("eps", [1.0, 0.5, 0.1])
def test_adapt_rule_value(eps):
    """dW = eps (I - W) (1 - VF), numerically, on a small hand-set example."""
    s = SAW(SAWParams(n_inputs=4, eps=eps, vigilance_learn=0.75))
    w = np.array([0.5, 0.5, 0.5, 0.5], dtype=np.float32)
    x = np.array([0.75, 0.5, 0.25, 0.5], dtype=np.float32)  # mean |I - W| = 0.125, net = .875
    s.learn(w)
    step = s.learn(x)
    assert step.net == 0.875 and step.vf == 0.875 and not step.recruited
    np.testing.assert_allclose(s.weights_[0] - w, eps * (x - w) * (1 - 0.875), atol=1e-7)


def test_small_example_boundary_on_explicit_vigilance():
    """Same boundary with N = 4 and gamma = 0.75 passed to learn()."""
    base = np.zeros(4, dtype=np.float32)
    at = np.array([1.0, 0.0, 0.0, 0.0], dtype=np.float32)  # net = 0.75
    below = np.array([1.0, 2.0**-8, 0.0, 0.0], dtype=np.float32)
    above = np.array([1.0 - 2.0**-8, 0.0, 0.0, 0.0], dtype=np.float32)
    for x, recruits, vf in (
        (at, False, 0.0),
        (below, True, 1.0),
        (above, False, 1 - (1 - 2**-8) / 4),
    ):
        s = SAW(SAWParams(n_inputs=4, eps=0.5))
        s.learn(base, vigilance=0.75)
        step = s.learn(x, vigilance=0.75)
        assert step.recruited is recruits
        assert step.vf == pytest.approx(vf, abs=1e-12)
        if not recruits:
            np.testing.assert_allclose(s.weights_[0], 0.5 * x * (1 - vf), atol=1e-7)


# -- recognition ------------------------------------------------------------------------------
def test_recognise_below_vigilance_is_minus_one():
    s = _saw()
    s.learn(np.zeros(4))
    win, vf = s.recognise(
        np.array([[0.1, 0.1, 0.1, 0.1], [0.5, 0.5, 0.5, 0.5], [1, 0, 0, 0]]), vigilance=0.75
    )
    np.testing.assert_array_equal(win, [0, -1, -1])  # nets 0.9, 0.5, 0.75 (not > 0.75)
    np.testing.assert_allclose(vf, [0.9, 0.0, 0.0], atol=1e-7)


def test_recognise_uses_test_vigilance_by_default_and_does_not_learn():
    s = _saw(vigilance_test=0.8)
    s.learn(np.zeros(4))
    before = s.weights_.copy()
    win, vf = s.recognise(np.full((2, 4), 0.15))  # net 0.85 > 0.8
    assert win.tolist() == [0, 0] and vf == pytest.approx([0.85, 0.85])
    win, _ = s.recognise(np.full((1, 4), 0.25))  # net 0.75 < 0.8
    assert win.tolist() == [-1]
    np.testing.assert_array_equal(s.weights_, before)


def test_empty_saw_recognises_nothing():
    win, vf = _saw().recognise(np.zeros((3, 4)))
    assert win.tolist() == [-1, -1, -1] and vf.tolist() == [0, 0, 0]


def test_activity_matches_equations():
    s = _saw()
    s.learn(np.zeros(4))
    s.learn(np.ones(4))
    act = s.activity(np.array([[0.1, 0.1, 0.1, 0.1]]), vigilance=0.5)
    np.testing.assert_allclose(act, [[0.9, 0.0]], atol=1e-7)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_neurons=st.integers(1, 60), k=st.integers(1, 8))
def test_quantised_search_matches_plain_numpy(seed, n_neurons, k):
    """The 8-bit search picks the plain-numpy winner wherever the best neuron leads the second
    by more than the quantisation bound (2/255 in net), and is never worse than that bound."""
    rng = np.random.default_rng(seed)
    w = rng.random((n_neurons, 400), dtype=np.float32)
    x = rng.random((k, 400), dtype=np.float32)
    s = SAW()
    s.set_weights(w)
    win, net = s.nearest(x)
    plain = net_activity(w, x)  # (k, n)
    best = plain.max(axis=1)
    np.testing.assert_allclose(net, plain[np.arange(k), win], atol=1e-6)  # exact net of winner
    assert np.all(net >= best - 2.0 / 255.0 - 1e-9)
    srt = np.sort(plain, axis=1)
    gap = srt[:, -1] - (srt[:, -2] if n_neurons > 1 else -np.inf)
    clear = gap > 2.0 / 255.0
    np.testing.assert_array_equal(win[clear], np.argmax(plain, axis=1)[clear])


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_quantised_search_same_winner_on_separated_prototypes(seed):
    """Prototypes far apart, inputs = noisy prototypes: same winner as numpy, always."""
    rng = np.random.default_rng(seed)
    w = rng.random((20, 400), dtype=np.float32)
    which = rng.integers(0, 20, size=10)
    x = np.clip(w[which] + rng.normal(0, 0.05, (10, 400)), 0, 1).astype(np.float32)
    s = SAW()
    s.set_weights(w)
    win, _ = s.nearest(x)
    np.testing.assert_array_equal(win, np.argmax(net_activity(w, x), axis=1))
    np.testing.assert_array_equal(win, which)


# -- the cap ----------------------------------------------------------------------------------
def test_default_cap_is_500_neurons():
    rng = np.random.default_rng(0)
    s = SAW()
    for _ in range(505):
        s.learn(rng.random(400, dtype=np.float32))  # random views never pass vigilance 0.98
    assert s.n_used == 500 and s.full


def _full_saw(mode: str) -> SAW:
    """3 neurons (n_max = 3) on N = 4, recruited at steps 1, 2, 3; neuron 0 wins again at 4."""
    s = SAW(SAWParams(n_inputs=4, n_max=3, when_full=mode, vigilance_learn=0.9))
    for x in ([0, 0, 0, 0], [1, 1, 0, 0], [0, 0, 1, 1]):
        assert s.learn(np.array(x, dtype=np.float32)).recruited
    assert s.full
    step = s.learn(np.array([0.05, 0.05, 0.05, 0.05], dtype=np.float32))  # net .95: adapt
    assert step.winner == 0 and not step.recruited
    return s


FAR = np.array([1.0, 0.0, 1.0, 0.0], dtype=np.float32)  # net 0.5 with all three neurons


def test_when_full_adapt_moves_nearest_by_one_minus_net():
    s = _full_saw("adapt")
    before = s.weights_[: s.n_used].copy()
    win, net = s.nearest(FAR[None])
    step = s.learn(FAR)
    assert s.n_used == 3 and not step.recruited and not step.recycled
    assert step.winner == int(win[0]) and step.vf == pytest.approx(float(net[0]))
    j = step.winner
    expected = before[j] + (FAR - before[j]) * (1.0 - step.net)
    np.testing.assert_allclose(s.weights_[j], expected, atol=1e-7)
    others = [i for i in range(3) if i != j]
    np.testing.assert_array_equal(s.weights_[others], before[others])


def test_when_full_replace_recycles_least_recently_winning():
    s = _full_saw("replace")
    step = s.learn(FAR)
    # neuron 1 (won last at step 2) is the least recent; neuron 0 won at step 4
    assert step.recruited and step.recycled and step.winner == 1 and s.n_used == 3
    np.testing.assert_allclose(s.weights_[1], FAR)
    step2 = s.learn(np.array([0.0, 1.0, 0.0, 1.0], dtype=np.float32))
    assert step2.recycled and step2.winner == 2  # then neuron 2 (step 3)


def test_when_full_freeze_learns_nothing():
    s = _full_saw("freeze")
    before = s.weights_.copy()
    step = s.learn(FAR)
    assert not step.recruited and not step.recycled and step.vf == 0.0 and s.n_used == 3
    np.testing.assert_array_equal(s.weights_, before)
    # a view within vigilance still adapts as usual when full
    step = s.learn(np.array([0.0, 0.0, 0.0, 0.1], dtype=np.float32))
    assert step.winner == 0 and step.vf > 0.9


def test_when_full_associate_keeps_prototypes_and_stands_in_nearest():
    s = _full_saw("associate")
    before = s.weights_.copy()
    win, net = s.nearest(FAR[None])
    step = s.learn(FAR)
    assert not step.recruited and not step.recycled and s.n_used == 3
    assert step.winner == int(win[0]) and step.vf == pytest.approx(float(net[0]))
    np.testing.assert_array_equal(s.weights_, before)
    assert s.last_win_[step.winner] == s.step_  # it counts as the winner


def test_copy_is_independent():
    s = _saw()
    s.learn(np.zeros(4))
    c = s.copy()
    c.learn(np.ones(4))
    c.learn(np.full(4, 0.005))
    assert s.n_used == 1 and c.n_used == 2
    np.testing.assert_array_equal(s.weights_[0], np.zeros(4))


def test_set_weights_rejects_bad_shape():
    with pytest.raises(ValueError):
        _saw(n_max=2).set_weights(np.zeros((3, 4)))
    with pytest.raises(ValueError):
        _saw().learn(np.zeros(5))


def test_learning_is_deterministic():
    rng = np.random.default_rng(3)
    xs = rng.random((50, 400), dtype=np.float32)
    a, b = SAW(), SAW()
    steps_a = [a.learn(x, vigilance=0.7) for x in xs]
    steps_b = [b.learn(x, vigilance=0.7) for x in xs]
    assert steps_a == steps_b
    np.testing.assert_array_equal(a.weights_, b.weights_)


def test_when_full_redundant_recycles_the_neuron_nearest_another():
    s = SAW(SAWParams(n_inputs=4, n_max=3, when_full="redundant", vigilance_learn=0.9))
    a = np.array([0.0, 0.0, 0.0, 0.0], dtype=np.float32)
    b = np.array([1.0, 1.0, 0.0, 0.0], dtype=np.float32)
    c = np.array([1.0, 1.0, 0.6, 0.0], dtype=np.float32)  # net 0.85 with b: recruited
    for v in (a, b, c):
        assert s.learn(v).recruited
    step = s.learn(np.array([0.0, 0.0, 1.0, 1.0], dtype=np.float32))  # far from all three
    # b and c are each other's nearest (L1 0.6): the lower index, b (1), is recycled
    assert step.recruited and step.recycled and step.winner == 1 and s.n_used == 3
    np.testing.assert_allclose(s.weights_[1], [0, 0, 1, 1])
    np.testing.assert_array_equal(s.weights_[0], a)
    np.testing.assert_array_equal(s.weights_[2], c)


def test_redundant_table_stays_exact_under_learning():
    """The nearest-neighbour table kept step by step equals one computed from scratch."""
    rng = np.random.default_rng(3)
    s = SAW(SAWParams(n_inputs=16, n_max=12, when_full="redundant", vigilance_learn=0.9))
    protos = rng.random((5, 16), dtype=np.float32)
    for _ in range(300):  # views near a few prototypes: recycles and adaptations mix
        x = np.clip(protos[rng.integers(5)] + rng.normal(0, 0.15, 16), 0, 1).astype(np.float32)
        s.learn(x)
    assert s.full and s._nn_dist is not None
    d, _ = s._nearest_other(np.arange(s.n_used))
    np.testing.assert_array_equal(s._nn_dist, d)
    full = np.abs(s._w8[:12, None, :].astype(int) - s._w8[None, :12, :].astype(int)).sum(axis=2)
    np.fill_diagonal(full, np.iinfo(np.int64).max)
    np.testing.assert_array_equal(s._nn_dist, full.min(axis=1))
    c = s.copy()
    x = rng.random(16, dtype=np.float32)
    assert c.learn(x).winner == s.learn(x).winner
    np.testing.assert_array_equal(c.weights_, s.weights_)


def test_nearest_two_known_answer() -> None:
    saw = SAW(SAWParams(n_inputs=4, n_max=5))
    saw.set_weights(np.array([[0.0, 0, 0, 0], [1.0, 1, 1, 1], [0.2, 0.2, 0.2, 0.2]], np.float32))
    x = np.array([[0.1, 0.1, 0.1, 0.1], [0.9, 0.9, 0.9, 0.9]], np.float32)
    win, net, second, net2 = saw.nearest_two(x)
    # the first is 0.1 from neuron 0 and from neuron 2 (tie: the lower index wins)
    assert win.tolist() == [0, 1] and second.tolist() == [2, 2]
    assert np.allclose(net, [0.9, 0.9]) and np.allclose(net2, [0.9, 0.3])
    w1, n1 = saw.nearest(x)  # the same winner as nearest()
    assert np.array_equal(w1, win) and np.array_equal(n1, net)
    one = SAW(SAWParams(n_inputs=4, n_max=5))
    one.set_weights(np.zeros((1, 4), np.float32))
    assert one.nearest_two(x)[2].tolist() == [-1, -1]
    assert SAW(SAWParams(n_inputs=4, n_max=5)).nearest_two(x)[0].tolist() == [-1, -1]
