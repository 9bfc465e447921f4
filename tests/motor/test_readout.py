"""Read-outs: rotation toward the peak, eq. 17 speed falling as an obstacle nears the front."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.motor import readout as ro
from berenson.neural import field as nf

P = nf.FieldParams()


def _peak_at(deg: float) -> np.ndarray:
    s = nf.new_state(P)
    b = nf.gaussian_bump(math.radians(deg), sigma_rad=math.radians(15), n_neurons=P.n_neurons)
    for _ in range(30):
        nf.step(s, b, 0.1, P)
    return nf.output(s.u, P)


@pytest.mark.parametrize("readout", ["cosine", "gaussian"])
@pytest.mark.parametrize("offset", [-35.0, 35.0])
def test_rotation_turns_toward_the_peak(readout: str, offset: float) -> None:
    heading = 30.0
    act = _peak_at(heading + offset)
    w = ro.rotation_speed(act, math.radians(heading), ro.ReadoutParams(readout=readout))
    assert np.sign(w) == np.sign(offset)  # peak CCW (left) -> positive angular speed


def test_raw_readout_is_the_central_difference() -> None:
    act = nf.gaussian_bump(0.0, sigma_rad=math.radians(30), n_neurons=P.n_neurons)
    p = ro.ReadoutParams(readout="raw", rotation_gain=1.0, max_angular_rad_s=10)
    x = math.radians(-30)
    expected = act.max() * (-x) / math.radians(30) ** 2 * math.exp(-0.5)  # d/dx of the Gaussian
    assert ro.rotation_speed(act, x, p) == pytest.approx(expected, rel=0.01)


def test_rotation_zero_on_the_peak_and_far_peaks_still_turn() -> None:
    act = _peak_at(0.0)
    assert abs(ro.rotation_speed(act, 0.0)) < 1e-6
    assert ro.rotation_speed(act, math.radians(-150)) > 0.3  # peak 150 deg to the left: turn left
    assert ro.rotation_speed(np.zeros(P.n_neurons), 0.0) == 0.0


def test_rotation_is_clipped() -> None:
    p = ro.ReadoutParams(rotation_gain=100.0, max_angular_rad_s=0.7)
    assert ro.rotation_speed(_peak_at(60.0), 0.0, p) == pytest.approx(0.7)


def test_closed_loop_heading_converges_to_peak() -> None:
    act = _peak_at(70.0)
    h = 0.0
    for _ in range(100):
        h += 0.1 * ro.rotation_speed(act, h)
    assert abs(math.degrees(h) - 70.0) < 3.0


def test_linear_speed_eq17_known_answers() -> None:
    n = P.n_neurons
    p = ro.ReadoutParams()
    assert ro.linear_speed(np.zeros(n), p) == pytest.approx(0.3)  # Vmax, seeds
    a = ro.sensor_field(np.array([0.0]), np.array([1.0]), n)
    assert ro.linear_speed(a, p) == pytest.approx(0.0)  # touching, dead ahead
    a = ro.sensor_field(np.array([0.0]), np.array([0.4]), n)
    assert ro.linear_speed(a, p) == pytest.approx(0.3 * 0.6)
    a = ro.sensor_field(np.array([math.pi]), np.array([1.0]), n)
    assert ro.linear_speed(a, p) == pytest.approx(0.3, abs=1e-3)  # behind: C(x) ~ 0


def test_speed_falls_as_obstacle_nears_the_front() -> None:
    from berenson.motor.behaviours import BehaviourParams, obstacle_activity

    bp = BehaviourParams()
    ranges = np.linspace(1.5, 0.1, 15)
    speeds = [
        ro.linear_speed(
            ro.sensor_field(np.array([0.0]), obstacle_activity(np.array([r]), bp), P.n_neurons)
        )
        for r in ranges
    ]
    assert (
        np.all(np.diff(speeds) <= 1e-12) and speeds[0] == pytest.approx(0.3) and speeds[-1] == 0.0
    )
    side = [
        ro.linear_speed(ro.sensor_field(np.array([math.radians(a)]), np.array([0.8]), P.n_neurons))
        for a in (0, 30, 60, 90)
    ]
    assert np.all(np.diff(side) > 0)  # the same obstacle slows less the further from the front


def test_guard_speed() -> None:
    p = ro.ReadoutParams(guard_time_s=1.0, guard_stop_m=0.05)
    assert ro.guard_speed(np.array([0.0]), np.array([0.25]), p) == pytest.approx(0.2)
    assert ro.guard_speed(np.array([math.pi / 2]), np.array([0.0]), p) == math.inf  # beside: no cap
    assert (
        ro.guard_speed(np.array([0.0]), np.array([0.0]), ro.ReadoutParams(guard_time_s=0))
        == math.inf
    )


def test_laser_seen_from_the_body_centre() -> None:
    p = ro.ReadoutParams(guard_laser_forward_m=0.2, guard_body_radius_m=0.3)
    # straight ahead: 0.5 m from the scanner = 0.4 m from the body's front edge
    a, r = ro.laser_from_centre(np.array([0.0]), np.array([0.5]), p)
    assert a[0] == pytest.approx(0.0) and r[0] == pytest.approx(0.4)
    # a thin wall end at (0.16, 0.26) from the centre, touching the body: the scanner sees it
    # at about 99 degrees (behind its side line), the centre at 58 degrees, 0.005 m off
    end = np.array([0.16, 0.26])
    rel = end - [0.2, 0.0]
    a, r = ro.laser_from_centre(
        np.array([math.atan2(rel[1], rel[0])]), np.array([math.hypot(*rel)]), p
    )
    assert math.degrees(a[0]) == pytest.approx(58.4, abs=0.1)
    assert r[0] == pytest.approx(math.hypot(*end) - 0.3)
    assert (
        ro.guard_speed(np.array([math.atan2(rel[1], rel[0])]), np.array([math.hypot(*rel)]), p)
        == math.inf
    )
    assert ro.guard_speed(a, r, p) == 0.0  # seen from the centre it stops the robot
    off = ro.ReadoutParams(guard_laser_forward_m=0.0)
    b, q = ro.laser_from_centre(np.array([1.0]), np.array([0.7]), off)
    assert b[0] == 1.0 and q[0] == 0.7


def test_params_validated() -> None:
    with pytest.raises(ValueError, match="guard_laser_forward_m"):
        ro.ReadoutParams(guard_laser_forward_m=0.4, guard_body_radius_m=0.3)
    with pytest.raises(ValueError, match="readout"):
        ro.ReadoutParams(readout="nope")
    with pytest.raises(ValueError, match="max_linear_m_s"):
        ro.ReadoutParams(max_linear_m_s=0)


def test_sensor_linear_speed_is_linear_speed_of_the_sensor_field() -> None:
    from berenson.motor.behaviours import BehaviourParams, obstacle_activity

    rng = np.random.default_rng(1)
    n = P.n_neurons
    angles = rng.uniform(-math.pi, math.pi, 60)
    for _ in range(20):
        act = obstacle_activity(rng.uniform(0.0, 1.5, 60), BehaviourParams())
        assert ro.sensor_linear_speed(angles, act, n) == ro.linear_speed(
            ro.sensor_field(angles, act, n)
        )
    assert ro.sensor_linear_speed(angles, np.zeros(60), n) == ro.linear_speed(np.zeros(n))


@pytest.mark.parametrize(("heading_deg", "peak_deg"), [(10.0, 40.0), (-170.0, 160.0), (0.0, -35.0)])
def test_cosine_readout_known_answer_on_a_one_neuron_field(heading_deg, peak_deg) -> None:
    # One active neuron at peak_deg: the normalised cosine readout is gain * sin(peak - heading).
    a = np.zeros(360)
    a[int(peak_deg) + 180] = 0.7
    w = ro.rotation_speed(a, math.radians(heading_deg))
    offset = math.radians(peak_deg - heading_deg)
    assert w == pytest.approx(ro.ReadoutParams().rotation_gain * math.sin(offset), abs=1e-12)
    assert abs(w) < ro.ReadoutParams().max_angular_rad_s  # below the clip: the gain shows


def test_cosine_readout_known_answer_on_a_two_neuron_field() -> None:
    # a = 1 at +30 deg, 3 at -90 deg, heading 0: (1 sin 30 + 3 sin(-90)) / 4 = -0.625 per unit.
    a = np.zeros(360)
    a[210], a[90] = 1.0, 3.0
    params = ro.ReadoutParams(rotation_gain=1.2, max_angular_rad_s=5.0)
    assert ro.rotation_speed(a, 0.0, params) == pytest.approx(1.2 * -0.625, abs=1e-12)
