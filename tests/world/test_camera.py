"""The eye camera: projection known answers, perspective, occlusion, lighting, determinism."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.body.robot import Pose
from berenson.world.camera import (
    Camera,
    CameraParams,
    camera_pose,
    ground_truth,
    render,
    render_frame,
)
from berenson.world.museum import museum_from_dict

CLEAN = CameraParams().noiseless


def _expected_x(museum_art, pose: Pose, params: CameraParams = CLEAN) -> tuple[float, float]:
    """Analytic screen x of the two ends of an artwork's face."""
    cam, fw, rt = camera_pose(pose, params)
    xs = []
    for end in (museum_art.face[:2], museum_art.face[2:]):
        rel = end - cam
        xs.append(params.width_px / 2 + params.focal_px * (rel @ rt) / (rel @ fw))
    return min(xs), max(xs)


def test_focal_length_for_60_degrees() -> None:
    assert math.isclose(CLEAN.focal_px, 160 / math.tan(math.radians(30)))


@pytest.mark.parametrize("d", [1.5, 2.5, 4.0, 6.0])
@pytest.mark.parametrize("artwork_id", ["camera", "phantom"])  # a painting, a standing object
def test_artwork_straight_ahead_has_expected_size_and_centre(
    museum, d: float, artwork_id: str
) -> None:
    art = museum.artwork(artwork_id)
    pose = art.viewing_pose(d)
    truth = {t.artwork_id: t for t in ground_truth(museum, pose)}
    t = truth[artwork_id]
    f = CLEAN.focal_px
    z = d - CLEAN.eye_forward_m
    assert t.apparent_width_px == pytest.approx(f * art.width_m / z, abs=1e-6)
    top = max(0.0, 120 - f * (art.top_m - CLEAN.eye_height_m) / z)  # clipped to the frame
    bot = min(240.0, 120 - f * (art.bottom_m - CLEAN.eye_height_m) / z)
    assert t.apparent_height_px == pytest.approx(bot - top, abs=1e-3)
    assert t.centre_px[0] == pytest.approx(160 - f * CLEAN.eye_right_m / z, abs=1e-6)
    assert t.centre_px[1] == pytest.approx((top + bot) / 2, abs=1e-3)
    assert t.distance_m == pytest.approx(math.hypot(z, CLEAN.eye_right_m), abs=1e-9)
    expected_px = (f * art.width_m / z) * (bot - top)
    assert t.fraction_of_view * 320 * 240 == pytest.approx(expected_px, rel=0.05)


def test_turning_left_moves_the_artwork_right(museum) -> None:
    art = museum.artwork("camera")
    base = art.viewing_pose(3.0)
    xs = []
    for dth in (-0.2, -0.1, 0.0, 0.1, 0.2):
        pose = Pose(base.x_m, base.y_m, base.theta_rad + dth)
        t = next(v for v in ground_truth(museum, pose) if v.artwork_id == "camera")
        lo, hi = _expected_x(art, pose)
        assert t.centre_px[0] == pytest.approx((lo + hi) / 2, abs=1e-6)
        xs.append(t.centre_px[0])
    assert all(b > a + 20 for a, b in zip(xs, xs[1:], strict=False))


def test_farther_is_smaller_and_oblique_is_foreshortened(museum) -> None:
    art = museum.artwork("camera")
    near = ground_truth(museum, art.viewing_pose(2.0))[0].apparent_width_px
    far = ground_truth(museum, art.viewing_pose(4.0))[0].apparent_width_px
    assert far < near
    # Seen from 40 degrees to the side at the same distance, facing the artwork.
    c, n = art.centre_xy, art.normal
    side = np.array([-n[1], n[0]])
    a = math.radians(40)
    p = c + 2.0 * (math.cos(a) * n + math.sin(a) * side)
    pose = Pose(float(p[0]), float(p[1]), math.atan2(*(c - p)[::-1]))
    t = next(v for v in ground_truth(museum, pose) if v.artwork_id == "camera")
    lo, hi = _expected_x(art, pose)
    assert t.apparent_width_px == pytest.approx(hi - lo, abs=1e-6)
    assert t.apparent_width_px < near


def test_nothing_visible_facing_a_bare_wall(tmp_path: Path) -> None:
    m = _split_museum(tmp_path)
    assert ground_truth(m, Pose(5.0, 8.0, math.pi / 2)) == []
    img = render(m, Pose(5.0, 8.0, math.pi / 2), params=CLEAN)
    assert img.shape == (240, 320) and img.dtype == np.uint8
    assert img[120, 160] == img[120, 170]  # a plain wall


