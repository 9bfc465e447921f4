"""Visitors: preferences, judgements, teaching days like the seeds' Figure 12, walking."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.world.geometry import point_segment_distance
from berenson.world.visitors import (
    Crowd,
    Visitor,
    VisitorParams,
    citation_counts,
    draw_taste,
    make_visitors,
    teaching_days,
)


def test_judge_follows_preferences() -> None:
    v = Visitor("v0", {"a": 0.4, "b": -0.1})
    assert v.judge("a") == "positive" and v.judge("b") == "negative"
    with pytest.raises(KeyError, match="zz"):
        v.judge("zz")


def test_visitors_differ_but_are_seeded(museum) -> None:
    a = make_visitors(museum, 5, 1)
    b = make_visitors(museum, 5, 1)
    assert [v.preferences for v in a] == [v.preferences for v in b]
    assert a[0].preferences != a[1].preferences
    assert set(a[0].preferences) == set(museum.artwork_ids)


def test_teaching_days_like_figure_12(museum) -> None:
    days = teaching_days(museum, 8, rng=0)
    assert len(days) == 8
    assert all(6 <= len(d.judgements) <= 36 for d in days)
    assert {j.judgement for d in days for j in d.judgements} == {"positive", "negative"}
    # Some artwork is judged positive on one day and negative on another.
    by_day = [d.values for d in days]
    flips = [
        a for a in museum.artwork_ids if {"positive", "negative"} <= {v.get(a) for v in by_day}
    ]
    assert flips
    # The most cited artworks are cited both ways, about equally.
    counts = citation_counts(days)
    top = sorted(counts, key=lambda a: -sum(counts[a]))[:3]
    for a in top:
        pos, neg = counts[a]
        assert min(pos, neg) >= 0.25 * (pos + neg)
    assert teaching_days(museum, 8, rng=0)[3].judgements == days[3].judgements


def test_day_values_and_argument_checks(museum) -> None:
    day = teaching_days(museum, 1, rng=2, citations_per_day=(30, 30))[0]
    assert len(day.judgements) == 30
    assert set(day.values.values()) <= {"positive", "negative", "surprise"}
    with pytest.raises(ValueError):
        teaching_days(museum, -1)
    with pytest.raises(ValueError):
        teaching_days(museum, 2, citations_per_day=(5, 1))


def test_taste_popular_artworks_divide_opinion(museum) -> None:
    t = draw_taste(museum, 0)
    assert t.popularity.sum() == pytest.approx(1.0)
    most = np.argmax(t.popularity)
    assert abs(t.polarity[most]) < 0.1


def test_crowd_walks_without_hitting_anything(museum) -> None:
    crowd = Crowd(museum, params=VisitorParams(n_visitors=8), rng=4)
    robot = np.array([3.0, 10.0, 0.3])
    r = crowd.params.radius_m
    start = crowd.positions.copy()
    viewed = 0
    for _ in range(1500):
        before = crowd.dwell_s.copy()
        crowd.step(0.1, robot)
        viewed += int(np.count_nonzero((before == 0) & (crowd.dwell_s > 0)))
        p = crowd.positions
        assert point_segment_distance(p, museum.solid_segments()).min() >= r - 1e-9
        d = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        assert d.min() >= 2 * r - 1e-9
        assert np.hypot(*(p - robot[:2]).T).min() >= r + robot[2] - 1e-9
    assert viewed >= 8  # people stop in front of artworks
    assert np.hypot(*(crowd.positions - start).T).mean() > 2.0  # and walk about
    assert len(crowd) == 8 and isinstance(crowd[0], Visitor)


@pytest.mark.parametrize(
    "kwargs", [{"n_visitors": -1}, {"speed_m_s": 0.0}, {"dwell_min_s": 5.0, "dwell_max_s": 1.0}]
)
def test_visitor_params_validated(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="VisitorParams"):
        VisitorParams(**kwargs)


def test_floor_next_cell_is_the_nearest_neighbour_to_the_spot(museum) -> None:
    from berenson.world.visitors import _NB, _floor

    fl = _floor(museum, VisitorParams())
    rng = np.random.default_rng(0)
    cells = rng.integers(0, fl.nx * fl.ny, 300)
    ij = np.stack(np.unravel_index(cells, (fl.nx, fl.ny)), axis=1)
    nb = np.clip(ij[:, None, :] + _NB[None], 0, [fl.nx - 1, fl.ny - 1])
    nb_flat = nb[..., 0] * fl.ny + nb[..., 1]
    for k in range(len(fl.dist)):
        d_nb = fl.dist[k][nb_flat]
        best = np.argmin(d_nb, axis=1)
        np.testing.assert_array_equal(fl.next_cell[k, cells], nb_flat[np.arange(300), best])
        np.testing.assert_array_equal(fl.next_dist[k, cells], d_nb.min(axis=1))
