"""``berenson scenes``: end-to-end runs and one-line errors."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from berenson.cli import main

SMALL = ["--objects", "3", "--learn-per-object", "2", "--test-per-object", "2", "--quiet"]


def test_scenes_builtin_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sc"
    assert main(["scenes", str(out), "--kind", "builtin", "--seed", "4", *SMALL]) == 0
    printed = capsys.readouterr().out
    assert "6 learning and 6 test images of 3 objects" in printed
    for name in ("learn.csv", "test.csv", "scenes.json", "preview.png"):
        assert (out / name).is_file()
    meta = json.loads((out / "scenes.json").read_text())
    assert meta["seed"] == 4 and meta["complete"]
    with open(out / "test.csv", encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 and all((out / r["image"]).is_file() for r in rows)


def test_scenes_custom_labels_and_force(tmp_path: Path) -> None:
    out = tmp_path / "sc"
    args = ["scenes", str(out), "--kind", "builtin", "--labels", "cat,dog", *SMALL]
    assert main(args) == 0
    with open(out / "learn.csv", encoding="utf-8", newline="") as fh:
        labels = {r["label"] for r in csv.DictReader(fh)}
    assert labels == {"cat", "dog"}
    before = (out / "learn.csv").read_bytes()
    assert main(args) == 2  # not empty: refuses, keeps the build
    assert (out / "learn.csv").read_bytes() == before
    assert main([*args, "--force", "--no-preview"]) == 0
    assert (out / "learn.csv").read_bytes() == before  # same seed, same build
    assert not (out / "preview.png").exists()


def test_scenes_folder_kind(tmp_path: Path) -> None:
    import cv2
    import numpy as np

    src = tmp_path / "art"
    src.mkdir()
    for i in range(4):
        img = np.random.default_rng(i).integers(0, 255, (60, 80), dtype=np.uint8)
        cv2.imwrite(str(src / f"a{i}.jpg"), img)
    out = tmp_path / "sc"
    assert main(["scenes", str(out), "--kind", "folder", "--source", str(src), *SMALL]) == 0
    assert (out / "test.csv").is_file()


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--kind", "builtin", "--objects", "0"], "--objects"),
        (["--kind", "builtin", "--test-per-object", "-1"], "--test-per-object"),
        (["--kind", "builtin", "--learn-per-object", "0"], "--learn-per-object"),
        (["--kind", "builtin", "--objects", "40"], "--objects"),
        (["--kind", "builtin", "--labels", "a,,b"], "--labels"),
        (["--kind", "folder"], "--source"),
        (["--kind", "folder", "--source", "/no/such/dir"], "/no/such/dir"),
        (["--kind", "coil", "--source", "/no/such/dir"], "/no/such/dir"),
    ],
)
def test_scenes_bad_input_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], needle: str
) -> None:
    out = tmp_path / "sc"
    assert main(["scenes", str(out), *extra, "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("berenson: error:") and "\n" not in err and needle in err
    assert "Traceback" not in err
    assert not out.exists()


def test_scenes_folder_without_images(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "empty"
    src.mkdir()
    (src / "readme.txt").write_text("no images here")
    assert main(["scenes", str(tmp_path / "sc"), "--kind", "folder", "--source", str(src)]) == 2
    err = capsys.readouterr().err
    assert "no images" in err and str(src) in err


def test_scenes_param_overrides(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sc"
    extra = ["--param", "test_yaw_deg=45", "--param", "test_scale=0.8,1.2"]
    extra += ["--param", "same_hanging=true", "--no-preview"]
    assert main(["scenes", str(out), "--kind", "builtin", *SMALL, *extra]) == 0
    params = json.loads((out / "scenes.json").read_text())["params"]
    assert params["test_yaw_deg"] == 45.0 and params["test_scale"] == [0.8, 1.2]
    assert params["same_hanging"] is True
    capsys.readouterr()
    for bad, needle in (
        ("test_yaw_deg=80", "test_yaw_deg"),
        ("nope=1", "NAME=VALUE"),
        ("test_scale=a,b", "test_scale"),
    ):
        assert main(["scenes", str(tmp_path / "x"), "--kind", "builtin", "--param", bad]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("berenson: error: --param") and needle in err and "\n" not in err


def test_scenes_multi_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "m"
    args = ["scenes", str(out), "--kind", "multi", "--param", "three_objects=1", *SMALL]
    assert main(args) == 0
    assert "of 7 objects" in capsys.readouterr().out  # 3 targets, 2 neutral, 2 two-valued
    with open(out / "test.csv", encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 and all(r["target"] and len(r["others"].split(";")) == 2 for r in rows)
    assert main(["scenes", str(tmp_path / "x"), "--kind", "multi", "--param", "bogus=1"]) == 2
    assert main(["scenes", str(tmp_path / "y"), "--kind", "multi", "--labels", "a,b"]) == 2


def test_scenes_museum_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "mu"
    assert main(["scenes", str(out), "--kind", "museum", "--test-per-object", "1", "--quiet"]) == 0
    assert "13 test images of 17 objects" in capsys.readouterr().out
    assert main(["scenes", str(tmp_path / "z"), "--kind", "museum", "--param", "x=1"]) == 2
