"""The motor loop alone tours a museum of several rooms (route following through doorways)."""

from __future__ import annotations

import numpy as np

from berenson.experiments.visit import rooms_reached
from berenson.motor.behaviours import BehaviourParams, RouteFollower
from berenson.motor.controller import MotorController, MotorParams
from berenson.world.museum import default_museum
from berenson.world.sim import SimRobot


def _walk(museum, seconds: float, seed: int) -> np.ndarray:
    params = MotorParams()
    robot = SimRobot(museum, None, rng=seed)
    ctrl = MotorController(params, route=museum.route, rng=seed)
    xy = []
    for _ in range(round(seconds / params.dt_s)):
        odo = robot.read_odometry()
        res = ctrl.step(heading_rad=robot.read_compass(), x_m=odo.x_m, y_m=odo.y_m,
                        scan=robot.read_ranges())  # fmt: skip
        robot.command(res.linear_m_s, res.angular_rad_s)
        robot.step(params.dt_s)
        xy.append((robot.pose.x_m, robot.pose.y_m))
    assert robot.collisions == 0
    return np.array(xy)


def test_the_default_museum_is_toured_room_by_room() -> None:
    museum = default_museum()
    assert len(museum.rooms) == 3
    for seed in (0, 1):
        xy = _walk(museum, 300.0, seed)
        assert rooms_reached(museum, xy) == [r.name for r in museum.rooms]


def test_route_follower_passes_a_waypoint_it_was_taken_past() -> None:
    w = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    rf = RouteFollower(w, BehaviourParams(), 360)
    assert rf.target_heading(-5.0, 0.0) is not None and rf.index == 0  # nearest first
    rf.target_heading(4.0, 0.5)  # on the leg after waypoint 0: going on to waypoint 1
    assert rf.index == 1
    rf.target_heading(4.0, 5.0)  # off the leg: keeps heading for waypoint 1
    assert rf.index == 1
