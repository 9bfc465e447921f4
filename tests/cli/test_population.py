"""``berenson population``: end-to-end runs (built-in and dev data), resume, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from _cli import one_line_error as _err
from berenson.cli import main

SMALL = [
    "--robots",
    "4",
    "--t1-per-object",
    "6",
    "--check-per-object",
    "2",
    "--points",
    "100",
    "--quiet",
]


def test_population_builtin_end_to_end_and_resume(tmp_path: Path, capsys) -> None:
    out, js = tmp_path / "out", tmp_path / "pop.json"
    assert main(["population", *SMALL, "--out", str(out), "--json", str(js)]) == 0
    res = json.loads(js.read_text())
    for p in ("P", "P1", "P2"):
        assert {"mean_iterations", "deviation", "mean_min_iterations", "successes"} <= set(
            res["populations"][p]
        )
    assert 0.0 <= res["fisher_p"] <= 1.0
    for name in (
        "summary.csv",
        "table1.csv",
        "mad.csv",
        "tables.md",
        "report.html",
        "results.json",
        "fig_mean_iterations.png",
        "fig_min_iterations.png",
        "iterations_P2.csv",
    ):
        assert (out / name).is_file(), name
    assert len(list((out / "robots").glob("robot_*.json"))) == 4
    assert "seed, 106 img" in (out / "summary.csv").read_text()
    capsys.readouterr()
    # a rerun resumes every robot and gives the same JSON
    assert (
        main(["population", *SMALL, "--out", str(out), "--json", str(tmp_path / "again.json")]) == 0
    )
    assert "(4 resumed" in capsys.readouterr().out
    again = json.loads((tmp_path / "again.json").read_text())
    assert again["populations"] == res["populations"] and again["fisher_p"] == res["fisher_p"]
    # another seed in the same folder is refused, --fresh starts over
    assert main(["population", *SMALL, "--out", str(out), "--seed", "1"]) == 2
    assert "different run" in _err(capsys)
    assert main(["population", *SMALL, "--out", str(out), "--seed", "1", "--fresh"]) == 0


def _user_study(tmp_path: Path) -> dict[str, Path]:
    from berenson.experiments import datasets as ds

    data = ds.shipped_study("builtin")
    return ds.write_study(data, tmp_path)


def test_population_user_csvs(tmp_path: Path) -> None:
    f = _user_study(tmp_path)
    args = ["population", *SMALL, "--lab", str(f["lab"]), "--museum", str(f["museum"]),
            "--tests", str(f["tests"]), "--json", str(tmp_path / "p.json"), "--no-checks"]  # fmt: skip
    assert main(args) == 0
    assert json.loads((tmp_path / "p.json").read_text())["study"] == "user"


@pytest.mark.parametrize(
    ("which", "edit", "match"),
    [
        ("museum", lambda t: t.replace(",2\n", ",3\n").replace(",3\n", ",5\n"), "has no images"),
        ("tests", lambda t: t.replace("0.2500,", "1.2500,", 1), "gx must be in [0, 1]"),
        ("lab", lambda t: t + t.splitlines()[1] + "\n", "listed twice"),
        ("lab", lambda t: t.replace("image,label", "img,label"), "missing column"),
    ],
)
def test_population_bad_inputs(tmp_path: Path, capsys, which, edit, match) -> None:
    f = _user_study(tmp_path)
    f[which].write_text(edit(f[which].read_text()))
    args = ["population", *SMALL, "--lab", str(f["lab"]), "--museum", str(f["museum"]),
            "--tests", str(f["tests"])]  # fmt: skip
    assert main(args) == 2
    err = _err(capsys)
    assert match in err and f[which].name in err


def test_population_option_errors(tmp_path: Path, capsys) -> None:
    assert main(["population", "--robots", "3", "--quiet"]) == 2
    assert "n_robots" in _err(capsys)
    assert main(["population", "--lab", "x.csv", "--quiet"]) == 2
    assert "together" in _err(capsys)
    assert main(["population", *SMALL, "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "Dask scheduler" in _err(capsys)


@pytest.mark.shared_data
def test_population_dev_data_small(dev_data: Path, tmp_path: Path) -> None:
    js = tmp_path / "dev.json"
    args = ["population", "--data", "dev", "--dev-dir", str(dev_data), "--robots", "2",
            "--t1-per-object", "2", "--check-per-object", "1", "--points", "200", "--quiet",
            "--json", str(js)]  # fmt: skip
    assert main(args) == 0
    res = json.loads(js.read_text())
    assert res["n_test_images"] == 106 and res["study"] == "dev"


def test_population_sweep(tmp_path: Path, capsys) -> None:
    out, js = tmp_path / "sw", tmp_path / "sw.json"
    args = ["population", *SMALL, "--no-checks", "--sweep", "eps1_t2=0.3,0.9", "--out", str(out),
            "--json", str(js)]  # fmt: skip
    assert main(args) == 0
    res = json.loads(js.read_text())
    assert [r["sweep"]["value"] for r in res] == [0.3, 0.9]
    assert [r["params"]["eps1_t2"] for r in res] == [0.3, 0.9]
    assert (out / "sweep.csv").read_text().count("\n") == 3
    assert (out / "eps1_t2=0.9" / "results.json").is_file()
    assert main(["population", *SMALL, "--sweep", "colour=1"]) == 2
    assert "FIELD one of" in _err(capsys)
    assert main(["population", *SMALL, "--sweep", "n_robots=3"]) == 2
    assert "n_robots" in _err(capsys)


def test_population_brain_options(tmp_path: Path, capsys) -> None:
    js = tmp_path / "b.json"
    args = ["population", *SMALL, "--no-checks", "--neurons", "900", "--view-source", "gradient",
            "--saliency", "on-centre", "--same-order", "--json", str(js)]  # fmt: skip
    assert main(args) == 0
    res = json.loads(js.read_text())
    assert "n_max=900" in res["robot"] and "gradient" in res["robot"]
    assert "on-centre" in res["robot"]
    assert res["params"]["shuffle_t1"] is False
    assert res["populations"]["P"]["deviation"] == 0.0  # same history, deterministic Brain
    assert main(["population", *SMALL, "--neurons", "0"]) == 2
    assert "--neurons" in _err(capsys)
