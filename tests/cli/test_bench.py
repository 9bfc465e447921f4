"""``berenson bench``: the vision benchmark reports frames_per_s and saw_learn_per_s."""

from __future__ import annotations

import json
import sys

from berenson.cli import main


def test_list_shows_vision(capsys):
    assert main(["bench", "--list"]) == 0
    assert "vision" in capsys.readouterr().out.split()


def test_quick_vision_bench_json(tmp_path, capsys, monkeypatch):
    """Without artlib (hidden here: its FuzzyART takes minutes even in --quick)."""
    monkeypatch.setitem(sys.modules, "artlib", None)
    out = tmp_path / "bench.json"
    assert main(["bench", "--quick", "--only", "vision", "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    for key in ("frames_per_s", "saw_learn_per_s"):
        assert isinstance(d[key], int | float) and d[key] > 0, key
        assert d["vision"][key] == d[key]
    assert d["vision"]["opencv_floor_frames_per_s"] > 0
    assert 0 < d["vision"]["opencv_share_of_frame"]
    assert "machine" in d
    assert "artlib_fuzzyart_learn_per_s" not in d and "artlib" in d
    assert "frames_per_s" in capsys.readouterr().out


def test_unknown_benchmark_is_a_one_line_error(capsys):
    assert main(["bench", "--only", "no-such-bench"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "no-such-bench" in err


def test_quick_live_bench(tmp_path, capsys):
    import importlib.util

    import pytest

    if not all(importlib.util.find_spec(m) for m in ("starlette", "uvicorn", "websockets")):
        pytest.skip("the [live] extra is not installed")
    out = tmp_path / "bench.json"
    assert main(["bench", "--quick", "--only", "live", "--json", str(out)]) == 0
    d = json.loads(out.read_text())["live"]
    for key in ("dashboard_frames_per_s_1_page", "dashboard_frames_per_s_4_pages", "kiosk_round_trip_ms_median_1_page",
                "kiosk_round_trip_ms_median_4_pages", "visit_realtime_factor_ratio"):  # fmt: skip
        assert d[key] > 0, key
