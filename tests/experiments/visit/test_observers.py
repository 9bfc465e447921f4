"""Simulated observers on scripted trajectories with known answers (RO-MAN Table V)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.experiments.visit import observers as ob
from berenson.world.museum import default_museum


@pytest.fixture(scope="module")
def museum():
    return default_museum()


def _stay(museum, artwork_id: str, *, expression: str, seconds: float = 30.0, dt: float = 0.1,
          approach_from_m: float = 4.0, stay_m: float = 1.5):  # fmt: skip
    """The robot walks up to an artwork (from ``approach_from_m`` to ``stay_m``, facing it) and
    stays there, showing ``expression`` all along."""
    a = museum.artwork(artwork_id)
    n = round(seconds / dt)
    t = np.arange(n) * dt
    d = np.concatenate([np.linspace(approach_from_m, stay_m, n // 3), np.full(n - n // 3, stay_m)])
    xy = a.centre_xy[None] + d[:, None] * a.normal[None]
    theta = np.full(n, math.atan2(-a.normal[1], -a.normal[0]))
    return t, xy, theta, np.array([expression] * n)


def _watcher(museum, artwork_id: str, n: int = 1):
    """``n`` attentive observers 4 m in front of the artwork, 1 m aside, watching throughout."""
    a = museum.artwork(artwork_id)
    side = np.array([-a.normal[1], a.normal[0]])
    pos = np.repeat((a.centre_xy + 4.0 * a.normal + 1.0 * side)[None], n, axis=0)
    return {"positions_m": pos, "attentive": np.ones(n, dtype=bool),
            "windows_s": np.repeat([[0.0, 1e6]], n, axis=0)}  # fmt: skip


def test_staying_at_a_liked_artwork_smiling_reads_as_liking(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, ex = _stay(museum, aid, expression="joy")
    p = ob.ObserverParams(n_observers=1)
    res = ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex,
                     params=p, rng=0, **_watcher(museum, aid))  # fmt: skip
    assert len(res.observations) == 1
    o = res.observations[0]
    assert (o.artwork_id, o.read, o.right) == (aid, "positive", True)
    assert res.per_object([aid]) == {aid: {"mentioned": 1, "right": 1}}


def test_a_sad_face_reads_as_disliking_and_is_wrong_for_a_liked_one(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, ex = _stay(museum, aid, expression="sadness")
    # the face (weight 1) outweighs the movement (weight 0.5): sadness reads as "dislikes"
    res = ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex,
                     params=ob.ObserverParams(n_observers=2), rng=0, **_watcher(museum, aid, 2))  # fmt: skip
    assert [o.read for o in res.observations] == ["negative", "negative"]
    assert res.per_object()[aid] == {"mentioned": 2, "right": 0}


def test_turning_away_soon_with_a_neutral_face_reads_as_disliking(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, ex = _stay(museum, aid, expression="neutral", seconds=4.0, approach_from_m=2.0,
                          stay_m=2.0)  # fmt: skip
    # 4 s at it (noticed after 2 s, shorter than the 5 s stay), then it faces away for 10 s
    a = museum.artwork(aid)
    t2 = np.arange(len(t), len(t) + 100) * 0.1
    xy2 = np.repeat(xy[-1:], 100, axis=0)
    th2 = np.full(100, math.atan2(a.normal[1], a.normal[0]))
    res = ob.observe(museum, {aid: "negative"}, t_s=np.concatenate([t, t2]),
                     xy_m=np.concatenate([xy, xy2]), theta_rad=np.concatenate([th, th2]),
                     expression=np.concatenate([ex, ["neutral"] * 100]),
                     params=ob.ObserverParams(n_observers=1), rng=0, **_watcher(museum, aid))  # fmt: skip
    assert [(o.read, o.right) for o in res.observations] == [("negative", True)]


def test_what_observers_cannot_see_they_do_not_mark(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, ex = _stay(museum, aid, expression="joy")
    kw = _watcher(museum, aid)
    p = ob.ObserverParams(n_observers=1)
    # behind the west/hall wall: no line of sight
    far = dict(kw, positions_m=np.array([[20.0, 5.0]]))
    assert not ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex,
                          params=p, **far).observations  # fmt: skip
    # watching only before the robot gets there
    early = dict(kw, windows_s=np.array([[0.0, 1.0]]))
    assert not ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex,
                          params=p, **early).observations  # fmt: skip
    # an artwork with no taught value is never marked
    assert not ob.observe(museum, {}, t_s=t, xy_m=xy, theta_rad=th, expression=ex, params=p,
                          **kw).observations  # fmt: skip


def test_expression_indices_are_accepted_and_lengths_checked(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, _ = _stay(museum, aid, expression="joy")
    idx = np.zeros(len(t), dtype=int)  # EXPRESSIONS[0] = joy
    res = ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=idx,
                     params=ob.ObserverParams(n_observers=1), **_watcher(museum, aid))  # fmt: skip
    assert res.observations[0].read == "positive"
    with pytest.raises(ValueError, match="same length"):
        ob.observe(museum, {}, t_s=t[:-1], xy_m=xy, theta_rad=th, expression=idx)


def test_same_seed_same_observers(museum) -> None:
    aid = museum.artworks[0].id
    t, xy, th, ex = _stay(museum, aid, expression="joy", seconds=120.0)
    a = ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex, rng=3)
    b = ob.observe(museum, {aid: "positive"}, t_s=t, xy_m=xy, theta_rad=th, expression=ex, rng=3)
    assert a.observations == b.observations
    assert np.array_equal(a.positions_m, b.positions_m)
    assert a.observations, "20 observers coming upon a robot at one artwork mark it"
    assert all(o.read == "positive" for o in a.observations)
    # each stands 3-6 m from the robot at the start of its watch
    at = np.searchsorted(t, a.windows_s[:, 0])
    d = np.hypot(*(a.positions_m - xy[at]).T)
    assert ((d >= 3.0 - 1e-9) & (d <= 6.0 + 1e-9)).all()


def test_table5_splits_at_often_at() -> None:
    per = {"a": {"mentioned": 1, "right": 1}, "b": {"mentioned": 2, "right": 0},
           "c": {"mentioned": 3, "right": 2}, "d": {"mentioned": 5, "right": 5},
           "e": {"mentioned": 0, "right": 0}}  # fmt: skip
    t = ob.table5(per)
    assert t["few"] == {"objects": 2, "right": 1, "observations": 3, "rate": 1 / 3}
    assert t["often"] == {"objects": 2, "right": 7, "observations": 8, "rate": 7 / 8}
    assert ob.table5(per, often_at=4)["often"]["objects"] == 1
    empty = ob.table5({})
    assert empty["few"]["rate"] is None and empty["often"]["objects"] == 0


def test_pool_table5_adds_visits_and_gives_the_spread() -> None:
    one = {"few": {"objects": 2, "right": 1, "observations": 2, "rate": 0.5},
           "often": {"objects": 1, "right": 3, "observations": 4, "rate": 0.75}}  # fmt: skip
    two = {"few": {"objects": 1, "right": 1, "observations": 1, "rate": 1.0},
           "often": {"objects": 0, "right": 0, "observations": 0, "rate": None}}  # fmt: skip
    p = ob.pool_table5([one, two])
    assert p["few"]["objects"] == 3 and p["few"]["rate"] == pytest.approx(2 / 3)
    assert p["few"]["rate_mean"] == pytest.approx(0.75) and p["few"]["visits"] == 2
    assert p["few"]["rate_sd"] == pytest.approx(np.std([0.5, 1.0], ddof=1))
    assert p["often"]["visits"] == 1 and p["often"]["rate_sd"] is None


@pytest.mark.parametrize(
    "bad",
    [{"n_observers": 0}, {"watch_s": 0.0}, {"attentive_share": 1.5}, {"often_at": 1},
     {"stand_min_m": 5.0, "stand_max_m": 4.0}, {"face_weight": 0.0, "motion_weight": 0.0},
     {"near_m": float("nan")}],
)  # fmt: skip
def test_observer_params_are_validated(bad) -> None:
    with pytest.raises(ValueError):
        ob.ObserverParams(**bad)


def test_glances_share_and_extremes() -> None:
    g = np.random.default_rng(0)
    look = ob._glances(200_000, 0.1, 0.4, 3.0, g)
    assert look.mean() == pytest.approx(0.4, abs=0.03)
    assert ob._glances(10, 0.1, 0.0, 3.0, g).sum() == 0
    assert ob._glances(10, 0.1, 1.0, 3.0, g).all()