def _split_museum(tmp_path: Path):
    """One wall with a painting whose left half is black and right half white."""
    img = np.zeros((100, 200), np.uint8)
    img[:, 100:] = 255
    cv2.imwrite(str(tmp_path / "split.png"), img)
    spec = {
        "size_m": [10, 10],
        "walls": [[0, 0, 10, 0], [10, 0, 10, 10], [10, 10, 0, 10], [0, 10, 0, 0]],
        "artworks": [{"id": "split", "image": "split.png", "wall": 0, "at_m": 5.0, "width_m": 2.0}],
        "start": {"x_m": 5, "y_m": 3, "theta_deg": -90},
    }
    return museum_from_dict(spec, path=tmp_path / "m.yaml", base_dir=tmp_path)


def test_texture_is_perspective_correct(tmp_path: Path) -> None:
    m = _split_museum(tmp_path)
    art = m.artworks[0]
    params = CameraParams(frame_fraction=0.0).noiseless
    # Oblique view: the painting's middle must land where its centre projects, not halfway.
    pose = Pose(2.5, 2.0, math.atan2(-2.0, 2.5))
    img = render(m, pose, params=params)
    cam, fw, rt = camera_pose(pose, params)
    rel = art.centre_xy - cam
    x_mid = 160 + params.focal_px * (rel @ rt) / (rel @ fw)
    lo, hi = _expected_x(art, pose, params)
    row = img[int(120 - params.focal_px * (1.6 - 1.7) / (rel @ fw))]
    cols = np.arange(int(math.ceil(lo)) + 1, int(hi) - 1)
    # Viewed from in front, the image's left half (black) is on the viewer's left.
    dark = cols[row[cols] < 60]
    light = cols[row[cols] > 200]
    assert len(dark) and len(light)
    transition = (dark.max() + 1 + light.min()) / 2
    assert abs(transition - x_mid) <= 1.5
    assert abs((lo + hi) / 2 - x_mid) > 3  # an affine mapping would be visibly wrong


def test_person_in_front_hides_part_of_the_artwork(museum) -> None:
    art = museum.artwork("camera")
    pose = art.viewing_pose(3.0)
    clear = ground_truth(museum, pose)[0]
    between = art.centre_xy + 1.5 * art.normal
    person = np.array([[between[0], between[1], 0.25]])
    hidden = next(t for t in ground_truth(museum, pose, people=person) if t.artwork_id == "camera")
    assert hidden.fraction_of_view < clear.fraction_of_view - 0.01
    img = render(museum, pose, people=person, params=CLEAN)
    assert img[200, 160] < 120  # the person's dark body against the wall


def test_frame_index_map_matches_truth(museum) -> None:
    pose = museum.artwork("astronaut").viewing_pose(2.5)
    fr = render_frame(museum, pose, params=CLEAN)
    k = museum.artwork_ids.index("astronaut")
    ys, xs = np.nonzero(fr.artwork_index == k)
    t = next(v for v in fr.truth if v.artwork_id == "astronaut")
    assert xs.min() >= t.centre_px[0] - t.apparent_width_px / 2 - 1
    assert xs.max() <= t.centre_px[0] + t.apparent_width_px / 2 + 1
    assert ys.min() >= t.centre_px[1] - t.apparent_height_px / 2 - 1
    assert len(xs) / (320 * 240) == pytest.approx(t.fraction_of_view)


def test_same_seed_same_image_and_noise_differs_by_seed(museum) -> None:
    pose = museum.start
    a = render(museum, pose, rng=5)
    b = render(museum, pose, rng=5)
    c = render(museum, pose, rng=6)
    np.testing.assert_array_equal(a, b)
    assert np.any(a != c)
    clean = render(museum, pose, params=CLEAN)
    assert np.abs(a.astype(int) - clean.astype(int)).mean() < 12  # noise and exposure stay mild
    np.testing.assert_array_equal(clean, render(museum, pose, params=CLEAN, rng=99))


def test_lighting_varies_with_distance_and_exposure(tmp_path: Path, museum) -> None:
    cam = Camera(_split_museum(tmp_path), CLEAN)
    near = cam.render(Pose(5.0, 8.0, math.pi / 2))[120, 160]  # a bare wall 2 m away ...
    far = cam.render(Pose(5.0, 2.0, math.pi / 2))[120, 160]  # ... and 8 m away
    assert int(far) < int(near)
    exp = Camera(museum, CameraParams(noise_sd=0.0, exposure_sd=0.1))
    means = {float(exp.render(museum.start, rng=s).mean()) for s in range(4)}
    assert len(means) == 4


@pytest.mark.parametrize(
    "kwargs",
    [
        {"width_px": 4},
        {"fov_deg": 0.0},
        {"noise_sd": -1.0},
        {"texture_px": 100},
        {"eye_height_m": 0.0},
        {"frame_fraction": 0.3},
    ],
)
def test_camera_params_are_validated(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="CameraParams"):
        CameraParams(**kwargs)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.5, 39.5), st.floats(0.5, 19.5), st.floats(-math.pi, math.pi))
