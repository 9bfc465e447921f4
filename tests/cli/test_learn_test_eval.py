"""``berenson learn / test / eval`` end to end on built-in images, and every bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.brain import Brain
from berenson.cli import main

JSON_KEYS = {"n", "label_accuracy", "located_accuracy", "position_error_mean_px",
             "position_error_sd_px", "per_object", "test_images_per_s", "recognised",
             "well_located_of_recognised", "position_error_x_mean_px",
             "position_error_x_sd_px"}  # fmt: skip


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    d = IM.write_toy_set(tmp_path_factory.mktemp("toy"))
    img = d["learn"].parent / "img"
    raw = (img / "coins_t0.png").read_bytes()
    (img / "cut.png").write_bytes(raw[: len(raw) // 2])
    (img / "zero.png").write_bytes(b"")
    return d


@pytest.fixture(scope="module")
def brain_file(toy, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("brain") / "brain.npz"
    assert main(["learn", str(toy["learn"]), "-o", str(out), "--quiet"]) == 0
    return out


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    rc = main([*argv, "--quiet"])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


# -- end to end --------------------------------------------------------------------------------
def test_learn_writes_a_brain_and_json(toy, tmp_path, capsys):
    out, info = tmp_path / "b.npz", tmp_path / "learn.json"
    rc, stdout, err = _run(
        ["learn", str(toy["learn"]), "-o", str(out), "--json", str(info)], capsys
    )
    assert rc == 0 and err == ""
    assert "learned 6 images" in stdout
    b = Brain.load(out)
    assert b.labels == ("positive", "negative", "neutral", "surprise") and b.n_learned_ == 6
    d = json.loads(info.read_text())
    assert (
        d["images"] == 6 and d["neurons"] == b.n_neurons and d["model"] == "nm" and d["seed"] == 0
    )


def test_learn_options_reach_the_brain(toy, tmp_path, capsys):
    out = tmp_path / "b.npz"
    rc, _, _ = _run(["learn", str(toy["learn"]), "-o", str(out), "--model", "om", "--labels",
                     "negative,positive", "--normalisation-a", "0.7", "--sigma", "3", "--eps1", "0.6",
                     "--when-full", "adapt", "--field", "joint"],
                    capsys)  # fmt: skip
    assert rc == 0
    b = Brain.load(out)
    assert b.labels == ("negative", "positive") and b.params.model == "pi"  # om = pi
    assert (
        b.params.where.normalisation_a == 0.7
        and b.params.where.sigma == 3.0
        and b.params.eps1 == 0.6
        and b.params.saw.when_full == "adapt"
        and b.params.where.field == "joint"
    )


def test_same_seed_same_brain(toy, tmp_path, capsys):
    for name in ("a", "b"):
        assert (
            _run(
                ["learn", str(toy["learn"]), "-o", str(tmp_path / f"{name}.npz"), "--seed", "5"],
                capsys,
            )[0]
            == 0
        )
    a, b = Brain.load(tmp_path / "a.npz"), Brain.load(tmp_path / "b.npz")
    np.testing.assert_array_equal(a.saw.weights_, b.saw.weights_)
    np.testing.assert_array_equal(a.values.weights_, b.values.weights_)


def test_test_prints_a_table_and_writes_json(toy, brain_file, tmp_path, capsys):
    out = tmp_path / "r.json"
    rc, stdout, err = _run(["test", str(brain_file), str(toy["test"]), "--json", str(out)], capsys)
    assert rc == 0 and err == ""
    assert "label right" in stdout and "per object" in stdout and "cameraman" in stdout
    d = json.loads(out.read_text())
    assert JSON_KEYS <= set(d)
    assert d["n"] == 10 and d["model"] == "nm"
    assert d["label_accuracy"] == 1.0 and d["located_accuracy"] == 1.0
    assert d["position_error_mean_px"] < 10 and d["position_error_sd_px"] >= 0
    assert d["test_images_per_s"] > 0
    assert set(d["per_object"]) == {"cameraman", "coins"}
    for v in d["per_object"].values():
        assert {"n", "label", "located"} <= set(v) and v["n"] == 5


def test_test_model_option_overrides_the_brain(toy, brain_file, tmp_path, capsys):
    out = tmp_path / "r.json"
    assert (
        _run(
            ["test", str(brain_file), str(toy["test"]), "--model", "om", "--json", str(out)], capsys
        )[0]
        == 0
    )
    assert json.loads(out.read_text())["model"] == "pi"  # om: the seeds' old model, PI


@pytest.mark.parametrize("model", ["om", "pi", "pvi", "npvi", "nm", "om-valence"])
def test_eval_with_each_model(toy, tmp_path, capsys, model):
    out, brain = tmp_path / "e.json", tmp_path / "b.npz"
    rc, stdout, _ = _run(["eval", str(toy["learn"]), str(toy["test"]), "--model", model,
                          "--json", str(out), "-o", str(brain)], capsys)  # fmt: skip
    assert rc == 0 and "label right" in stdout
    d = json.loads(out.read_text())
    name = "pi" if model == "om" else model
    assert JSON_KEYS <= set(d) and d["model"] == name and d["n"] == 10
    assert d["label_accuracy"] == 1.0
    assert Brain.load(brain).params.model == name


def test_readout_and_saliency_options(toy, tmp_path, capsys):
    out, brain = tmp_path / "e.json", tmp_path / "b.npz"
    rc, _, _ = _run(["eval", str(toy["learn"]), str(toy["test"]), "--readout", "where-winner",
                     "--saliency", "on-centre", "--json", str(out), "-o", str(brain)],
                    capsys)  # fmt: skip
    assert rc == 0
    b = Brain.load(brain)
    assert b.params.readout == "where-winner" and b.params.frontend.saliency_filter == "on-centre"
    assert Brain().params.readout == "what"
    out2 = tmp_path / "t.json"
    rc, _, _ = _run(["test", str(brain), str(toy["test"]), "--readout", "what", "--json",
                     str(out2)], capsys)  # fmt: skip
    assert rc == 0 and json.loads(out2.read_text())["label_accuracy"] == 1.0


def test_eval_plots(toy, tmp_path, capsys):
    plots, out = tmp_path / "plots", tmp_path / "e.json"
    rc, stdout, _ = _run(["eval", str(toy["learn"]), str(toy["test"]), "--plots", str(plots),
                          "--json", str(out)], capsys)  # fmt: skip
    assert rc == 0
    names = {p.name for p in plots.iterdir()}
    assert "figure8_position_error.png" in names
    assert any(n.startswith("figure9") for n in names)
    assert any(n.startswith("example") for n in names)
    for p in plots.iterdir():
        assert p.read_bytes()[:4] == b"\x89PNG"
    d = json.loads(out.read_text())
    assert d["model"] == "nm" and "pi" in d["other_models"]  # Figure 8: OM (PI) vs NM


def test_tolerance_changes_located_counts_monotonically(toy, brain_file, tmp_path, capsys):
    located, label = [], []
    for tol in ("0", "3", "6", "10", "30", "500"):
        out = tmp_path / f"t{tol}.json"
        assert (
            _run(
                ["test", str(brain_file), str(toy["test"]), "--tolerance", tol, "--json", str(out)],
                capsys,
            )[0]
            == 0
        )
        d = json.loads(out.read_text())
        located.append(d["located_accuracy"])
        label.append(d["label_accuracy"])
    assert located == sorted(located) and located[0] < located[-1]
    assert located[-1] == label[-1] and len(set(label)) == 1


def test_any_string_labels(toy, tmp_path, capsys):
    """Object names as values: the labels found in the CSV."""
    rows = [line.split(",") for line in toy["learn"].read_text().splitlines()[1:]]
    learn = IM.write_csv(toy["learn"].parent / "names_learn.csv",
                         [{"image": r[0], "label": r[4], "x": r[2], "y": r[3]} for r in rows])  # fmt: skip
    rows = [line.split(",") for line in toy["test"].read_text().splitlines()[1:]]
    test = IM.write_csv(toy["test"].parent / "names_test.csv",
                        [{"image": r[0], "label": r[4], "x": r[2], "y": r[3]} for r in rows])  # fmt: skip
    out = tmp_path / "e.json"
    assert _run(["eval", str(learn), str(test), "--json", str(out)], capsys)[0] == 0
    d = json.loads(out.read_text())
    assert d["labels"] == ["cameraman", "coins"] and d["label_accuracy"] == 1.0


# -- bad inputs ----------------------------------------------------------------------------------
GOOD = "img/cameraman_t0.png,positive,160,120,cameraman"
HEADER = "image,label,x,y,object"
ROW_CASES = {  # bad row on line 3 of the CSV
    "x_text": "img/coins_t0.png,negative,abc,120,coins",
    "x_negative": "img/coins_t0.png,negative,-5,120,coins",
    "centre_outside": "img/coins_t0.png,negative,1000,120,coins",
    "hostname": "/etc/hostname,negative,10,10,coins",
    "truncated_png": "img/cut.png,negative,10,10,coins",
    "missing_image": "img/nope.png,negative,10,10,coins",
    "directory": "img,negative,10,10,coins",
    "zero_byte": "img/zero.png,negative,10,10,coins",
}
FILE_CASES = {
    "empty": "",
    "header_only": HEADER + "\n",
    "bad_header": "picture,value,x,y\nimg/coins_t0.png,negative,1,2\n",
}


def _bad_csv(toy: dict[str, Path], case: str, tmp_path: Path) -> Path:
    folder = toy["learn"].parent
    p = folder / f"bad_{case}_{tmp_path.name}.csv"
    if case == "missing_csv":
        return p
    if case == "hostname" and not Path("/etc/hostname").is_file():
        pytest.skip("no /etc/hostname on this machine")
    text = FILE_CASES.get(case)
    if text is None:
        text = f"{HEADER}\n{GOOD}\n{ROW_CASES[case]}\n"
    p.write_text(text)
    return p


def _outputs(tmp_path: Path, brain_file: Path) -> dict[Path, bytes]:
    """Existing output files, to check that a failed run leaves them byte-identical."""
    b, j = tmp_path / "out.npz", tmp_path / "out.json"
    b.write_bytes(b"a brain from an earlier run\n")  # distinct from any brain learned here
    j.write_text('{"earlier": "results"}\n')
    return {b: b.read_bytes(), j: j.read_bytes()}


def _argv(command: str, role: str, bad: Path, toy, brain_file: Path, outs) -> list[str]:
    b, j = (str(p) for p in outs)
    if command == "learn":
        return ["learn", str(bad), "-o", b, "--json", j]
    if command == "test":
        return ["test", str(brain_file), str(bad), "--json", j]
    learn, test = (bad, toy["test"]) if role == "learn" else (toy["learn"], bad)
    return ["eval", str(learn), str(test), "-o", b, "--json", j]


def _check_failure(rc: int, err: str, bad: Path, outs: dict[Path, bytes], line: int | None) -> None:
    assert rc == 2
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("berenson: error: ") and bad.name in lines[0]
    if line is not None:
        assert f"line {line}" in lines[0]
    for p, raw in outs.items():
        assert p.read_bytes() == raw, f"{p.name} was changed by a failed run"


COMMANDS = [("learn", "learn"), ("test", "test"), ("eval", "learn"), ("eval", "test")]
CASES = ["missing_csv", *FILE_CASES, *ROW_CASES]


@pytest.mark.parametrize("command,role", COMMANDS, ids=["learn", "test", "eval-learn", "eval-test"])
@pytest.mark.parametrize("case", CASES)
def test_bad_csv_or_image(toy, brain_file, tmp_path, capsys, command, role, case):
    bad = _bad_csv(toy, case, tmp_path)
    outs = _outputs(tmp_path, brain_file)
    rc, _, err = _run(_argv(command, role, bad, toy, brain_file, outs), capsys)
    _check_failure(rc, err, bad, outs, 3 if case in ROW_CASES else None)


@pytest.mark.parametrize("command", ["test", "eval"])
def test_test_label_unknown_to_the_brain(toy, brain_file, tmp_path, capsys, command):
    bad = toy["test"].parent / f"unknown_{command}.csv"
    bad.write_text(f"{HEADER}\n{GOOD}\nimg/coins_t0.png,joyful,160,120,coins\n")
    outs = _outputs(tmp_path, brain_file)
    rc, _, err = _run(_argv(command, "test", bad, toy, brain_file, outs), capsys)
    _check_failure(rc, err, bad, outs, 3)
    assert "joyful" in err


@pytest.mark.parametrize("command", ["learn", "eval"])
def test_label_outside_labels_option(toy, brain_file, tmp_path, capsys, command):
    bad = toy["learn"].parent / f"restricted_{command}.csv"
    bad.write_text(f"{HEADER}\n{GOOD}\nimg/coins_t0.png,neutral,,,coins\n")
    outs = _outputs(tmp_path, brain_file)
    argv = _argv(command, "learn", bad, toy, brain_file, outs) + ["--labels", "positive,negative"]
    rc, _, err = _run(argv, capsys)
    _check_failure(rc, err, bad, outs, 3)
    assert "neutral" in err


def test_test_set_rows_need_centres(toy, brain_file, tmp_path, capsys):
    bad = toy["test"].parent / "nocentre.csv"
    bad.write_text(f"{HEADER}\n{GOOD}\nimg/coins_t0.png,negative,,,coins\n")
    outs = _outputs(tmp_path, brain_file)
    rc, _, err = _run(_argv("test", "test", bad, toy, brain_file, outs), capsys)
    _check_failure(rc, err, bad, outs, 3)


@pytest.mark.parametrize("option", ["--labels", "--normalisation-a", "--eps1"])
def test_bad_option_values(toy, tmp_path, capsys, option):
    value = {"--labels": "a,a", "--normalisation-a": "-1", "--eps1": "7"}[option]
    out = tmp_path / "b.npz"
    rc, _, err = _run(["learn", str(toy["learn"]), "-o", str(out), option, value], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()


def test_output_path_is_a_folder(toy, tmp_path, capsys):
    rc, _, err = _run(["learn", str(toy["learn"]), "-o", str(tmp_path)], capsys)
    assert rc == 2 and "--output" in err and len(err.strip().splitlines()) == 1


def test_console_script_no_traceback(toy, brain_file, tmp_path):
    """The installed console script: one line on stderr, exit 2, outputs untouched."""
    exe = Path(sys.executable).parent / "berenson"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "berenson.cli"]
    outs = _outputs(tmp_path, brain_file)
    for case in ("hostname", "truncated_png", "header_only"):
        bad = _bad_csv(toy, case, tmp_path)
        argv = _argv("learn", "learn", bad, toy, brain_file, outs)
        proc = subprocess.run([*cmd, *argv, "--quiet"], capture_output=True, text=True, timeout=120)
        _check_failure(proc.returncode, proc.stderr, bad, outs, 3 if case in ROW_CASES else None)
