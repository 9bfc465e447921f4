"""The simulated robot: determinism, collisions, impossible poses, the teaching signal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.body.robot import Pose
from berenson.errors import BerensonError
from berenson.world.geometry import point_segment_distance
from berenson.world.sim import SimParams, SimRobot
from berenson.world.visitors import VisitorParams

NO_PEOPLE = SimParams(visitors=VisitorParams(n_visitors=0))


def _drive(robot: SimRobot, n: int) -> list[np.ndarray]:
    images = []
    for i in range(n):
        robot.command(0.3, 0.4 * math.sin(0.05 * i))
        robot.step(0.1)
        if i % 10 == 0:
            images.append(robot.read_camera())
            robot.read_ranges()
            robot.read_compass()
    return images


def test_same_seed_gives_identical_runs(museum) -> None:
    a, b, c = (SimRobot(museum, rng=s) for s in (11, 11, 12))
    ia, ib, ic = _drive(a, 120), _drive(b, 120), _drive(c, 120)
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    np.testing.assert_array_equal(a.visitors.positions, b.visitors.positions)
    for x, y in zip(ia, ib, strict=True):
        np.testing.assert_array_equal(x, y)
    assert a.read_odometry() == b.read_odometry()
    assert not np.array_equal(a.visitors.positions, c.visitors.positions)
    assert any(np.any(x != y) for x, y in zip(ia, ic, strict=True))


def test_collisions_stop_the_robot(tmp_path, museum) -> None:
    start = Pose(2.0, 10.0, math.pi)  # 2 m from the west wall, facing it
    robot = SimRobot(museum, start, rng=0, params=NO_PEOPLE)
    for _ in range(200):
        robot.command(0.3, 0.0)
        robot.step(0.1)
    r = robot.params.base.body_radius_m
    assert robot.collisions > 0
    assert robot.pose.x_m >= r - 1e-9  # never through the wall
    assert robot.pose.x_m == pytest.approx(
        r, abs=robot.params.max_substep_m + 1e-6
    )  # stopped at it
    x_before = robot.pose.x_m
    robot.step(0.1)
    assert robot.pose.x_m == x_before
    # Turning on the spot is still possible, and backing away works.
    robot.command(-0.3, 0.0)
    robot.step(0.1)
    assert robot.pose.x_m > x_before


def test_the_body_never_passes_through_anything(museum) -> None:
    robot = SimRobot(museum, rng=3)
    rng = np.random.default_rng(0)
    r = robot.params.base.body_radius_m
    for i in range(600):
        if i % 20 == 0:
            v, w = rng.uniform(-0.1, 0.3), rng.uniform(-1, 1)
        robot.command(v, w)
        robot.step(0.1)
        xy = np.array([[robot.pose.x_m, robot.pose.y_m]])
        assert point_segment_distance(xy, museum.solid_segments()).min() >= r - 1e-9
        d = np.hypot(*(robot.visitors.positions - xy).T)
        assert np.all(d >= r + robot.params.visitors.radius_m - 1e-9)
    assert robot.time_s == pytest.approx(60.0)
    assert len(robot.trajectory) == 601


@pytest.mark.parametrize(
    ("pose", "words"),
    [
        (Pose(0.1, 10.0, 0.0), "inside a wall"),
        (Pose(50.0, 10.0, 0.0), "outside the museum"),
        (Pose(14.0, 5.0, 0.0), "inside a wall"),
        (Pose(20.5, 15.75, 0.0), "obstacle"),
    ],
)
def test_impossible_start_pose(museum, pose: Pose, words: str) -> None:
    with pytest.raises(BerensonError, match=words):
        SimRobot(museum, pose, rng=0)


def test_commands_expressions_and_clock(museum) -> None:
    robot = SimRobot(museum, rng=0, params=NO_PEOPLE)
    robot.command(5.0, 0.0)  # clipped to 0.3 m/s
    robot.step(0.1)
    assert robot.time_s == pytest.approx(0.1)
    assert math.hypot(robot.pose.x_m - 3.0, robot.pose.y_m - 10.0) == pytest.approx(0.03)
    robot.set_expression("sadness")
    robot.set_expression("joy", {1: 1200, 2: 1800})
    assert robot.expressions == [(pytest.approx(0.1), "sadness"), (pytest.approx(0.1), "joy")]
    assert robot.servo_log[-1][1] == {1: 1200, 2: 1800}
    with pytest.raises(ValueError):
        robot.set_expression("")
    with pytest.raises(ValueError):
        robot.step(0.0)


def test_ground_truth_and_teaching_signal(museum) -> None:
    art = museum.artwork("camera")
    robot = SimRobot(museum, art.viewing_pose(2.5), rng=0)
    truth = robot.ground_truth()
    assert truth[0].artwork_id == "camera"
    frame = robot.read_camera_frame()
    assert frame.image.shape == (240, 320) and frame.truth[0].artwork_id == "camera"
    sig = robot.teaching_signal()
    assert sig is not None and sig[0] == "camera" and sig[2] in ("positive", "negative")
    assert sig[2] == next(v for v in robot.visitors if v.id == sig[1]).judge("camera")
    lonely = SimRobot(museum, art.viewing_pose(2.5), rng=0, params=NO_PEOPLE)
    assert lonely.teaching_signal() is None


def test_sim_params_validated() -> None:
    with pytest.raises(ValueError, match="max_substep_m"):
        SimParams(max_substep_m=1.0)


def test_museum_without_artworks(tiny_spec, tmp_path) -> None:
    from berenson.world.museum import museum_from_dict

    spec = dict(tiny_spec, artworks=[], standing_objects=[])
    m = museum_from_dict(spec, path=tmp_path / "m.yaml", base_dir=tmp_path)
    robot = SimRobot(m, rng=0)
    before = robot.visitors.positions.copy()
    for _ in range(5):
        robot.command(0.2, 0.1)
        robot.step()
    np.testing.assert_array_equal(before, robot.visitors.positions)
    assert robot.ground_truth() == [] and robot.read_camera().shape == (240, 320)
    assert robot.teaching_signal() is None


def test_start_pose_error_names_the_museum_file(tiny_spec, tmp_path) -> None:
    import yaml

    from berenson.world.museum import load_museum

    (tmp_path / "m.yaml").write_text(yaml.safe_dump(tiny_spec))
    m = load_museum(tmp_path / "m.yaml")
    with pytest.raises(BerensonError, match=r"m\.yaml: start pose .* inside a wall"):
        SimRobot(m, Pose(9.9, 3.0, 0.0), rng=0)


def test_noiseless_odometry_and_compass_track_the_true_pose(museum) -> None:
    robot = SimRobot(
        museum, rng=0, params=SimParams(visitors=VisitorParams(n_visitors=0)).noiseless
    )
    for i in range(100):
        robot.command(0.25, 0.3 * math.cos(0.1 * i))
        robot.step()
    o, p = robot.read_odometry(), robot.pose
    assert (o.x_m, o.y_m) == pytest.approx((p.x_m, p.y_m), abs=1e-6)
    assert robot.read_compass() == pytest.approx(p.theta_rad, abs=1e-9)


def test_visitors_block_the_robot(museum) -> None:
    from berenson.world.visitors import Visitor

    robot = SimRobot(
        museum,
        Pose(6.0, 10.0, 0.0),
        rng=0,
        visitors=[Visitor("v0", {a: 0.0 for a in museum.artwork_ids})],
    )
    robot.visitors.positions[0] = [7.0, 10.0]
    robot.visitors.dwell_s[0] = 1e9  # standing still, looking at something
    for _ in range(50):
        robot.command(0.3, 0.0)
        robot.step()
    gap = math.hypot(robot.pose.x_m - 7.0, robot.pose.y_m - 10.0)
    assert robot.collisions > 0
    assert gap >= robot.params.base.body_radius_m + robot.params.visitors.radius_m - 1e-9
    assert robot.read_ranges().laser_m[60] < 0.3  # the laser sees the person just ahead
