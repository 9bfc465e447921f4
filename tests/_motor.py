"""The motor loop alone, tick by tick, on a simulated robot (no vision): for motor tests."""

from __future__ import annotations

import numpy as np


def drive(robot, ctrl, seconds: float) -> np.ndarray:
    """Run ``ctrl`` (a MotorController) on ``robot`` (a SimRobot) for ``seconds`` at the
    controller's tick; the true positions (x_m, y_m) after each tick."""
    dt_s = ctrl.params.dt_s
    xy = []
    for _ in range(round(seconds / dt_s)):
        odo = robot.read_odometry()
        res = ctrl.step(heading_rad=robot.read_compass(), x_m=odo.x_m, y_m=odo.y_m,
                        scan=robot.read_ranges())  # fmt: skip
        robot.command(res.linear_m_s, res.angular_rad_s)
        robot.step(dt_s)
        xy.append((robot.pose.x_m, robot.pose.y_m))
    return np.array(xy)