def test_truth_is_always_inside_the_frame(museum, x: float, y: float, theta: float) -> None:
    pose = Pose(x, y, theta)
    fr = render_frame(museum, pose, params=CLEAN)
    assert fr.image.shape == (240, 320) and fr.image.dtype == np.uint8
    assert sum(t.fraction_of_view for t in fr.truth) <= 1.0 + 1e-9
    for t in fr.truth:
        cx, cy = t.centre_px
        assert cx - t.apparent_width_px / 2 >= -1e-6 and cx + t.apparent_width_px / 2 <= 320 + 1e-6
        assert (
            cy - t.apparent_height_px / 2 >= -1e-6 and cy + t.apparent_height_px / 2 <= 240 + 1e-6
        )
        assert t.apparent_width_px > 0 and 0 < t.fraction_of_view <= 1
        assert t.artwork_id in museum.artwork_ids and t.distance_m > 0


@settings(max_examples=60, deadline=None)
@given(st.floats(0.5, 39.5), st.floats(0.5, 19.5), st.floats(-math.pi, math.pi))
def test_culled_ray_cast_equals_casting_on_every_segment(museum, x, y, theta) -> None:
    """Skipping the segments no ray can reach changes no nearest hit."""
    from berenson.world.camera import get_camera
    from berenson.world.geometry import nearest, ray_hits

    cam = get_camera(museum, CLEAN)
    c, fw, rt = camera_pose(Pose(x, y, theta), CLEAN)
    dirs = fw[None, :] + cam._s[:, None] * rt[None, :]
    near = cam._hits(c, fw, rt, dirs)
    t_all, u_all = ray_hits(c, dirs, cam._all)
    nw, npt = cam._n_w, cam._n_p
    for lo, hi in ((0, nw), (nw, nw + npt), (nw + npt, len(cam._all))):
        t1, i1, u1 = near(lo, hi)
        t2, i2, u2 = nearest(t_all, u_all, lo, hi)
        np.testing.assert_array_equal(t1, t2)
        np.testing.assert_array_equal(i1, i2)
        np.testing.assert_array_equal(u1, u2)


def _reference_paint(cam, img, cols, k, z, u, gain) -> None:
    """The per-pixel formulation of Camera._draw_textured (every covered pixel listed)."""
    p = cam.params
    fpx, cy, eye = cam._f, p.height_px / 2, p.eye_height_m
    top = (cy - fpx * (cam._top[k] - eye) / z).astype(np.float32)
    bot = (cy - fpx * (cam._bottom[k] - eye) / z).astype(np.float32)
    Y = cam._y
    rows, ci = np.nonzero((Y >= top[None, :]) & (Y < bot[None, :]))
    span = np.maximum(bot - top, 1e-6)
    S = p.texture_px
    lev = np.clip(np.floor(np.log2(np.maximum(S / span, 1.0))), 0, cam._levels - 1).astype(int)
    side = S >> lev
    kc, lc, sc = k[ci], lev[ci], side[ci]
    v = (Y[rows, 0] - top[ci]) / span[ci]
    vi = np.minimum((v * sc).astype(np.int64), sc - 1)
    ui = np.minimum((u[ci] * sc).astype(np.int64), sc - 1)
    idx = cam._lvl_off[lc] + (kc * sc + vi) * sc + ui
    light = (
        (cam._light * np.float32(gain))[kc]
        * cam._fall(z[ci]).astype(np.float32)
        * (1.08 - 0.16 * v.astype(np.float32))
    )
    img[rows, cols[ci]] = cam._tex[idx] * light


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 319), st.integers(1, 320), st.floats(0.6, 12.0), st.floats(0.6, 12.0),
    st.booleans(), st.floats(0.7, 1.3),
)  # fmt: skip
def test_painting_band_drawing_equals_per_pixel_drawing(museum, c0, n, z0, z1, gaps, gain) -> None:
    from berenson.world.camera import get_camera

    cam = get_camera(museum, CLEAN)
    cols = np.arange(c0, min(c0 + n, 320))
    if gaps:
        cols = cols[::3]
    z = np.linspace(z0, z1, len(cols))
    k = np.arange(len(cols)) % max(cam._n_p, 1)
    u = np.linspace(0.0, 0.999, len(cols))
    a = np.full((240, 320), 7.0, dtype=np.float32)
    b = a.copy()
    cam._draw_textured(a, None, None, None, cols, k, z, u, gain)
    _reference_paint(cam, b, cols, k, z, u, gain)
    np.testing.assert_array_equal(a, b)
