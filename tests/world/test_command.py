"""``berenson world`` end to end, its bad inputs, and the world benchmark."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pytest

from berenson.cli import main


def test_world_command_draws_map_and_views(tmp_path: Path) -> None:
    out = tmp_path / "w"
    assert main(["world", "--out", str(out), "--walk-s", "3", "--views", "2", "--seed", "1"]) == 0
    index = json.loads((out / "index.json").read_text())
    names = [f["file"] for f in index["files"]]
    assert {"map.png", "plan.png", "views.png", "museum.json"} <= set(names)
    views = [f for f in index["files"] if f["kind"] == "camera"]
    assert len(views) == 4  # start, end of the walk, two artworks
    for f in index["files"]:
        assert (out / f["file"]).is_file()
        if f["file"].endswith(".png"):
            assert cv2.imread(str(out / f["file"])) is not None
    assert any(v["visible"] for v in views)
    assert index["route_problems"] == []  # every leg of the default route is clear
    img = cv2.imread(str(out / views[0]["file"]), cv2.IMREAD_GRAYSCALE)
    assert img.shape == (240, 320)


def test_world_command_is_deterministic(tmp_path: Path) -> None:
    for d in ("a", "b"):
        assert main(["world", "--out", str(tmp_path / d), "--walk-s", "2", "--views", "1"]) == 0
    for name in ("map.png", "view_start.png", "index.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_world_command_hangs_a_folder(tmp_path: Path) -> None:
    import numpy as np

    pics = tmp_path / "pics"
    pics.mkdir()
    for i in range(3):
        cv2.imwrite(
            str(pics / f"p{i}.png"),
            (np.random.default_rng(i).random((40, 40)) * 255).astype("uint8"),
        )
    assert (
        main(
            [
                "world",
                "--out",
                str(tmp_path / "o"),
                "--hang",
                str(pics),
                "--walk-s",
                "0",
                "--views",
                "3",
            ]
        )
        == 0
    )
    assert json.loads((tmp_path / "o" / "museum.json").read_text())["name"] == "museum of pics"


def test_bad_museum_file_one_line_error_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "size_m: [10, 10]\nwalls: [[0, 0, 10, 0]]\nartworks:\n  - {id: x, image: missing.png, wall: 0}\n"
    )
    out = tmp_path / "never"
    assert main(["world", "--museum", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and str(bad) in err and "artworks[0].image" in err
    assert not out.exists()


def test_world_benchmark_quick() -> None:
    from berenson.bench import _REGISTRY
    from berenson.bench.world import bench_world

    assert _REGISTRY["world"] is bench_world
    figures = bench_world(True)
    assert figures["camera_frames_per_s"] > 0 and figures["world_steps_per_s"] > 0
    assert all(isinstance(v, int | float | str) for v in figures.values())


def test_world_command_names_a_route_leg_through_a_wall(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    m = tmp_path / "m.yaml"
    m.write_text(
        "size_m: [10, 10]\n"
        "walls: [[0, 0, 10, 0], [10, 0, 10, 10], [10, 10, 0, 10], [0, 10, 0, 0], [0, 5, 6, 5]]\n"
        "artworks:\n  - {id: a, image: 'skimage:camera', wall: 0, at_m: 5}\n"
        "route: [[2, 2], [8, 2], [8, 8], [2, 8]]\n"
        "start: {x_m: 2, y_m: 2, theta_deg: 0}\n"
    )
    out = tmp_path / "w"
    assert (
        main(["world", "--museum", str(m), "--out", str(out), "--walk-s", "0", "--views", "0"]) == 0
    )
    problems = json.loads((out / "index.json").read_text())["route_problems"]
    assert len(problems) == 1 and problems[0].startswith("leg 3 (2, 8) -> (2, 2) passes 0.")
    assert "berenson: warning: route: leg 3 (2, 8) -> (2, 2)" in capsys.readouterr().err
