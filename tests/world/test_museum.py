"""Floor plans: the default museum, loading files, hanging folders, and every bad input."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from berenson.body.robot import Pose
from berenson.errors import BerensonError
from berenson.world.geometry import point_segment_distance
from berenson.world.museum import default_museum, hang_folder, load_museum, museum_to_dict


def _write(tmp_path: Path, spec: dict, name: str = "m.yaml") -> Path:
    p = tmp_path / name
    p.write_text(
        json.dumps(spec) if name.endswith(".json") else yaml.safe_dump(spec), encoding="utf-8"
    )
    return p


def test_default_museum_matches_the_seeds(museum) -> None:
    assert museum.size_m == (40.0, 20.0)
    w, h = museum.size_m
    assert 780 <= w * h <= 820  # about 800 m2
    assert 13 <= len(museum.artworks) <= 20
    assert len(set(museum.artwork_ids)) == len(museum.artworks)
    assert {a.kind for a in museum.artworks} == {"painting", "object"}
    assert len(museum.rooms) >= 2 and len(museum.doorways) >= 2
    for a in museum.artworks:
        assert a.image.dtype == np.uint8 and a.image.ndim == 2
        assert 0 <= a.bottom_m < a.top_m <= museum.wall_height_m
        if a.kind == "painting":
            # Hangs on its wall, facing into the museum.
            assert (
                point_segment_distance(
                    a.face.reshape(2, 2), museum.walls[a.wall : a.wall + 1]
                ).max()
                < 0.02
            )
            assert museum.inside((a.centre_xy + a.normal)[None, :])[0]
    museum.check_pose(museum.start)
    for w in museum.route:
        museum.check_pose(Pose(float(w[0]), float(w[1]), 0.0))


def test_default_museum_rng_shuffles_but_canonical_is_fixed() -> None:
    a, b = default_museum(), default_museum()
    assert a.artwork_ids == b.artwork_ids
    c, d = default_museum(3), default_museum(3)
    assert c.artwork_ids == d.artwork_ids
    assert [x.light for x in c.artworks] == [x.light for x in d.artworks]
    assert sorted(c.artwork_ids) == sorted(a.artwork_ids)


def test_viewing_pose_faces_the_artwork(museum) -> None:
    a = museum.artworks[0]
    pose = a.viewing_pose(2.0)
    to_art = a.centre_xy - np.array([pose.x_m, pose.y_m])
    assert math.isclose(np.hypot(*to_art), 2.0)
    assert math.isclose(math.atan2(to_art[1], to_art[0]), pose.theta_rad, abs_tol=1e-9)


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_load_museum_yaml_and_json(tmp_path: Path, tiny_spec: dict, suffix: str) -> None:
    m = load_museum(_write(tmp_path, tiny_spec, "m" + suffix))
    assert m.name == "tiny" and m.size_m == (10.0, 6.0)
    assert m.artwork_ids == ("a", "b", "s")
    a = m.artwork("a")
    assert math.isclose(a.width_m, 1.2) and math.isclose(a.height_m, 1.2 * 120 / 160)
    np.testing.assert_allclose(
        a.normal, [-1.0, 0.0], atol=1e-12
    )  # left of the east wall (going north)
    np.testing.assert_allclose(m.artwork("b").normal, [0.0, 1.0], atol=1e-12)
    s = m.artwork("s")
    assert s.kind == "object" and s.footprint is not None
    np.testing.assert_allclose(s.normal, [-1.0, 0.0], atol=1e-12)
    assert not m.inside(np.array([[5.0, 3.0]]))[0]  # the pedestal is solid
    assert json.dumps(museum_to_dict(m))


BAD_CASES = [
    # (mutation, field named in the message, words in the message)
    (lambda s: s.pop("walls"), "walls", "missing"),
    (lambda s: s.update(size_m="big"), "size_m", "point"),
    (lambda s: s.update(colour="red"), "colour", "unknown field"),
    (lambda s: s["walls"].append([1, 1, 1, 1]), "walls[4]", "zero length"),
    (lambda s: s["walls"].append([0, 0, 50, 0]), "walls[4]", "outside"),
    (lambda s: s["artworks"][0].update(image="nope.png"), "artworks[0].image", "no such file"),
    (lambda s: s["artworks"][0].update(image="broken.png"), "artworks[0].image", "not an image"),
    (lambda s: s["artworks"][0].update(image="cut.png"), "artworks[0].image", "truncated"),
    (lambda s: s["artworks"][0].update(at_m=5.6), "artworks[0].at_m", "off its wall"),
    (lambda s: s["artworks"][0].update(at_m=0.2), "artworks[0].at_m", "off its wall"),
    (
        lambda s: s["artworks"][0].update(centre_height_m=3.3),
        "artworks[0].centre_height_m",
        "off its wall",
    ),
    (lambda s: s["artworks"][0].update(wall=9), "artworks[0].wall", "wall index"),
    (lambda s: s["artworks"][0].update(width_m=-1), "artworks[0].width_m", "> 0"),
    (lambda s: s["artworks"][0].update(side="up"), "artworks[0].side", "left"),
    (lambda s: s["artworks"][1].update(id="a"), "artworks", "duplicate"),
    (lambda s: s["artworks"][1].update(wall=1, side="left", at_m=3.5), "artworks[0]", "overlaps"),
    (lambda s: s["artworks"][0].pop("id"), "artworks[0].id", "missing"),
    (
        lambda s: s["standing_objects"][0].update(at=[5, 0.22], facing_deg=90),
        "standing_objects[0].at",
        "against a wall",
    ),
    (lambda s: s["standing_objects"][0].update(at=[12, 3]), "standing_objects[0].at", "outside"),
    (
        lambda s: s["standing_objects"][0].update(image="skimage:nothing"),
        "standing_objects[0].image",
        "no scikit-image",
    ),
    (lambda s: s["start"].update(x_m=0.1), "start", "inside a wall"),
    (lambda s: s["start"].update(x_m=20.0), "start", "outside the museum"),
    (
        lambda s: s["start"].update(x_m=2.5, y_m=4.75),
        "start",
        "outside the museum or inside an obstacle",
    ),
    (lambda s: s["start"].update(theta_deg="north"), "start.theta_deg", "number"),
    (lambda s: s["route"].append([0.05, 3.0]), "route[4]", "inside a wall"),
    (lambda s: s["rooms"][0].update(polygon=[[0, 0]]), "rooms[0].polygon", "at least 3"),
]


@pytest.mark.parametrize(("mutate", "fieldname", "words"), BAD_CASES)
def test_bad_museum_files_name_file_and_field(
    tmp_path: Path, tiny_spec: dict, mutate, fieldname: str, words: str
) -> None:
    (tmp_path / "broken.png").write_bytes(b"this is not a picture")
    (tmp_path / "cut.png").write_bytes((tmp_path / "a.png").read_bytes()[:200])
    spec = copy.deepcopy(tiny_spec)
    mutate(spec)
    path = _write(tmp_path, spec)
    with pytest.raises(BerensonError) as exc:
        load_museum(path)
    msg = str(exc.value)
    assert str(path) in msg and fieldname in msg and words in msg
    assert "\n" not in msg


@pytest.mark.parametrize(
    ("text", "name", "words"),
    [
        ("walls: [1, 2\n  bad: }", "m.yaml", "not valid YAML"),
        ("{ not json", "m.json", "not valid JSON"),
        ("- 1\n- 2\n", "m.yaml", "mapping"),
        ("", "m.yaml", "mapping"),
    ],
)
def test_malformed_files(tmp_path: Path, text: str, name: str, words: str) -> None:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    with pytest.raises(BerensonError, match=words) as exc:
        load_museum(p)
    assert str(p) in str(exc.value)


def test_missing_museum_file(tmp_path: Path) -> None:
    with pytest.raises(BerensonError, match="no such museum file"):
        load_museum(tmp_path / "absent.yaml")


def test_hang_folder_of_images(tmp_path: Path) -> None:
    import cv2

    rng = np.random.default_rng(0)
    for i in range(20):
        cv2.imwrite(str(tmp_path / f"p{i:02d}.png"), (rng.random((50, 70)) * 255).astype(np.uint8))
    (tmp_path / "notes.txt").write_text("not an image")
    (tmp_path / "paintings.csv").write_text("file,title\np00.png,First Light\n", encoding="utf-8")
    m = hang_folder(tmp_path)
    assert 13 <= len(m.artworks) <= 20
    assert m.artwork("p00").name == "First Light"
    assert hang_folder(tmp_path, rng=1).artwork_ids == hang_folder(tmp_path, rng=1).artwork_ids
    assert len(hang_folder(tmp_path, max_artworks=5).artworks) == 5


def test_hang_folder_errors(tmp_path: Path) -> None:
    with pytest.raises(BerensonError, match="no images"):
        hang_folder(tmp_path)
    with pytest.raises(BerensonError, match="not a folder"):
        hang_folder(tmp_path / "absent")
    (tmp_path / "bad.jpg").write_bytes(b"\xff\xd8 nope")
    with pytest.raises(BerensonError, match="bad.jpg"):
        hang_folder(tmp_path)


@pytest.mark.shared_data
def test_hang_the_shared_paintings(dev_data: Path) -> None:
    folder = dev_data / "aic-paintings"
    if not folder.is_dir():
        pytest.skip("aic-paintings not in the shared data")
    m = hang_folder(folder)
    assert len(m.artworks) == 17
    assert all(a.name for a in m.artworks)
    assert any(a.name != a.id for a in m.artworks)  # titles from paintings.csv
