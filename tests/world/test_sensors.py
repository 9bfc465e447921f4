"""Range sensors: a wall at a known distance gives the right reading on every sensor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import Pose
from berenson.world.sensors import RangeSensors, SensorParams

ROOM = np.array([[0, 0, 10, 0], [10, 0, 10, 10], [10, 10, 0, 10], [0, 10, 0, 0]], dtype=float)
CLEAN = SensorParams().noiseless


def _box_range(origin: np.ndarray, ang: float) -> float:
    """Distance from ``origin`` along ``ang`` to the walls of the 10 m x 10 m room."""
    d = np.array([math.cos(ang), math.sin(ang)])
    ts = []
    for axis, wall in ((0, 0.0), (0, 10.0), (1, 0.0), (1, 10.0)):
        if abs(d[axis]) > 1e-12:
            t = (wall - origin[axis]) / d[axis]
            if t > 0:
                ts.append(t)
    return min(ts)


@pytest.mark.parametrize("theta", [0.0, 0.7, math.pi / 2, -2.0])
def test_every_sensor_reads_the_known_wall_distance(theta: float) -> None:
    pose = Pose(9.0, 5.0, theta)
    scan = RangeSensors(CLEAN).scan(pose, ROOM)
    c = np.array([pose.x_m, pose.y_m])
    R = CLEAN.body_radius_m
    for kind, max_m in (("infrared", CLEAN.infrared_max_m),):
        for a, r in zip(
            getattr(scan, f"{kind}_angles_rad"), getattr(scan, f"{kind}_m"), strict=True
        ):
            o = c + R * np.array([math.cos(theta + a), math.sin(theta + a)])
            assert r == pytest.approx(min(_box_range(o, theta + a), max_m), abs=1e-9)
    half = CLEAN.ultrasonic_cone_rad / 2
    for a, r in zip(scan.ultrasonic_angles_rad, scan.ultrasonic_m, strict=True):
        o = c + R * np.array([math.cos(theta + a), math.sin(theta + a)])
        cone = [
            _box_range(o, theta + a + b) for b in np.linspace(-half, half, CLEAN.ultrasonic_rays)
        ]
        assert r == pytest.approx(min(min(cone), CLEAN.ultrasonic_max_m), abs=1e-9)
    o = c + CLEAN.laser_forward_m * np.array([math.cos(theta), math.sin(theta)])
    for a, r in zip(scan.laser_angles_rad, scan.laser_m, strict=True):
        assert r == pytest.approx(min(_box_range(o, theta + a), CLEAN.laser_max_m), abs=1e-9)


def test_wall_straight_ahead_simple_numbers() -> None:
    scan = RangeSensors(CLEAN).scan(Pose(9.0, 5.0, 0.0), ROOM)
    assert scan.infrared_angles_rad[0] == 0.0 and scan.infrared_m[0] == pytest.approx(0.7)
    assert scan.ultrasonic_m[0] == pytest.approx(0.7)
    mid = len(scan.laser_m) // 2
    assert scan.laser_angles_rad[mid] == pytest.approx(0.0)
    assert scan.laser_m[mid] == pytest.approx(0.8)
    assert (
        scan.infrared_m[len(scan.infrared_m) // 2] == CLEAN.infrared_max_m
    )  # behind: nothing near


def test_counts_and_angles_match_the_seeds() -> None:
    scan = RangeSensors().scan(Pose(5.0, 5.0, 0.0), ROOM, rng=0)
    assert len(scan.infrared_m) == 15 and len(scan.ultrasonic_m) == 9
    assert np.all(np.abs(scan.infrared_angles_rad) <= math.pi)
    assert len(np.unique(np.round(scan.infrared_angles_rad, 6))) == 15  # all around the body
    assert np.all(scan.infrared_m <= scan.infrared_max_m) and np.all(scan.laser_m >= 0)


def test_people_are_seen_and_noise_is_seeded() -> None:
    s = RangeSensors()
    person = np.array([[6.0, 5.0, 0.25]])
    clean = RangeSensors(CLEAN).scan(Pose(5.0, 5.0, 0.0), ROOM, person)
    assert clean.laser_m[len(clean.laser_m) // 2] == pytest.approx(
        1.0 - 0.25 - CLEAN.laser_forward_m
    )
    a = s.scan(Pose(5.0, 5.0, 0.0), ROOM, person, rng=3)
    b = s.scan(Pose(5.0, 5.0, 0.0), ROOM, person, rng=3)
    np.testing.assert_array_equal(a.laser_m, b.laser_m)
    assert np.abs(a.laser_m - clean.laser_m).max() < 0.1
    assert np.any(a.laser_m != clean.laser_m)
    ang, act = a.activity()
    assert ang.shape == act.shape and act.min() >= 0 and act.max() <= 1


@pytest.mark.parametrize(
    "kwargs",
    [{"n_infrared": 0}, {"laser_max_m": 0.0}, {"laser_fov_rad": 7.0}, {"laser_forward_m": 0.5}],
)
def test_sensor_params_are_validated(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="SensorParams"):
        SensorParams(**kwargs)


def test_segments_out_of_reach_change_no_reading() -> None:
    """The scan skips segments farther than any sensor reaches: same readings as casting on
    every segment (the museum's walls, many of them far away)."""
    from berenson.world.geometry import ray_circles, ray_segments
    from berenson.world.museum import default_museum

    segs = default_museum().solid_segments()
    sen = RangeSensors(CLEAN)
    people = np.array([[10.0, 5.0, 0.25], [12.0, 6.0, 0.25]])
    rng = np.random.default_rng(0)
    p = CLEAN
    for _ in range(200):
        pose = Pose(
            float(rng.uniform(0.4, 39.6)), float(rng.uniform(0.4, 19.6)), float(rng.uniform(-3, 3))
        )
        scan = sen.scan(pose, segs, people)
        # the same rays, every segment
        th, c = pose.theta_rad, np.array([pose.x_m, pose.y_m])
        mount = sen._mount + th
        origins = np.empty((len(sen._beam), 2))
        origins[: len(mount)] = c + p.body_radius_m * np.stack(
            [np.cos(mount), np.sin(mount)], axis=1
        )
        origins[len(mount) :] = c + p.laser_forward_m * np.array([math.cos(th), math.sin(th)])
        beam = sen._beam + th
        dirs = np.stack([np.cos(beam), np.sin(beam)], axis=1)
        t, _, _ = ray_segments(origins, dirs, segs, t_min=0.0)
        t = np.minimum(t, ray_circles(origins, dirs, people[:, :2], people[:, 2])[0])
        n_ir, n_us = sen._n_ir, sen._n_us
        np.testing.assert_array_equal(scan.infrared_m, np.minimum(t[:n_ir], p.infrared_max_m))
        us = t[n_ir : n_ir + n_us].reshape(len(sen._us), -1).min(axis=1)
        np.testing.assert_array_equal(scan.ultrasonic_m, np.minimum(us, p.ultrasonic_max_m))
        np.testing.assert_array_equal(scan.laser_m, np.minimum(t[n_ir + n_us :], p.laser_max_m))
