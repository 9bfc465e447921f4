"""The route check: every leg of a tour clear of the walls in a straight line."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.body.robot import Pose
from berenson.world.museum import Museum, Room, default_museum
from berenson.world.route import ROUTE_CLEARANCE_M, leg_clearance_m, route_problems


def _box(route) -> Museum:
    """A 10 m x 10 m room with a wall from (0, 5) to (6, 5)."""
    walls = np.array(
        [[0, 0, 10, 0], [10, 0, 10, 10], [10, 10, 0, 10], [0, 10, 0, 0], [0, 5, 6, 5]], float
    )
    outline = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    return Museum(
        name="box", size_m=(10.0, 10.0), outline=outline, walls=walls,
        rooms=(Room("box", outline),), doorways=(), artworks=(), obstacles=(),
        route=np.array(route, float), start=Pose(5.0, 2.0, 0.0),
    )  # fmt: skip


def test_leg_clearance_known_answers() -> None:
    # leg 0 runs 2 m from the south wall and 3 m below the wall's end (6, 5): 2 m;
    # leg 1 (8, 2) -> (8, 8) passes 2 m east of the wall's end; leg 2 goes through the wall.
    m = _box([[2, 2], [8, 2], [8, 8], [2, 8]])
    c = leg_clearance_m(m)
    assert c[0] == pytest.approx(2.0, abs=1e-9)
    assert c[1] == pytest.approx(2.0, abs=1e-9)
    assert c[2] == pytest.approx(2.0, abs=1e-9)
    assert c[3] < 0.03  # (2, 8) -> (2, 2) crosses the wall at (2, 5)
    problems = route_problems(m)
    assert len(problems) == 1 and problems[0].startswith("leg 3 (2, 8) -> (2, 2) passes 0.")


def test_a_leg_grazing_a_wall_end_is_reported_and_a_waypoint_outside() -> None:
    # (5, 2) -> (7.5, 8) passes 1.5 / 6.5 = 0.23 m from the wall's end (6, 5)
    m = _box([[5, 2], [7.5, 8], [11, 5]])
    assert leg_clearance_m(m)[0] == pytest.approx(1.5 / 6.5, abs=0.01)
    problems = route_problems(m)
    assert problems[0] == "waypoint 2 (11, 5) is outside the museum or inside an obstacle"
    assert problems[1] == "leg 0 (5, 2) -> (7.5, 8) passes 0.23 m from a wall or obstacle (< 0.6 m)"
    assert not any(p.startswith("leg 0 ") for p in route_problems(m, min_clearance_m=0.2))


def test_every_leg_of_the_default_route_is_clear() -> None:
    m = default_museum()
    assert route_problems(m) == []
    assert leg_clearance_m(m).min() >= ROUTE_CLEARANCE_M
    old = m.route.copy()
    old[6] = (25.0, 12.0)  # the waypoint before issue 13: 0.15 m from the partition's end
    assert [p.split(" (")[0] for p in route_problems(m, old)] == ["leg 5"]


def test_short_routes_and_bad_step() -> None:
    assert leg_clearance_m(_box([[2, 2]])).shape == (0,)
    with pytest.raises(ValueError, match="step_m"):
        leg_clearance_m(_box([[2, 2], [8, 2]]), step_m=0.0)
