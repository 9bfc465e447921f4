"""Habituation per artwork: a spot stopped at pulls weaker for ``memory_s`` (issue 13)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import RangeScan
from berenson.motor.controller import HabituationParams, MotorController, MotorParams


def _scan(front_m: float) -> RangeScan:
    ir_a = np.arange(15) * 2 * math.pi / 15
    us_a = np.arange(9) * 2 * math.pi / 9
    la_a = np.linspace(-2.0, 2.0, 121)
    la = np.full(121, 4.0)
    la[np.abs(la_a) < 0.05] = front_m
    return RangeScan(np.full(15, 0.8), ir_a, 0.8, np.full(9, 3.0), us_a, 3.0, la, la_a, 4.0)


def _stopped(memory_s: float, gain: float = 0.25) -> MotorController:
    """A controller at (2, 3) facing east that has just stopped 1 m from a liked artwork."""
    hab = HabituationParams(
        enabled=True, stop_s=1.0, refractory_s=2.0, memory_s=memory_s, memory_gain=gain
    )
    mc = MotorController(MotorParams(habituation=hab), rng=0)
    for _ in range(30):
        mc.observe(0.0, 160.0, "positive", 1.0, 0.1)
        if mc.step(heading_rad=0.0, x_m=2.0, y_m=3.0, scan=_scan(1.0)).habituating:
            break
    assert mc.stops == 1
    return mc


def _pull_after_one_view(mc: MotorController, heading_rad: float) -> float:
    mc.appreciation.trace[:] = 0.0
    mc.observe(heading_rad, 160.0, "positive", 1.0, 0.1)
    return float(mc.appreciation.trace.max())


def test_the_spot_stopped_at_is_remembered_where_the_laser_saw_it() -> None:
    mc = _stopped(memory_s=5.0)
    assert len(mc.habituated) == 1
    x, y, left = mc.habituated[0]
    assert (x, y) == pytest.approx((3.0, 3.0))
    assert left == pytest.approx(5.0)


def test_a_habituated_artwork_counts_memory_gain_times_its_strength() -> None:
    on, off = _stopped(memory_s=5.0, gain=0.25), _stopped(memory_s=0.0)
    assert off.habituated == []
    k = 1 - math.exp(-0.1 / 0.5)  # one view into an empty trace: k = 1 - exp(-dt / tau)
    full = _pull_after_one_view(off, 0.0)
    # strength 1: k * min(1 * appreciation_gain 2.0, appreciation_max 1.4)
    assert full == pytest.approx(k * 1.4, rel=1e-9)
    # habituated: strength 0.25, k * min(0.25 * 2.0, 1.4)
    assert _pull_after_one_view(on, 0.0) == pytest.approx(k * 0.5, rel=1e-9)
    # a liked view in another direction (north, away from the spot) pulls in full
    assert _pull_after_one_view(on, math.pi / 2) == pytest.approx(full, rel=1e-9)
    # behind the robot: the ray does not pass the spot
    assert _pull_after_one_view(on, math.pi) == pytest.approx(full, rel=1e-9)


def test_habituation_wears_off_after_memory_s() -> None:
    mc = _stopped(memory_s=5.0, gain=0.0)
    far = _scan(4.0)  # nothing close in front: no new stop
    for _ in range(45):
        mc.step(heading_rad=math.pi / 2, x_m=2.0, y_m=3.0, scan=far)
    assert len(mc.habituated) == 1
    assert _pull_after_one_view(mc, 0.0) == 0.0
    for _ in range(10):
        mc.step(heading_rad=math.pi / 2, x_m=2.0, y_m=3.0, scan=far)
    assert mc.habituated == []
    assert _pull_after_one_view(mc, 0.0) > 0.2


def test_memory_params_are_checked() -> None:
    with pytest.raises(ValueError, match="memory_s"):
        HabituationParams(memory_s=-1.0)
    with pytest.raises(ValueError, match="memory_gain"):
        HabituationParams(memory_gain=1.5)
    with pytest.raises(ValueError, match="memory_radius_m"):
        HabituationParams(memory_radius_m=0.0)
