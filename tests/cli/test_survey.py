"""``berenson survey``: end-to-end runs and one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from berenson.cli import main


def test_survey_shipped_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["survey", "--json", str(tmp_path / "s.json"), "--out", str(tmp_path / "o")]) == 0
    printed = capsys.readouterr().out
    assert "0.3301" in printed and "17/20" in printed
    res = json.loads((tmp_path / "s.json").read_text())
    q1 = res["questions"]["Q1"]
    assert {"p_value", "mean", "sd", "n"} <= set(q1)
    assert round(q1["p_value"], 4) == 0.3301
    assert (tmp_path / "o" / "table4.md").is_file()
    assert (tmp_path / "o" / "table4.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "o" / "table4.csv").read_text().startswith("question,p_value,mean_informed")


def test_survey_user_file_words_and_numbers(tmp_path: Path) -> None:
    p = tmp_path / "a.csv"
    rows = ["group,question,answer"]
    rows += [f"informed,Q4,{a}" for a in ["Often", "Always", "often", "Sometimes", "5", "4"]]
    rows += [f"naive,Q4,{a}" for a in ["Never", "rarely", "1", "2", "Sometimes", "1"]]
    p.write_text("\n".join(rows) + "\n")
    assert main(["survey", str(p), "--json", str(tmp_path / "s.json"), "--test", "welch"]) == 0
    q4 = json.loads((tmp_path / "s.json").read_text())["questions"]["Q4"]
    assert q4["p_value"] < 0.01 and q4["n"] == {"informed": 6, "naive": 6}


def test_survey_bad_file_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "bad.csv"
    p.write_text("group,question,answer\na,Q1,3\nb,Q1,often-ish\n")
    assert main(["survey", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "bad.csv" in err and "line 3" in err
    assert main(["survey", str(tmp_path / "none.csv")]) == 2
