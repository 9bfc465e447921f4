"""Issue 13, fifth pass: a stop ends when its view is no longer liked; a robot that stands
still against something at its shoulder turns clear (known answers on scripted scans)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import RangeScan
from berenson.motor.controller import HabituationParams, MotorController, MotorParams
from berenson.neural import field as nf

IR_A = np.arange(15) * 2 * math.pi / 15
US_A = np.arange(9) * 2 * math.pi / 9
LA_A = np.linspace(-2.0, 2.0, 121)


def _scan(front_m: float = 4.0, *, touching_deg: float | None = None) -> RangeScan:
    """Nothing near except, optionally, a laser wall ``front_m`` straight ahead and something
    touching the body at ``touching_deg``: the infrared and ultrasonic sensors on the body's
    edge within 25 degrees of it read 0 (the laser, ahead of the centre, does not see it)."""
    ir, us, la = np.full(15, 0.8), np.full(9, 3.0), np.full(121, 4.0)
    la[np.abs(LA_A) < 0.05] = front_m
    if touching_deg is not None:
        t = math.radians(touching_deg)
        for r, a in ((ir, IR_A), (us, US_A)):
            r[np.abs(nf.wrap_rad(a - t)) < math.radians(25)] = 0.0
    return RangeScan(ir, IR_A, 0.8, us, US_A, 3.0, la, LA_A, 4.0)


# ----------------------------------------------------------------------- release


def _stop(release: float, liked_share_min: float = 0.0) -> MotorController:
    hab = HabituationParams(enabled=True, stop_s=3.0, refractory_s=2.0, memory_s=0.0,
                            release_attraction=release, liked_share_min=liked_share_min)  # fmt: skip
    mc = MotorController(MotorParams(habituation=hab), rng=0)
    for _ in range(30):
        mc.observe(0.0, 160.0, "positive", 1.0, 0.1)
        if mc.step(heading_rad=0.0, x_m=2.0, y_m=3.0, scan=_scan(1.0)).habituating:
            return mc
    raise AssertionError("no stop")


def _ticks_stopped(
    mc: MotorController, label: str, *, share: bool = False
) -> tuple[int, list[float]]:
    """Ticks the stop goes on for while vision answers ``label``; the pull (``share``: the
    liked share) after each."""
    n, pulls = 0, []
    for _ in range(60):
        mc.observe(0.0, 160.0, label, 1.0, 0.1)
        pulls.append(mc.liked_share if share else mc.appreciation.attraction)
        if not mc.step(heading_rad=0.0, x_m=2.0, y_m=3.0, scan=_scan(1.0)).habituating:
            return n, pulls
        n += 1
    return n, pulls


def test_a_stop_whose_view_turns_disliked_ends_early() -> None:
    # Without release the stop lasts stop_s = 3 s: 30 more ticks after the first.
    assert _ticks_stopped(_stop(0.0), "negative")[0] == 30
    mc = _stop(0.2)
    n, pulls = _ticks_stopped(mc, "negative")
    # it ends on the first tick whose pull is below release_attraction (that tick still
    # stands; the next moves)
    first_below = next(i for i, pull in enumerate(pulls) if pull < 0.2)
    assert n == first_below + 1 and n < 30
    assert mc.releases == 1


def test_a_stop_needs_and_keeps_a_mostly_liked_view() -> None:
    # The liked share is a leaky average of "positive" answers: after n positive answers
    # 0.1 s apart (tau 1 s) it is 1 - exp(-0.1 n), so it passes 0.5 at the 7th.
    mc = _stop(0.0, liked_share_min=0.5)
    assert mc.liked_share >= 0.5 and mc.stops == 1
    plain = _stop(0.0)
    assert plain.liked_share < 0.5  # the ungated stop starts earlier, on fewer answers
    start = mc.liked_share
    n, shares = _ticks_stopped(mc, "negative", share=True)
    assert shares[0] == pytest.approx(start * math.exp(-0.1))
    first_below = next(i for i, v in enumerate(shares) if v < 0.5)
    assert n == first_below + 1 and n < 30
    # a stop whose answers stay positive is not cut
    mc = _stop(0.0, liked_share_min=0.5)
    assert _ticks_stopped(mc, "positive", share=True)[0] == 30
    assert HabituationParams().liked_share_min == 0.5  # on by default since the sixth pass
    for bad in ({"liked_share_min": 1.5}, {"liked_share_tau_s": 0.0}):
        with pytest.raises(ValueError):
            HabituationParams(**bad)


def test_a_stop_whose_view_stays_liked_lasts_stop_s() -> None:
    mc = _stop(0.2)
    assert _ticks_stopped(mc, "positive")[0] == 30
    assert mc.releases == 0


# ----------------------------------------------------------------------- unblock


def _blocked(unblock_s: float) -> tuple[MotorController, list[float], list[float]]:
    """Route due east, something touching the body 60 degrees to the left: the guard stops
    the robot and the field's target stays straight ahead. Returns the headings it takes
    (the robot turns in place at the commanded rate; it does not advance) and the unblock
    rule's targets (world headings)."""
    mc = MotorController(MotorParams(use_exploration=False, unblock_s=unblock_s),
                         route=np.array([[20.0, 0.0], [40.0, 0.0]]), rng=0)  # fmt: skip
    mc.switch.phase = "route"
    mc.switch.elapsed_s = -1e9  # keep the route phase
    heading, headings, targets = 0.0, [], []
    for _ in range(60):
        rel = math.degrees(nf.wrap_rad(math.radians(60) - heading))
        out = mc.step(heading_rad=heading, x_m=0.0, y_m=0.0, scan=_scan(touching_deg=rel))
        if mc._unblock is not None and (not targets or targets[-1] != mc._unblock[0]):
            targets.append(mc._unblock[0])
        heading = float(nf.wrap_rad(heading + out.angular_rad_s * mc.params.dt_s))
        headings.append(heading)
    return mc, headings, targets


def test_without_the_rule_the_robot_waits_facing_its_route() -> None:
    mc, headings, targets = _blocked(0.0)
    assert mc.unblocks == 0 and targets == []
    assert max(abs(math.degrees(h)) for h in headings) < 5


def test_after_unblock_s_still_the_robot_turns_away_until_it_could_go_on() -> None:
    mc, headings, targets = _blocked(2.0)
    # Still from the first tick (the guard: something touches it ahead), so the rule fires
    # once after 2 s, with the robot still heading about 0.
    assert mc.unblocks == 1 and len(targets) == 1
    # The contact (35..85 deg, left) is read by the infrared at 48 and 72 deg and the
    # ultrasonic at 40 and 80 deg. Going straight on is free once each of them is behind the
    # side line (cos < 0.05: 87.1 deg or more off): 40 - turn >= 87.1, a turn of -47.1 deg
    # or more; in 10 deg steps, -50 deg.
    assert math.degrees(targets[0] - headings[19]) == pytest.approx(-50.0, abs=1.0)
    assert math.degrees(min(headings)) < -50  # it turned right, away from the left shoulder
    # the target held unblock_hold_s = 3 s, then the route (east) takes the field back
    assert abs(math.degrees(headings[-1])) < abs(math.degrees(min(headings)))


def test_unblock_params_are_checked() -> None:
    with pytest.raises(ValueError, match="unblock_s"):
        MotorParams(unblock_s=-1.0)
    with pytest.raises(ValueError, match="unblock_gain"):
        MotorParams(unblock_gain=0.0)
    with pytest.raises(ValueError, match="release_attraction"):
        HabituationParams(release_attraction=0.9)
