"""Multi-object scenes: roles, the target column, re-teaching, determinism, bad input."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.experiments.annotations import read_annotations
from berenson.experiments.scenes.multi import CSV_HEADER, MultiParams, build_multi_scenes, clutter
from berenson.io import read_image


def _rows(path: Path) -> list[dict]:
    with open(path, encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("multi") / "sc"
    build_multi_scenes(out, n_objects=3, learn_per_object=2, test_per_object=4, rng=7,
                       progress=False)  # fmt: skip
    return out


def test_roles_labels_and_reteaching(built: Path) -> None:
    meta = json.loads((built / "scenes.json").read_text())
    roles = {o["name"]: o["role"] for o in meta["objects"]}
    assert sorted(roles.values()) == ["neutral", "neutral", "target", "target", "target",
                                      "two-valued", "two-valued"]  # fmt: skip
    learn = _rows(built / "learn.csv")
    taught: dict[str, set[str]] = {}
    for r in learn:
        taught.setdefault(r["object"], set()).add(r["label"])
    for name, role in roles.items():
        want = {"two-valued": {"positive", "negative"}, "neutral": {"neutral"}}.get(role)
        if want:
            assert taught[name] == want  # re-teaching: two-valued views carry two values
        else:
            assert len(taught[name]) == 1 and taught[name] <= {"positive", "negative", "surprise"}
    assert taught["clutter"] == {"neutral"}  # the walls taught neutral
    # re-teaching shows the same image again with the other value
    two = [r for r in learn if roles.get(r["object"]) == "two-valued"]
    for a, b in zip(two[::2], two[1::2], strict=True):
        assert (a["label"], b["label"]) == ("positive", "negative")
        assert (built / a["image"]).read_bytes() == (built / b["image"]).read_bytes()
    # the teacher centres the object when learning
    assert all(abs(float(r["x"]) - 159.5) <= 4 and abs(float(r["y"]) - 119.5) <= 4 for r in learn)


def test_each_test_view_records_its_target_and_others(built: Path) -> None:
    rows = _rows(built / "test.csv")
    assert list(rows[0]) == list(CSV_HEADER) and len(rows) == 3 * 4
    meta = json.loads((built / "scenes.json").read_text())
    roles = {o["name"]: o["role"] for o in meta["objects"]}
    labels = {o["name"]: o["label"] for o in meta["objects"]}
    for r in rows:
        assert r["target"] == r["object"] and roles[r["target"]] == "target"
        assert r["label"] == labels[r["target"]]
        others = r["others"].split(";")
        assert 1 <= len(others) <= 2 and len(r["case"].split("+")) == len(others)
        for o in others:
            name, rest = o.split(":")
            value, xy = rest.split("@")
            assert labels[name] == value != r["label"]
            x, y = map(float, xy.split(","))
            assert 0 <= x < 320 and 0 <= y < 240
        img = read_image(built / r["image"])
        assert img.shape == (240, 320)
    # readable by the annotation reader, extra columns kept
    ann = read_annotations(built / "test.csv", require_centre=True)
    assert ann[0].extra["target"] == ann[0].object


def test_distractors_are_larger_than_the_target() -> None:
    p = MultiParams()
    assert p.distractor_height[0] > p.target_height[1]


def test_same_seed_same_files(tmp_path: Path, built: Path) -> None:
    again = tmp_path / "again"
    build_multi_scenes(again, n_objects=3, learn_per_object=2, test_per_object=4, rng=7,
                       progress=False)  # fmt: skip
    for name in ("learn.csv", "test.csv"):
        assert (again / name).read_bytes() == (built / name).read_bytes()
    r = _rows(built / "test.csv")[5]["image"]
    assert (again / r).read_bytes() == (built / r).read_bytes()


def test_clutter_is_heavily_textured() -> None:
    img = clutter(np.random.default_rng(0), (240, 320), MultiParams())
    gy, gx = np.gradient(img)
    assert np.mean(np.hypot(gx, gy)) > 5.0  # far from a plain wall


def test_bad_input(tmp_path: Path) -> None:
    with pytest.raises(BerensonError, match="asks for 40 objects"):
        build_multi_scenes(tmp_path / "a", n_objects=36, progress=False)
    with pytest.raises(BerensonError, match="test-per-object"):
        build_multi_scenes(tmp_path / "b", test_per_object=0, progress=False)
    with pytest.raises(ValueError, match="three_objects"):
        MultiParams(three_objects=2.0)
    with pytest.raises(BerensonError, match="no such folder"):
        build_multi_scenes(tmp_path / "c", source=tmp_path / "none", progress=False)
