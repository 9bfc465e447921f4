"""Ray casting and distances: known answers and invariants."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.world.geometry import (
    nearest,
    point_segment_distance,
    points_in_polygon,
    polygon_segments,
    ray_circles,
    ray_hits,
    ray_segments,
)


def test_ray_hits_wall_straight_ahead() -> None:
    segs = np.array([[5.0, -1.0, 5.0, 1.0], [8.0, -10.0, 8.0, 10.0]])
    t, idx, u = ray_segments(np.zeros((1, 2)), np.array([[1.0, 0.0], [0.0, 1.0]]), segs)
    assert t[0] == 5.0 and idx[0] == 0 and u[0] == 0.5
    assert math.isinf(t[1]) and idx[1] == -1


def test_non_unit_direction_scales_t() -> None:
    t, _, _ = ray_segments(np.zeros((1, 2)), np.array([[2.0, 0.0]]), np.array([[4.0, -1, 4.0, 1]]))
    assert t[0] == 2.0


def test_nearest_subsets_agree_with_ray_segments() -> None:
    rng = np.random.default_rng(0)
    segs = rng.uniform(-5, 5, (12, 4))
    ang = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    dirs = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    t, u = ray_hits(np.array([0.1, 0.2]), dirs, segs)
    for lo, hi in ((0, 12), (0, 5), (5, 12)):
        ta, ia, ua = nearest(t, u, lo, hi)
        tb, ib, ub = ray_segments(np.array([[0.1, 0.2]]), dirs, segs[lo:hi])
        np.testing.assert_allclose(ta, tb)
        np.testing.assert_array_equal(ia, ib)
        np.testing.assert_allclose(ua, ub)


def test_ray_circles_entry_and_inside() -> None:
    t, idx = ray_circles(
        np.zeros((1, 2)),
        np.array([[1.0, 0.0], [-1.0, 0.0]]),
        np.array([[3.0, 0.0]]),
        np.array([0.5]),
    )
    assert math.isclose(t[0], 2.5) and idx[0] == 0
    assert math.isinf(t[1]) and idx[1] == -1
    t, _ = ray_circles(
        np.array([[3.0, 0.1]]), np.array([[1.0, 0.0]]), np.array([[3.0, 0.0]]), np.array([0.5])
    )
    assert t[0] == 0.0


def test_point_segment_distance_known() -> None:
    d = point_segment_distance(
        np.array([[0.0, 1.0], [3.0, 0.0], [-4.0, 3.0]]), np.array([[-1.0, 0.0, 1.0, 0.0]])
    )
    np.testing.assert_allclose(d[:, 0], [1.0, 2.0, math.hypot(3, 3)])


def test_points_in_polygon_square() -> None:
    sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    inside = points_in_polygon(np.array([[1, 1], [3, 1], [-0.1, 1], [1.9, 1.9]]), sq)
    assert inside.tolist() == [True, False, False, True]
    assert polygon_segments(sq).shape == (4, 4)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-10, 10, allow_nan=False), min_size=4, max_size=4),
    st.floats(0, 2 * np.pi),
)
def test_hit_point_lies_on_ray_and_segment(seg: list[float], ang: float) -> None:
    s = np.array([seg])
    if math.hypot(seg[2] - seg[0], seg[3] - seg[1]) < 1e-3:
        return
    d = np.array([[math.cos(ang), math.sin(ang)]])
    t, idx, u = ray_segments(np.zeros((1, 2)), d, s)
    if idx[0] < 0:
        return
    hit = t[0] * d[0]
    on_seg = s[0, :2] + u[0] * (s[0, 2:] - s[0, :2])
    np.testing.assert_allclose(hit, on_seg, atol=1e-6 * max(1.0, t[0]))
    assert point_segment_distance(hit[None, :], s)[0, 0] < 1e-6 * max(1.0, t[0])


def test_segment_table_and_t_only_casts_give_the_same_floats() -> None:
    from berenson.world.geometry import SegmentTable, ray_circles_t, ray_segments_t

    rng = np.random.default_rng(3)
    segs = rng.uniform(-5, 5, (20, 4))
    segs[3, 2:] = segs[3, :2]  # a zero-length segment
    pts = rng.uniform(-6, 6, (30, 2))
    for s in (segs, segs[4:]):
        np.testing.assert_array_equal(SegmentTable(s).distance(pts), point_segment_distance(pts, s))
    ang = rng.uniform(-np.pi, np.pi, 40)
    dirs = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    origins = rng.uniform(-3, 3, (40, 2))
    np.testing.assert_array_equal(
        ray_segments_t(origins, dirs, segs, t_min=0.0),
        ray_segments(origins, dirs, segs, t_min=0.0)[0],
    )
    circles = rng.uniform(-4, 4, (6, 2))
    radii = rng.uniform(0.1, 1.0, 6)
    np.testing.assert_array_equal(
        ray_circles_t(origins, dirs, circles, radii), ray_circles(origins, dirs, circles, radii)[0]
    )
