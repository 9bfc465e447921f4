"""The route follower's stall rule: a waypoint not reachable straight is detoured, then given up."""

from __future__ import annotations

import math

import numpy as np
import pytest

from _motor import drive  # tests/_motor.py (tests/ is on pythonpath)
from berenson.body.robot import Pose
from berenson.motor.behaviours import BehaviourParams, RouteFollower, SwitchParams
from berenson.motor.controller import MotorController, MotorParams
from berenson.world.museum import Museum, Room
from berenson.world.route import route_problems
from berenson.world.sim import SimRobot

STALL = BehaviourParams(route_stall_s=1.0, route_stall_progress_m=0.5)


def test_stall_detour_retry_and_skip_known_ticks() -> None:
    w = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [20.0, 10.0]])
    rf = RouteFollower(w, STALL, 360)
    rf.index, rf._started = 1, True  # heading for waypoint 1 from a place it gets no nearer to
    for _ in range(4):  # the first tick starts the clock, 4 x 0.25 s = the 1 s stall
        rf.input(4.0, 3.0, dt_s=0.25)
        assert rf.detour is None
    rf.input(4.0, 3.0, dt_s=0.25)
    # backed off along the leg 0 -> 1: 2.5 m before the robot's place on it (4, 0), at most
    # to the leg's start
    assert rf.detour == pytest.approx((1.5, 0.0)) and rf.detours == 1
    assert rf.target_heading(4.0, 3.0) == pytest.approx(math.atan2(-3.0, -2.5))
    rf.input(0.5, 0.5, dt_s=0.25)  # backed off: try waypoint 1 again
    assert rf.detour is None and rf.index == 1
    assert rf.target_heading(0.5, 0.5) == pytest.approx(math.atan2(-0.5, 9.5))
    for _ in range(5):  # nearer (a new start), then stalled again there: it is given up
        rf.input(4.0, 3.0, dt_s=0.25)
    assert rf.index == 2 and rf.skips == 1 and rf.detours == 1


def test_progress_resets_the_clock_and_no_dt_or_zero_stall_leaves_it() -> None:
    w = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    rf = RouteFollower(w, STALL, 360)
    rf.index, rf._started = 1, True
    for k in range(12):  # 0.6 m nearer every tick (3 s): never a stall
        rf.input(2.0 + 0.6 * k, 0.0, dt_s=0.25)
    assert rf.detours == 0 and rf.index == 1
    off = RouteFollower(w, BehaviourParams(route_stall_s=0.0), 360)
    off.index, off._started = 1, True
    for _ in range(100):
        off.input(2.0, 3.0, dt_s=0.25)
        rf.input(2.0, 3.0)  # no route-following time: no stall
    assert off.detours == off.skips == 0
    rf.reset_progress()
    assert rf._stalled_s == 0.0
    with pytest.raises(ValueError, match="route_stall_progress_m"):
        BehaviourParams(route_stall_progress_m=0.0)
    with pytest.raises(ValueError, match="route_stall_s"):
        BehaviourParams(route_stall_s=-1.0)


def _partition(route) -> Museum:
    """A 14 m x 12 m room with a partition from (4, 6) to (9, 6), like the default hall's."""
    walls = np.array(
        [[0, 0, 14, 0], [14, 0, 14, 12], [14, 12, 0, 12], [0, 12, 0, 0], [4, 6, 9, 6]], float
    )
    outline = np.array([[0, 0], [14, 0], [14, 12], [0, 12]], float)
    south = np.array([[0, 0], [14, 0], [14, 6], [0, 6]], float)
    north = np.array([[0, 6], [14, 6], [14, 12], [0, 12]], float)
    return Museum(
        name="partition", size_m=(14.0, 12.0), outline=outline, walls=walls,
        rooms=(Room("south", south), Room("north", north)), doorways=(), artworks=(),
        obstacles=(), route=np.array(route, float), start=Pose(7.5, 5.5, 0.0),
    )  # fmt: skip


def _follow(
    museum: Museum, stall_s: float, seconds: float, unblock_s: float = 0.0
) -> tuple[np.ndarray, MotorController]:
    """The motor loop following the route alone (no exploration, a route phase throughout;
    the unblock rule off unless asked, so that the stall rule is tested alone)."""
    params = MotorParams(
        behaviours=BehaviourParams(route_stall_s=stall_s),
        switching=SwitchParams(route_s=1e6),
        use_exploration=False,
        unblock_s=unblock_s,
    )
    robot = SimRobot(museum, None, rng=0, visitors=[])
    ctrl = MotorController(params, route=museum.route, rng=0)
    ctrl.switch.phase = "route"
    xy = drive(robot, ctrl, seconds)
    assert robot.collisions == 0
    return xy, ctrl


def _near(xy: np.ndarray, p) -> np.ndarray:
    return np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]) < 1.2


def test_a_waypoint_behind_a_wall_end_is_detoured_then_given_up() -> None:
    # The leg (6.5, 3) -> (11, 8) grazes the partition's end (0.15 m, as the default route's
    # leg past the hall partition did); the robot starts south of the partition on that leg,
    # so it heads for (11, 8) through the partition: a local minimum.
    route = [[6.5, 3.0], [11.0, 8.0], [11.5, 3.0]]
    m = _partition(route)
    assert [p.split(" (")[0] for p in route_problems(m)] == ["leg 0"]
    stuck, ctrl = _follow(m, 0.0, 60.0)
    assert not _near(stuck, route[1]).any() and ctrl.route.index == 1
    assert np.hypot(*(stuck[-1] - stuck[150])) < 0.3  # pinned from 15 s on
    out, ctrl = _follow(m, 10.0, 75.0)
    assert ctrl.route.detours >= 1 and ctrl.route.skips >= 1
    back = 150 + int(np.argmax(out[150:, 1] < 4.2))
    assert back > 150  # backed off along the leg (pinned at y 5.6 without the rule) ...
    # ... and, giving (11, 8) up, on toward the next waypoint, out of the local minimum
    assert out[back:, 0].max() > 10.0 and np.hypot(*(out[-1] - stuck[-1])) > 1.5


def test_the_unblock_rule_alone_also_gets_the_robot_off_the_wall_end() -> None:
    route = [[6.5, 3.0], [11.0, 8.0], [11.5, 3.0]]
    m = _partition(route)
    stuck, _ = _follow(m, 0.0, 60.0)
    out, ctrl = _follow(m, 0.0, 60.0, unblock_s=2.0)
    assert ctrl.unblocks >= 1 and ctrl.route.detours == 0
    # it turned clear of the partition's end, east of it, and went on past (11, 8): it
    # stood on the next leg, so the follower moved to the next waypoint
    assert out[:, 0].max() > 10.0 and stuck[:, 0].max() < 9.5
    assert ctrl.route.index == 2


def test_a_clear_route_needs_no_detour() -> None:
    route = [[6.5, 3.0], [10.5, 5.0], [11.0, 8.0], [11.5, 3.0]]
    m = _partition(route)
    assert route_problems(m) == []
    for stall_s in (0.0, 10.0):
        xy, ctrl = _follow(m, stall_s, 30.0)
        assert _near(xy, route[1]).any()  # round the partition's end, no pinning
        assert ctrl.route.detours == ctrl.route.skips == 0
