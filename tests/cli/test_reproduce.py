"""``berenson reproduce NAME``: every family of entries end to end on the built-in data."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from _cli import one_line_error as _err
from berenson.cli import main
from berenson.experiments.reproduce import ENTRIES, family


def test_every_entry_has_a_family() -> None:
    families = {family(e) for e in ENTRIES}
    assert families == {"recognition", "population", "survey", "readability"}
    assert {"paladyn2018-table1", "paladyn2018-table3", "paladyn2018-table4",
            "paladyn2018-fig18", "paladyn2018-fig19", "roman2017-table4",
            "roman2017-table2", "roman2017-fig8", "roman2017-fig9", "roman2017-table5",
            "paladyn2018-table2", "paladyn2018-fig16", "paladyn2018-fig17"} <= set(ENTRIES)  # fmt: skip


def test_recognition_ablation_on_multi_object_scenes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "r"
    args = ["reproduce", "recognition", "--kind", "multi", "--test-per-object", "1"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    for col in ("OM = PI", "PVI", "NPVI", "NM", "OM-valence (w-w)", "NM (w-w)"):
        assert col in printed
    kind = json.loads((out / "recognition.json").read_text())["kinds"]["multi"]
    assert {"pi", "pvi", "npvi", "nm", "om-valence", "nm/where-winner", "om"} <= set(kind)
    # the seeds' readout: one label, one set of recognised images for every step
    assert len({kind[m]["recognised"] for m in ("pi", "pvi", "npvi", "nm")}) == 1
    assert kind["om"]["well_located_of_recognised"] == kind["pi"]["well_located_of_recognised"]
    for key in ("recognised", "well_located_of_recognised", "position_error_x_mean_px",
                "position_error_x_sd_px", "position_error_mean_px"):  # fmt: skip
        assert key in kind["nm"]
    # cached: the second run reuses the scenes
    scenes = out / "scenes-multi-seed0-t1" / "scenes.json"
    before = scenes.read_text()
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    assert scenes.read_text() == before


def test_recognition_entry_builtin(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r"
    args = ["reproduce", "roman2017-fig8", "--kind", "builtin", "--test-per-object", "2"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "69.4 %" in printed and "OM" in printed and "NM" in printed
    doc = json.loads((out / "roman2017-fig8.json").read_text())
    nm = doc["kinds"]["builtin"]["nm"]
    assert nm["n"] == 26 and 0.0 <= nm["label_accuracy"] <= 1.0
    assert (out / "figures-builtin" / "figure8_position_error.png").is_file()
    assert "| label right (Paladyn) | 68.6 % (892) |" in (out / "roman2017-fig8.md").read_text()
    assert doc["scene_params"]["same_hanging"] is True
    scenes = out / "scenes-builtin-seed0-t2"
    # the same options reuse the scenes; other scene parameters rebuild them
    before = (scenes / "scenes.json").read_text()
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    assert (scenes / "scenes.json").read_text() == before
    assert main([*args, "--out", str(out), "--quiet", "--param", "same_hanging=false"]) == 0
    capsys.readouterr()
    assert json.loads((scenes / "scenes.json").read_text())["params"]["same_hanging"] is False
    assert (
        json.loads((out / "roman2017-fig8.json").read_text())["scene_params"]["same_hanging"]
        is False
    )


def test_population_entries_builtin_share_one_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "p"
    assert (
        main(["reproduce", "paladyn2018-table3", "--kind", "builtin", "--out", str(out), "--quiet"])
        == 0
    )
    printed = capsys.readouterr().out
    assert "Table 3" in printed and "78.4" in printed  # the seed's P beside ours
    doc = json.loads((out / "paladyn2018-table3.json").read_text())
    assert doc["n_robots"] == 16 and doc["n_test_images"] == 18
    for p in ("P", "P1", "P2"):
        assert {"mean_iterations", "deviation", "mean_min_iterations", "successes"} <= set(
            doc["populations"][p]
        )
    folder = Path(doc["folder"])
    assert (folder / "report.html").is_file() and len(
        list((folder / "robots").glob("*.json"))
    ) == 16
    # the other entries reuse the finished robots
    assert (
        main(["reproduce", "paladyn2018-fig19", "--kind", "builtin", "--out", str(out), "--quiet"])
        == 0
    )
    capsys.readouterr()
    fig = json.loads((out / "paladyn2018-fig19.json").read_text())
    assert fig["populations"] == doc["populations"]
    assert [Path(f).name for f in fig["figures"]] == ["fig_min_iterations.png"]
    assert "Fisher" not in (out / "paladyn2018-fig19.md").read_text()
    assert (
        main(["reproduce", "paladyn2018-mad", "--kind", "builtin", "--out", str(out), "--quiet"])
        == 0
    )
    assert "Fisher's exact p" in capsys.readouterr().out
    # the first test's entries: the seeds' Table 2 beside ours (the builtin test has 18 images)
    assert (
        main(["reproduce", "paladyn2018-table2", "--kind", "builtin", "--out", str(out), "--quiet"])
        == 0
    )
    printed = capsys.readouterr().out
    assert "Table 2" in printed and "85" in printed and "78.4" not in printed
    t2 = json.loads((out / "paladyn2018-table2.json").read_text())
    assert t2["populations"] == doc["populations"] and t2["seed_table"] == "table2"
    assert "seed, 18 img" in (out / "paladyn2018-table2.md").read_text()
    assert (
        main(["reproduce", "paladyn2018-fig16", "--kind", "builtin", "--out", str(out), "--quiet"])
        == 0
    )
    capsys.readouterr()
    assert [
        Path(f).name for f in json.loads((out / "paladyn2018-fig16.json").read_text())["figures"]
    ] == ["fig_mean_iterations.png"]


def test_survey_entry(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reproduce", "roman2017-table4", "--out", str(tmp_path)]) == 0
    assert "0.3301" in capsys.readouterr().out
    assert (tmp_path / "roman2017-table4.png").read_bytes()[:4] == b"\x89PNG"
    assert "![roman2017-table4.png]" in (tmp_path / "roman2017-table4.md").read_text()
    doc = json.loads((tmp_path / "roman2017-table4.json").read_text())
    assert round(doc["questions"]["Q1"]["p_value"], 4) == 0.3301


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["paladyn2018-table1", "--kind", "coil"], "no --kind but builtin"),
        (["paladyn2018-table1", "--kind", "builtin", "--workers", "0"], "--workers must be >= 1"),
        (["roman2017-fig9", "--kind", "builtin", "--test-per-object", "0"], "--test-per-object"),
        (["roman2017-fig9", "--kind", "builtin", "--param", "same_hanging=maybe"], "same_hanging"),
        (["roman2017-fig9", "--kind", "builtin", "--param", "bogus=1"], "NAME=VALUE"),
        (["paladyn2018-table3", "--kind", "builtin", "--when-full", "adapt"], "--when-full is an"),
        (
            ["paladyn2018-table3", "--kind", "builtin", "--param", "same_place=true"],
            "--param is an",
        ),
        (["roman2017-table4", "--seed", "3"], "takes only --out"),
        (["roman2017-table5", "--visits", "0"], "--visits"),
        (["roman2017-table5", "--minutes", "-1"], "--minutes"),
        (["roman2017-table5", "--kind", "builtin"], "the readability entry takes"),
        (["paladyn2018-table3", "--kind", "builtin", "--visits", "3"], "readability entry"),
    ],
)
def test_bad_options_one_line(tmp_path: Path, capsys, args: list[str], message: str) -> None:
    assert main(["reproduce", *args, "--out", str(tmp_path / "o"), "--quiet"]) != 0
    assert message in _err(capsys)


def test_population_entry_without_dev_data(tmp_path: Path, capsys) -> None:
    missing = tmp_path / "nowhere"
    args = ["reproduce", "paladyn2018-table3", "--data", str(missing), "--out", str(tmp_path / "o")]
    assert main(args) != 0
    err = _err(capsys)
    assert "dev data folder not found" in err and str(missing) in err


def test_readability_entry(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t5"
    args = ["reproduce", "roman2017-table5", "--visits", "1", "--minutes", "0.5", "--quiet"]
    assert main([*args, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "OM < 3" in printed and "0.57" in printed and "0.76" in printed
    doc = json.loads((out / "roman2017-table5.json").read_text())
    assert doc["seeds"] == [0] and doc["visit_s"] == 30.0 and doc["brain_model"] == "nm"
    assert set(doc["table5"]) == {"few", "often"}
    assert doc["seeds_table5"]["few"]["rate"] == 0.57
    assert "| OM >= 3 |" in (out / "roman2017-table5.md").read_text()
