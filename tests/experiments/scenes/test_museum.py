"""Museum scenes: the world camera's views with several artworks, ground truth in the CSV."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from berenson.errors import BerensonError
from berenson.experiments.scenes.museum import build_museum_scenes
from berenson.io import read_image


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("museum") / "sc"
    build_museum_scenes(out, test_views=4, rng=3, progress=False)
    return out


def _rows(path: Path) -> list[dict]:
    with open(path, encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


def test_teaching_follows_the_visit_and_walls_are_neutral(built: Path) -> None:
    meta = json.loads((built / "scenes.json").read_text())
    values = {o["name"]: o["label"] for o in meta["objects"]}
    assert set(values.values()) <= {"positive", "negative"} and meta["complete"]
    learn = _rows(built / "learn.csv")
    walls = [r for r in learn if r["object"] == "wall"]
    assert walls and all(r["label"] == "neutral" for r in walls)
    for r in learn:
        if r["object"] != "wall":
            assert r["label"] == values[r["object"]]
            assert abs(float(r["x"]) - 159.5) < 40  # centred by the teacher


def test_test_views_hold_two_artworks_and_name_the_target(built: Path) -> None:
    meta = json.loads((built / "scenes.json").read_text())
    values = {o["name"]: o["label"] for o in meta["objects"]}
    rows = _rows(built / "test.csv")
    assert len(rows) == 4
    for r in rows:
        assert r["target"] == r["object"] and r["label"] == values[r["target"]]
        others = [o for o in r["others"].split(";") if o]
        assert len(others) >= 1 and r["case"].startswith(f"{len(others) + 1} artworks")
        mixed = any(values[o.split(":")[0]] != r["label"] for o in others)
        assert r["case"].endswith("other value" if mixed else "same value")
        assert 0 <= float(r["x"]) < 320 and 0 <= float(r["y"]) < 240
        assert read_image(built / r["image"]).shape == (240, 320)


def test_same_seed_same_views(tmp_path: Path, built: Path) -> None:
    build_museum_scenes(tmp_path / "b", test_views=4, rng=3, progress=False)
    assert (tmp_path / "b" / "test.csv").read_bytes() == (built / "test.csv").read_bytes()


def test_bad_counts(tmp_path: Path) -> None:
    with pytest.raises(BerensonError, match="positive whole number"):
        build_museum_scenes(tmp_path / "x", test_views=0, progress=False)
