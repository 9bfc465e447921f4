"""The Robulab 10 base: speed limits, exact arcs, odometry and compass noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.base import BaseParams, DifferentialDrive, arc_step
from berenson.body.robot import Pose


def test_defaults_follow_the_seeds() -> None:
    p = BaseParams()
    assert p.max_linear_m_s == 0.3 and p.height_m == 1.8 and p.command_rate_hz == 10.0


def test_commands_are_clipped_to_the_limits() -> None:
    d = DifferentialDrive(BaseParams(), start=Pose(0, 0, 0), rng=0)
    assert d.command(2.0, 0.0) == (0.3, 0.0)
    assert d.command(-2.0, 0.0) == (-0.3, 0.0)
    v, w = d.command(0.0, 5.0)
    assert v == 0.0 and 0 < w <= BaseParams().max_angular_rad_s
    v, w = d.command(0.3, 1.0)  # the outer wheel would exceed the top speed: both scaled
    assert abs(v) + abs(w) * BaseParams().wheel_base_m / 2 == pytest.approx(0.3)
    assert v / w == pytest.approx(0.3)
    assert d.command(float("nan"), 0.0) == (0.0, 0.0)


def test_arc_step_known_answers() -> None:
    p = arc_step(Pose(1.0, 2.0, 0.0), 0.3, 0.0, 1.0)
    assert (p.x_m, p.y_m, p.theta_rad) == pytest.approx((1.3, 2.0, 0.0))
    p = arc_step(Pose(0.0, 0.0, 0.0), 0.0, 0.5, 1.0)
    assert (p.x_m, p.y_m, p.theta_rad) == pytest.approx((0.0, 0.0, 0.5))
    # A quarter circle of radius 1 to the left.
    p = arc_step(Pose(0.0, 0.0, 0.0), math.pi / 2, math.pi / 2, 1.0)
    assert (p.x_m, p.y_m, p.theta_rad) == pytest.approx((1.0, 1.0, math.pi / 2))


def test_noiseless_odometry_and_compass_are_exact() -> None:
    d = DifferentialDrive(BaseParams().noiseless, start=Pose(1.0, 1.0, 0.5), rng=0)
    pose = Pose(1.0, 1.0, 0.5)
    d.command(0.2, 0.3)
    for _ in range(50):
        nxt = d.propose(pose, 0.1)
        d.record_motion(pose, nxt)
        pose = nxt
    o = d.odometry
    assert (o.x_m, o.y_m, o.theta_rad) == pytest.approx(
        (pose.x_m, pose.y_m, pose.theta_rad), abs=1e-3
    )
    assert d.compass(0.25) == pytest.approx(0.25)


def test_noisy_odometry_drifts_and_compass_scatters() -> None:
    d = DifferentialDrive(BaseParams(), start=Pose(0, 0, 0), rng=1)
    pose = Pose(0, 0, 0)
    d.command(0.3, 0.0)
    for _ in range(100):
        nxt = d.propose(pose, 0.1)
        d.record_motion(pose, nxt)
        pose = nxt
    err = math.hypot(d.odometry.x_m - pose.x_m, d.odometry.y_m - pose.y_m)
    assert 0 < err < 0.3
    readings = np.array([d.compass(1.0) for _ in range(2000)])
    assert readings.mean() == pytest.approx(1.0, abs=0.01)
    assert readings.std() == pytest.approx(BaseParams().compass_sd_rad, rel=0.1)


def test_same_seed_same_noise() -> None:
    a = DifferentialDrive(BaseParams(), start=Pose(0, 0, 0), rng=7)
    b = DifferentialDrive(BaseParams(), start=Pose(0, 0, 0), rng=7)
    assert [a.compass(0.0) for _ in range(5)] == [b.compass(0.0) for _ in range(5)]


@pytest.mark.parametrize(
    "kwargs",
    [
        {"max_linear_m_s": 0.0},
        {"body_radius_m": -1.0},
        {"compass_sd_rad": -0.1},
        {"command_rate_hz": float("nan")},
    ],
)
def test_params_are_validated(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="BaseParams"):
        BaseParams(**kwargs)
