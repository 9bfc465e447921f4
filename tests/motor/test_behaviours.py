"""Behaviours feeding the field, behaviour switching, and the motor loop in the museum."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import RangeScan
from berenson.motor import behaviours as bh
from berenson.motor.controller import HabituationParams, MotorController, MotorParams
from berenson.neural import field as nf

N = 360
BP = bh.BehaviourParams()


def _scan(front_m: float = 3.0, angle: float = 0.0) -> RangeScan:
    ir_a = np.arange(15) * 2 * math.pi / 15
    us_a = np.arange(9) * 2 * math.pi / 9
    la_a = np.linspace(-2.0, 2.0, 121)
    la = np.full(121, 4.0)
    la[np.argmin(np.abs(la_a - angle))] = front_m
    return RangeScan(np.full(15, 0.8), ir_a, 0.8, np.full(9, 3.0), us_a, 3.0, la, la_a, 4.0)


def test_camera_angle_right_is_clockwise() -> None:
    assert bh.camera_angle_rad(160) == 0.0
    assert bh.camera_angle_rad(320) == pytest.approx(-math.radians(30))
    assert bh.camera_angle_rad(0) == pytest.approx(math.radians(30))


def test_appreciation_attracts_positive_and_repels_negative() -> None:
    app = bh.Appreciation(BP, N)
    for _ in range(20):
        app.observe(0.0, 0.0, "positive", 1.0, 1 / 15)
    assert abs(math.degrees(nf.angles_rad(N)[np.argmax(app.input())]) - 30) <= 1
    app = bh.Appreciation(BP, N)
    for _ in range(20):
        app.observe(0.0, 320.0, "negative", 1.0, 1 / 15)
    assert (
        app.input().max() <= 0
        and abs(math.degrees(nf.angles_rad(N)[np.argmin(app.input())]) + 30) <= 1
    )
    app = bh.Appreciation(BP, N)
    app.observe(0.0, 100.0, "neutral", 1.0, 0.1)
    assert not app.input().any()


def test_route_follower_heads_to_waypoints_and_advances() -> None:
    r = bh.RouteFollower(np.array([[5.0, 0.0], [5.0, 5.0]]), BP, N)
    assert r.target_heading(0.0, 0.0) == pytest.approx(0.0)
    assert r.target_heading(4.5, 0.0) == pytest.approx(math.atan2(5, 0.5))  # first reached
    assert r.index == 1


def test_obstacle_repels_at_its_world_heading() -> None:
    rep = bh.obstacle_input(math.radians(90), np.array([math.radians(-45)]), np.array([1.0]), BP, N)
    assert rep.max() <= 0
    assert abs(math.degrees(nf.angles_rad(N)[np.argmin(rep)]) - 45) <= 1
    act = bh.obstacle_activity(np.array([2.0, 1.0, 0.15, 0.0]), BP)
    np.testing.assert_allclose(act, [0, 0, 1, 1])


def test_scan_activity_ignores_max_range_readings() -> None:
    _, act = bh.scan_activity(_scan(front_m=4.0), BP)
    assert not act.any()
    _, act = bh.scan_activity(_scan(front_m=0.5), BP)
    assert act.max() > 0.5


def test_switch_alternates() -> None:
    sw = bh.BehaviourSwitch(bh.SwitchParams(appreciation_s=1.0, route_s=0.5))
    phases = [sw.step(0.1) for _ in range(20)]
    assert phases[0] == "appreciation" and "route" in phases
    assert sw.weights() in ((1.0, 0.0), (0.0, 1.0))


def test_joystick_drives_the_loop() -> None:
    mc = MotorController(MotorParams(), rng=0)
    h = 0.0
    for _ in range(60):
        out = mc.step(
            heading_rad=h,
            x_m=0.0,
            y_m=0.0,
            scan=_scan(),
            joystick=bh.JoystickCommand(math.radians(90), 0.5),
        )
        h += 0.1 * out.angular_rad_s
    assert abs(math.degrees(h) - 90) < 8
    assert out.linear_m_s == pytest.approx(0.15, abs=0.01)
    with pytest.raises(ValueError, match="speed"):
        bh.JoystickCommand(0.0, 2.0)


def test_controller_slows_for_front_obstacle_and_is_deterministic() -> None:
    def run(front: float, seed: int) -> list[float]:
        mc = MotorController(MotorParams(), rng=seed)
        return [
            mc.step(heading_rad=0.0, x_m=0, y_m=0, scan=_scan(front)).linear_m_s for _ in range(5)
        ]

    assert run(3.0, 0)[-1] == pytest.approx(0.3)
    assert run(0.5, 0)[-1] < 0.2
    assert run(0.5, 1) == run(0.5, 1)


def test_habituation_stops_in_front_of_liked_artwork() -> None:
    p = MotorParams(habituation=HabituationParams(enabled=True, stop_s=1.0, refractory_s=2.0))
    mc = MotorController(p, rng=0)
    stopped = []
    for _ in range(30):
        mc.observe(0.0, 160.0, "positive", 1.0, 0.1)
        out = mc.step(heading_rad=0.0, x_m=0, y_m=0, scan=_scan(1.0))
        stopped.append(out.habituating)
    assert any(stopped) and mc.stops >= 1
    assert not all(stopped)  # it moves on after stop_s
    assert out.linear_m_s >= 0


def test_motor_loop_in_the_museum_never_collides() -> None:
    from berenson.world.museum import default_museum
    from berenson.world.sim import SimRobot

    m = default_museum()
    robot = SimRobot(m, rng=3)
    mc = MotorController(MotorParams(), route=m.route, rng=3)
    for _ in range(600):
        o = robot.read_odometry()
        out = mc.step(
            heading_rad=robot.read_compass(), x_m=o.x_m, y_m=o.y_m, scan=robot.read_ranges()
        )
        robot.command(out.linear_m_s, out.angular_rad_s)
        robot.step(0.1)
    tr = robot.trajectory
    assert robot.collisions == 0
    assert np.hypot(*np.diff(tr[:, :2], axis=0).T).sum() > 5.0


def test_switch_holds_appreciation_while_a_liked_artwork_pulls() -> None:
    sw = bh.BehaviourSwitch(
        bh.SwitchParams(appreciation_s=1.0, route_s=0.5, appreciation_hold_max_s=3.0)
    )
    held = [sw.step(0.1, hold=True) for _ in range(25)]
    assert all(p == "appreciation" for p in held)
    assert [sw.step(0.1, hold=True) for _ in range(7)][-1] == "route"  # capped at 3 s
    with pytest.raises(ValueError, match="appreciation_hold_max_s"):
        bh.SwitchParams(appreciation_s=10.0, appreciation_hold_max_s=5.0)


def test_obstacle_input_is_the_max_of_shifted_gaussians() -> None:
    rng = np.random.default_rng(2)
    n = 360
    table = bh._offset_table(n, BP.obstacle_sigma_deg)
    angles = rng.uniform(-math.pi, math.pi, 30)
    act = np.where(rng.random(30) < 0.5, rng.random(30), 0.0)
    got = bh.obstacle_input(0.7, angles, act, BP, n)
    idx = np.round((0.7 + angles + math.pi) / (2 * math.pi) * n).astype(np.intp) % n
    keep = act > 0
    ref = act[keep, None] * table[(np.arange(n)[None, :] - idx[keep, None]) % n]
    np.testing.assert_array_equal(got, -BP.obstacle_gain * ref.max(axis=0))


def test_after_a_negative_winner_the_other_object_attracts() -> None:
    app = bh.Appreciation(BP, N)
    for _ in range(20):  # disliked on the right (-30 deg), a neutral object on the left (+30)
        app.observe(0.0, 320.0, "negative", 1.0, 1 / 15, other_px=0.0)
    inp = app.input()
    ang = np.degrees(nf.angles_rad(N))
    assert abs(ang[np.argmax(inp)] - 30) <= 3 and inp.max() > 0.5  # the repulsion nudges it
    assert abs(ang[np.argmin(inp)] + 30) <= 5 and inp.min() < 0
    off = bh.Appreciation(bh.BehaviourParams(other_object_gain=0.0), N)
    off.observe(0.0, 320.0, "negative", 1.0, 1 / 15, other_px=0.0)
    assert off.input().max() <= 0  # the behaviour before issue 13


def test_switch_moves_on_when_nothing_liked_is_seen() -> None:
    sw = bh.BehaviourSwitch(bh.SwitchParams(appreciation_s=10.0, appreciation_idle_s=2.0))
    seen = [sw.step(0.1, seen=True) for _ in range(50)]
    assert all(p == "appreciation" for p in seen)  # 5 s with something liked in view
    idle = [sw.step(0.1, seen=False) for _ in range(21)]
    assert idle[18] == "appreciation" and idle[-1] == "route"  # 2 s without: the route
    with pytest.raises(ValueError, match="appreciation_idle_s"):
        bh.SwitchParams(appreciation_idle_s=0.0)
