"""Scene builder: written centres are true, builds are deterministic, bad input is caught."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.errors import BerensonError
from berenson.experiments.scenes import (
    CSV_HEADER,
    SceneParams,
    assign_labels,
    build_scenes,
    camera_effects,
    compose_scene,
    hang_painting,
    mask_centroid,
    object_mask,
    view_wall,
    wall_homography,
)
from berenson.io import read_image


def _square(frame: int = 64, side: int = 20, at: tuple[int, int] = (10, 30)) -> np.ndarray:
    """A bright square (off-centre in its frame) on black: image and mask at once."""
    img = np.zeros((frame, frame), np.float32)
    img[at[1] : at[1] + side, at[0] : at[0] + side] = 1.0
    return img


def _bright_centroid(img: np.ndarray, thr: float = 0.0) -> tuple[float, float]:
    return mask_centroid(np.where(img > thr, img, 0.0))


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


# ------------------------------------------------------------------ compose_scene


def test_compose_scene_puts_the_square_centroid_at_the_written_centre() -> None:
    sq = _square()
    bg = np.zeros((240, 320), np.float32)
    for centre in [(160.0, 120.0), (40.3, 200.7), (290.0, 30.5)]:
        img, c = compose_scene(bg, sq * 200, sq, centre_px=centre, scale=1.0)
        assert c == pytest.approx(centre)
        assert _bright_centroid(img) == pytest.approx(centre, abs=0.05)


@settings(max_examples=30, deadline=None)
@given(
    x=st.floats(60, 260),
    y=st.floats(60, 180),
    scale=st.floats(0.5, 2.0),
    angle=st.floats(-180, 180),
)
def test_compose_scene_centroid_any_pose(x: float, y: float, scale: float, angle: float) -> None:
    sq = _square()
    img, c = compose_scene(
        np.zeros((240, 320), np.float32),
        sq * 200,
        sq,
        centre_px=(x, y),
        scale=scale,
        angle_deg=angle,
    )
    assert _bright_centroid(img) == pytest.approx(c, abs=0.35)
    # the pasted area scales with scale**2
    assert img.sum() / 200 == pytest.approx(400 * scale**2, rel=0.03)


def test_compose_scene_translation_moves_image_and_centre_alike() -> None:
    rng = np.random.default_rng(0)
    sq = _square()
    obj = rng.uniform(50, 250, sq.shape).astype(np.float32)
    bg = np.zeros((240, 320), np.float32)
    a, ca = compose_scene(bg, obj, sq, centre_px=(100.0, 100.0), scale=1.3)
    b, cb = compose_scene(bg, obj, sq, centre_px=(137.0, 111.0), scale=1.3)
    assert (cb[0] - ca[0], cb[1] - ca[1]) == pytest.approx((37.0, 11.0))
    np.testing.assert_allclose(b[11:, 37:], a[:-11, :-37], atol=1e-3)


def test_compose_scene_keeps_background_outside_the_mask() -> None:
    bg = np.full((240, 320), 77.0, np.float32)
    img, _ = compose_scene(bg, np.full((64, 64), 200.0), _square(), centre_px=(160, 120))
    assert img[0, 0] == 77.0 and img[239, 319] == 77.0
    assert bg.max() == 77.0  # not modified


def test_compose_scene_bad_arguments() -> None:
    with pytest.raises(ValueError, match="scale"):
        compose_scene(
            np.zeros((10, 10)), np.ones((4, 4)), np.ones((4, 4)), centre_px=(5, 5), scale=0
        )
    with pytest.raises(ValueError, match="2-D"):
        compose_scene(np.zeros((10, 10)), np.ones((4, 4)), np.ones((3, 3)), centre_px=(5, 5))


# ------------------------------------------------------------------ object_mask


def test_object_mask_fills_holes_drops_specks_and_has_no_dark_rim() -> None:
    img = np.full((128, 128), 25, np.uint8)
    cv2.circle(img, (70, 60), 30, 200, -1)
    cv2.circle(img, (70, 60), 8, 25, -1)  # a dark hole inside the object
    img[5, 5] = 255  # a speck
    m = object_mask(img)
    assert m.dtype == np.float32 and 0 <= m.min() and m.max() <= 1
    assert m[60, 70] > 0.9  # hole filled
    assert m[5, 5] < 0.1  # speck dropped
    assert m[60, 70 + 33] < 0.05  # no rim beyond the edge
    assert mask_centroid(m) == pytest.approx((70, 60), abs=0.3)


def test_mask_centroid_known_answer_and_empty() -> None:
    m = np.zeros((10, 10))
    m[2, 3] = 1
    m[4, 7] = 1
    assert mask_centroid(m) == (5.0, 3.0)
    with pytest.raises(ValueError):
        mask_centroid(np.zeros((3, 3)))


# ------------------------------------------------------------------ hang_painting


def test_hang_painting_facing_centre_and_apparent_size() -> None:
    wall = np.zeros((720, 1280), np.float32)
    painting = np.full((100, 100), 255.0, np.float32)
    f = 160 / math.tan(math.radians(30))
    for centre, d in [((160.0, 120.0), 2.0), ((90.0, 150.0), 2.5)]:
        img, c = hang_painting(
            wall, painting, distance_m=d, yaw_deg=0.0, centre_px=centre, width_m=0.6, frame_m=0.0
        )
        assert c == pytest.approx(centre, abs=1e-6)
        assert _bright_centroid(img, 128) == pytest.approx(centre, abs=0.6)
        cols = np.nonzero((img > 128).any(axis=0))[0]
        depth = d / math.hypot(1, math.hypot(centre[0] - 160, centre[1] - 120) / f)
        assert cols.max() - cols.min() + 1 == pytest.approx(f * 0.6 / depth, abs=2.5)


def test_hang_painting_yaw_centre_is_the_diagonals_crossing() -> None:
    wall = np.zeros((720, 1280), np.float32)
    painting = np.full((100, 100), 255.0, np.float32)
    img, c = hang_painting(
        wall, painting, distance_m=2.0, yaw_deg=35.0, centre_px=(170, 110), width_m=0.6, frame_m=0.0
    )
    mask = (img > 128).astype(np.uint8)
    # the far side is shorter than the near side
    cols = np.nonzero(mask.any(axis=0))[0]
    left, right = mask[:, cols.min() + 1].sum(), mask[:, cols.max() - 1].sum()
    assert left != right and abs(left - right) > 5
    # the centre lies on the painting's diagonals (projective centre), inside the quad
    hom = wall_homography(
        target_px=(639.5, 359.5),
        distance_m=2.0,
        yaw_deg=35.0,
        centre_px=(170, 110),
        px_per_m=160.0,
        focal_px=160 / math.tan(math.radians(30)),
        size_px=(320, 240),
    )
    half = 0.3 * 160
    pts = np.array(
        [
            [639.5 - half, 359.5 - half, 1],
            [639.5 + half, 359.5 + half, 1],
            [639.5 + half, 359.5 - half, 1],
            [639.5 - half, 359.5 + half, 1],
        ]
    )
    q = pts @ hom.T
    q = q[:, :2] / q[:, 2:]
    for a, b in ((q[0], q[1]), (q[2], q[3])):
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        assert abs(cross) / np.linalg.norm(b - a) < 1e-6
    assert mask[round(c[1]), round(c[0])] == 1


def test_hang_painting_translation_of_the_view() -> None:
    rng = np.random.default_rng(1)
    wall = rng.uniform(0, 255, (720, 1280)).astype(np.float32)
    painting = rng.uniform(0, 255, (80, 120)).astype(np.float32)
    a, ca = hang_painting(wall, painting, distance_m=2.0, yaw_deg=0, centre_px=(150, 120))
    b, cb = hang_painting(wall, painting, distance_m=2.0, yaw_deg=0, centre_px=(180, 120))
    assert cb[0] - ca[0] == pytest.approx(30, abs=1e-6)
    # the same painting patch is seen 30 px to the right (up to tiny perspective change)
    pa = a[100:140, 130:170]
    pb = b[100:140, 160:200]
    assert np.corrcoef(pa.ravel(), pb.ravel())[0, 1] > 0.97


def test_view_wall_rejects_grazing_yaw() -> None:
    with pytest.raises(ValueError, match="yaw"):
        view_wall(np.zeros((100, 100)), target_px=(50, 50), distance_m=2, yaw_deg=70)


# ------------------------------------------------------------------ camera, labels, params


def test_camera_effects_identity_and_determinism() -> None:
    img = np.arange(240 * 320, dtype=np.float32).reshape(240, 320) % 256
    out = camera_effects(img)
    assert out.dtype == np.uint8
    np.testing.assert_array_equal(out, img.astype(np.uint8))
    a = camera_effects(img, rng=5, gain=0.8, gamma=1.2, gradient=0.2, blur_sd_px=0.7, noise_sd=4)
    b = camera_effects(img, rng=5, gain=0.8, gamma=1.2, gradient=0.2, blur_sd_px=0.7, noise_sd=4)
    np.testing.assert_array_equal(a, b)
    flat = camera_effects(np.full((240, 320), 100.0), gradient=0.2, gradient_angle_deg=0.0)
    assert flat[:, -1].mean() > flat[:, 0].mean()  # brighter to the right


def test_assign_labels_balanced_and_seeded() -> None:
    labs = ("positive", "negative", "neutral", "surprise")
    a = assign_labels(13, labs, 3)
    assert a == assign_labels(13, labs, 3)
    counts = sorted(a.count(x) for x in labs)
    assert counts == [3, 3, 3, 4]
    assert any(assign_labels(13, labs, s) != a for s in range(4, 10))
    assert sorted(assign_labels(2, ("a", "b"), 0)) == ["a", "b"]


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("width_px", 4),
        ("learn_scale", 0),
        ("test_scale", (1.2, 0.8)),
        ("test_yaw_deg", 80),
        ("learn_distance_m", (0.1, 2)),
        ("max_overlap", 2),
        ("learn_arc_deg", 400),
        ("test_gradient", 1.5),
        ("distractors", (-1, 2)),
    ],
)
def test_scene_params_validated(field: str, value: object) -> None:
    with pytest.raises(ValueError, match=field):
        SceneParams(**{field: value})


# ------------------------------------------------------------------ build_scenes (builtin)


def _small(out: Path, **kw: object):
    args: dict[str, object] = dict(
        kind="builtin", n_objects=4, learn_per_object=2, test_per_object=3, rng=7, progress=False
    )
    args.update(kw)
    return build_scenes(out, **args)


def test_build_builtin_writes_the_project_format(tmp_path: Path) -> None:
    s = _small(tmp_path / "sc")
    assert s.n_learn == 8 and s.n_test == 12
    for csv_path, n in ((s.learn_csv, 8), (s.test_csv, 12)):
        with open(csv_path, encoding="utf-8", newline="") as fh:
            assert next(csv.reader(fh)) == list(CSV_HEADER)
        rows = _rows(csv_path)
        assert len(rows) == n
        for r in rows:
            img = read_image(csv_path.parent / r["image"])
            assert img.shape == (240, 320) and img.dtype == np.uint8
            assert not Path(r["image"]).is_absolute()
            assert 0 <= float(r["x"]) < 320 and 0 <= float(r["y"]) < 240
    learn = _rows(s.learn_csv)
    assert {(float(r["x"]), float(r["y"])) for r in learn} == {(160.0, 120.0)}
    # one label per object, as in the objects list
    by_obj = {o.name: o.label for o in s.objects}
    for r in learn + _rows(s.test_csv):
        assert by_obj[r["object"]] == r["label"]
    meta = json.loads(s.json_path.read_text())
    assert meta["complete"] and meta["seed"] == 7 and meta["kind"] == "builtin"
    assert meta["n_test"] == 12 and len(meta["objects"]) == 4


def test_build_is_deterministic_byte_for_byte(tmp_path: Path) -> None:
    a = _small(tmp_path / "a")
    b = _small(tmp_path / "b")
    c = _small(tmp_path / "c", rng=8)
    files_a = sorted(p.relative_to(a.out_dir) for p in a.out_dir.rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(b.out_dir) for p in b.out_dir.rglob("*") if p.is_file())
    assert files_a == files_b and len(files_a) == 8 + 12 + 3
    for rel in files_a:
        assert (a.out_dir / rel).read_bytes() == (b.out_dir / rel).read_bytes(), rel
    differs = [
        (a.out_dir / rel).read_bytes() != (c.out_dir / rel).read_bytes()
        for rel in files_a
        if (c.out_dir / rel).exists()
    ]
    assert a.objects != c.objects or any(differs)


def test_test_views_vary_in_position(tmp_path: Path) -> None:
    s = _small(tmp_path / "sc", test_per_object=6)
    xs = [float(r["x"]) for r in _rows(s.test_csv)]
    ys = [float(r["y"]) for r in _rows(s.test_csv)]
    assert np.std(xs) > 20 and np.std(ys) > 5
    assert max(abs(y - 120) for y in ys) <= 40 + 1e-6


def test_build_refuses_non_empty_folder_and_force_only_on_scenes(tmp_path: Path) -> None:
    out = tmp_path / "sc"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    with pytest.raises(BerensonError, match="not empty"):
        _small(out)
    with pytest.raises(BerensonError, match="not a scenes folder"):
        _small(out, overwrite=True)
    assert (out / "mine.txt").read_text() == "keep me"
    s = _small(tmp_path / "ok")
    again = _small(tmp_path / "ok", overwrite=True, test_per_object=1)
    assert again.n_test == 4 and len(list((s.out_dir / "test").glob("*.png"))) == 4


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"n_objects": 0}, "--objects"),
        ({"learn_per_object": 0}, "--learn-per-object"),
        ({"test_per_object": -3}, "--test-per-object"),
        ({"n_objects": 99}, "--objects.*only 21"),
        ({"labels": ()}, "--labels"),
        ({"labels": ("a", "a")}, "--labels"),
        ({"labels": ("a", "")}, "--labels"),
        ({"kind": "nope"}, "--kind"),
        ({"kind": "folder"}, "--source"),
    ],
)
def test_build_bad_options(tmp_path: Path, kw: dict[str, object], match: str) -> None:
    with pytest.raises(BerensonError, match=match):
        _small(tmp_path / "sc", **kw)
    assert not (tmp_path / "sc").exists()  # nothing written


# ------------------------------------------------------------------ folder kind


def _write_artworks(folder: Path, n: int) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    for i in range(n):
        img = cv2.GaussianBlur(rng.uniform(0, 255, (90, 120)).astype(np.float32), (0, 0), 3)
        cv2.imwrite(str(folder / f"art {i}.png"), img.astype(np.uint8))


def test_folder_kind_with_just_enough_images_borrows_neighbours(tmp_path: Path) -> None:
    _write_artworks(tmp_path / "art", 3)
    (tmp_path / "art" / "notes.txt").write_text("not an image")
    s = _small(tmp_path / "sc", kind="folder", source=tmp_path / "art", n_objects=3)
    assert sorted(o.name for o in s.objects) == ["art_0", "art_1", "art_2"]
    assert s.n_test == 9


def test_folder_kind_bad_sources(tmp_path: Path) -> None:
    with pytest.raises(BerensonError, match="no such folder") as e:
        _small(tmp_path / "sc", kind="folder", source=tmp_path / "missing")
    assert "missing" in str(e.value)
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "a.txt").write_text("x")
    with pytest.raises(BerensonError, match="no images"):
        _small(tmp_path / "sc", kind="folder", source=tmp_path / "empty")
    _write_artworks(tmp_path / "few", 2)
    with pytest.raises(BerensonError, match="only 2"):
        _small(tmp_path / "sc", kind="folder", source=tmp_path / "few", n_objects=3)
    _write_artworks(tmp_path / "bad", 3)
    (tmp_path / "bad" / "art 1.png").write_bytes(b"this is not a png")
    with pytest.raises(BerensonError, match=r"art 1\.png"):
        _small(tmp_path / "sc2", kind="folder", source=tmp_path / "bad", n_objects=3)


# ------------------------------------------------------------------ coil kind (synthetic)


def _write_coil(folder: Path, n_objects: int, *, small: int | None = None) -> None:
    """COIL-like frames: a bright textured square on the dark COIL background (25)."""
    folder.mkdir(parents=True, exist_ok=True)
    for o in range(1, n_objects + 1):
        for a in range(0, 360, 5):
            if o == 2 and a == 90:
                continue  # a missing angle, as in the real set
            img = np.full((128, 128), 25, np.uint8)
            img[44:84, 40:80] = 230
            img[60:68, 56:64] = 140 + o
            if small and o == 1:
                img = cv2.resize(img, (small, small), interpolation=cv2.INTER_AREA)
            cv2.imwrite(str(folder / f"obj{o}__{a}.png"), img)


def test_coil_written_centre_is_on_the_object(tmp_path: Path) -> None:
    _write_coil(tmp_path / "coil", 3, small=32)
    s = build_scenes(
        tmp_path / "sc",
        kind="coil",
        source=tmp_path / "coil",
        n_objects=2,
        learn_per_object=2,
        test_per_object=6,
        rng=3,
        progress=False,
        params=SceneParams(distractors=(0, 0)),
    )
    for csv_path in (s.learn_csv, s.test_csv):
        for r in _rows(csv_path):
            img = read_image(csv_path.parent / r["image"]).astype(np.float32)
            x, y = round(float(r["x"])), round(float(r["y"]))
            # the 40 px square (x0.85..1.15) is bright everywhere within 14 px of the centre
            # except its darker middle: check a ring of the bright part
            win = img[y - 14 : y + 15, x - 14 : x + 15].copy()
            win[10:19, 10:19] = 255
            assert win.min() > 120, (r["image"], win.min())


def test_coil_bad_sources(tmp_path: Path) -> None:
    (tmp_path / "other").mkdir()
    cv2.imwrite(str(tmp_path / "other" / "cat.png"), np.zeros((8, 8), np.uint8))
    with pytest.raises(BerensonError, match="no COIL-100 images"):
        _small(tmp_path / "sc", kind="coil", source=tmp_path / "other")
    with pytest.raises(BerensonError, match="no such folder"):
        _small(tmp_path / "sc", kind="coil", source=tmp_path / "nope")
    _write_coil(tmp_path / "coil", 2)
    with pytest.raises(BerensonError, match="only 2"):
        _small(tmp_path / "sc", kind="coil", source=tmp_path / "coil", n_objects=3)
    (tmp_path / "coil" / "obj1__0.png").write_bytes(b"\x89PNG broken")
    (tmp_path / "coil" / "obj2__0.png").write_bytes(b"\x89PNG broken")
    with pytest.raises(BerensonError, match=r"obj\d__0\.png"):
        _small(
            tmp_path / "sc",
            kind="coil",
            source=tmp_path / "coil",
            n_objects=2,
            params=SceneParams(learn_arc_deg=360, distractors=(0, 0)),
            learn_per_object=72,
        )


# ------------------------------------------------------------------ shared data


@pytest.mark.shared_data
@pytest.mark.parametrize("kind", ["coil", "paintings"])
def test_dev_data_builds(tmp_path: Path, dev_data: Path, kind: str) -> None:
    src = dev_data / ("coil-100" if kind == "coil" else "aic-paintings")
    s = build_scenes(
        tmp_path / kind,
        kind=kind,
        source=src,
        n_objects=13,
        learn_per_object=1,
        test_per_object=1,
        rng=0,
        progress=False,
    )
    assert len(s.objects) == 13 and s.n_learn == 13 and s.n_test == 13
    labels = [o.label for o in s.objects]
    assert sorted(labels.count(x) for x in set(labels)) == [3, 3, 3, 4]
    for r in _rows(s.test_csv):
        assert read_image(s.out_dir / r["image"]).shape == (240, 320)


def test_scene_params_round_trip_through_scenes_json(tmp_path: Path) -> None:
    p = SceneParams(test_yaw_deg=40.0, test_scale=(0.9, 1.1), same_hanging=True)
    s = _small(tmp_path / "sc", params=p, n_objects=1, learn_per_object=1, test_per_object=1)
    meta = json.loads(s.json_path.read_text())
    assert SceneParams.from_dict(meta["params"]) == p
    with pytest.raises(ValueError, match="bogus"):
        SceneParams.from_dict({"bogus": 1})


@pytest.mark.parametrize("kind", ["builtin", "coil"])
def test_each_image_has_its_own_generator(tmp_path: Path, kind: str) -> None:
    kw: dict[str, object] = {"kind": kind, "n_objects": 2, "learn_per_object": 2}
    if kind == "coil":
        _write_coil(tmp_path / "coil", 3)
        kw["source"] = tmp_path / "coil"
    a = _small(tmp_path / "a", test_per_object=1, **kw)
    b = _small(tmp_path / "b", test_per_object=3, **kw)
    for r in _rows(a.learn_csv) + _rows(a.test_csv):
        assert (a.out_dir / r["image"]).read_bytes() == (b.out_dir / r["image"]).read_bytes()


def test_same_hanging_is_the_default_and_keeps_each_painting_on_its_wall() -> None:
    from berenson.experiments.scenes.builders import _WallBuilder
    from berenson.experiments.scenes.sources import _builtin_artworks

    assert SceneParams().same_hanging is True and SceneParams().same_place is False
    arts = _builtin_artworks()
    names = [arts[0].name, arts[1].name]
    for same in (True, False):
        b = _WallBuilder(arts, names, SceneParams(same_hanging=same), np.random.default_rng(0))
        rng = np.random.default_rng(1)
        w1, w2 = b.hanging(names[0], rng)[0], b.hanging(names[0], rng)[0]
        assert (w1 is w2) == same
        assert (b.hanging(names[1], rng)[0] is w1) is False


def test_coil_same_place_moves_the_whole_place_with_the_object(tmp_path: Path) -> None:
    from berenson.experiments.scenes.builders import _CoilBuilder
    from berenson.experiments.scenes.sources import _coil_objects

    _write_coil(tmp_path / "coil", 6)
    objs = _coil_objects(tmp_path / "coil")
    names = sorted(objs)[:2]
    b = _CoilBuilder(objs, names, SceneParams(same_place=True, distractors=(2, 2)))
    place = b.place(names[0], np.random.default_rng(0), 40.0)
    assert b.place(names[0], np.random.default_rng(99)) is place  # made once, then kept
    assert len(place.others) == 2 and {o[0] for o in place.others} <= set(sorted(objs)[2:])
    a = b._at_place(place, 160.0, 120.0, 1.0, 40.0)
    moved = b._at_place(place, 172.0, 111.0, 1.0, 40.0)  # the object 12 px right, 9 px up
    assert np.array_equal(moved[:-9, 12:], a[9:, :-12])
    # a place of its own for another object
    assert not np.array_equal(b.place(names[1], np.random.default_rng(1)).backdrop, place.backdrop)


def test_coil_same_place_parallax_of_an_orbiting_camera(tmp_path: Path) -> None:
    import math

    from berenson.experiments.scenes.builders import _CoilBuilder
    from berenson.experiments.scenes.sources import _coil_objects

    _write_coil(tmp_path / "coil", 3)
    objs = _coil_objects(tmp_path / "coil")
    p = SceneParams(same_place=True, distractors=(0, 0), place_backdrop_depth=1.0)
    b = _CoilBuilder(objs, sorted(objs)[:1], p)
    place = b.place(sorted(objs)[0], np.random.default_rng(0), 90.0)
    front = b._at_place(place, 160.0, 120.0, 1.0, 90.0)
    turned = b._at_place(place, 160.0, 120.0, 1.0, 120.0)  # 30 degrees round the object
    # the backdrop (depth 1: halfway between camera and infinity) slides f/2 sin 30 deg px
    shift = round(p.focal_px * 0.5 * math.sin(math.radians(30)))
    assert shift == round(b._shift_px(1.0, math.radians(30))) and shift > 30
    row = 10  # above the table edge in both views
    assert np.array_equal(turned[row, shift:], front[row, : 320 - shift])
    # the table (depth 0.3) slides less than the backdrop
    table_shift = round(b._shift_px(0.3, math.radians(30)))
    assert 0 < table_shift < shift
    assert np.array_equal(turned[-1, table_shift:], front[-1, : 320 - table_shift])


def test_coil_same_place_neighbours_orbit_turn_and_scale(tmp_path: Path) -> None:
    from berenson.experiments.scenes.builders import _CoilBuilder, _Place
    from berenson.experiments.scenes.sources import _coil_objects

    _write_coil(tmp_path / "coil", 3)
    objs = _coil_objects(tmp_path / "coil")
    b = _CoilBuilder(objs, sorted(objs)[:1], SceneParams(same_place=True))
    blank = np.zeros(b._canvas_shape(), np.float32)
    f = b.p.focal_px
    other = sorted(objs)[1]
    # one neighbour 100 px to the right at the object's depth: after a 90-degree orbit it
    # stands 100 px before the object, on the axis, larger by f / (f - 100)
    place = _Place(blank, blank, 10**6, ((other, 0, 1.0, 100.0, 0.0, 0.0, 0.0),), 0.0)
    ys, xs = np.nonzero(b._at_place(place, 160.0, 120.0, 1.0, 0.0) > 1)
    assert abs(xs.mean() - 260) < 4 and abs(ys.mean() - 120) < 4
    img = b._at_place(place, 160.0, 120.0, 1.0, 90.0)
    ys2, xs2 = np.nonzero(img > 1)
    assert abs(xs2.mean() - 160) < 4
    assert abs(len(xs2) / (len(xs) * (f / (f - 100)) ** 2) - 1) < 0.1


def test_coil_same_place_build_is_deterministic(tmp_path: Path) -> None:
    _write_coil(tmp_path / "coil", 6)
    kw = dict(kind="coil", source=tmp_path / "coil", n_objects=2, learn_per_object=2,
              test_per_object=2, rng=4, progress=False, params=SceneParams(same_place=True))  # fmt: skip
    a, b = build_scenes(tmp_path / "a", **kw), build_scenes(tmp_path / "b", **kw)
    for r in _rows(a.learn_csv) + _rows(a.test_csv):
        assert (a.out_dir / r["image"]).read_bytes() == (b.out_dir / r["image"]).read_bytes()
    assert json.loads(a.json_path.read_text())["params"]["same_place"] is True
