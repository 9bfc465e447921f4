"""The robot interface: poses, range scans, and the simulated robot implementing it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import Pose, RangeScan, RobotInterface, wrap_angle


def test_pose_is_validated_and_frozen() -> None:
    p = Pose(1, 2, 0.5)
    assert isinstance(p.x_m, float) and p.as_array().tolist() == [1.0, 2.0, 0.5]
    with pytest.raises(ValueError, match="Pose.x_m"):
        Pose(float("nan"), 0.0, 0.0)
    with pytest.raises(ValueError, match="Pose.theta_rad"):
        Pose(0.0, 0.0, "north")  # type: ignore[arg-type]
    with pytest.raises(AttributeError):
        p.x_m = 3.0  # type: ignore[misc]


def test_wrap_angle() -> None:
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(0.1) == pytest.approx(0.1)


def test_range_scan_shapes_and_activity() -> None:
    a = np.zeros(3)
    scan = RangeScan(
        np.array([0.0, 0.4, 0.8]),
        a,
        0.8,
        np.array([3.0]),
        np.zeros(1),
        3.0,
        np.array([2.0]),
        np.zeros(1),
        4.0,
    )
    ang, act = scan.activity()
    assert act.tolist() == [1.0, 0.5, 0.0, 0.0, 0.5]
    with pytest.raises(ValueError, match="infrared"):
        RangeScan(np.zeros(2), a, 0.8, np.zeros(1), np.zeros(1), 3.0, np.zeros(1), np.zeros(1), 4.0)


def test_sim_robot_implements_the_interface() -> None:
    from berenson.world.museum import default_museum
    from berenson.world.sim import SimParams, SimRobot
    from berenson.world.visitors import VisitorParams

    robot = SimRobot(
        default_museum(), rng=0, params=SimParams(visitors=VisitorParams(n_visitors=0))
    )
    assert isinstance(robot, RobotInterface)
    assert robot.read_camera().shape == (240, 320)
    assert isinstance(robot.read_ranges(), RangeScan)
    assert isinstance(robot.read_odometry(), Pose)
    assert math.isfinite(robot.read_compass())
    robot.command(0.1, 0.0)
    robot.set_expression("joy", {0: 1500})
    assert robot.time_s == 0.0 and robot.expressions == [(0.0, "joy")]
