"""Hostile output paths: every output is checked before any work and nothing pre-existing
changes when a command refuses (exit 2, one line naming the path and the problem)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from _hostile import refused_without_changes, run, snapshot
from berenson.cli import main


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    d = IM.write_toy_set(tmp_path_factory.mktemp("toy"))
    brain = d["learn"].parent / "brain.npz"
    assert main(["learn", str(d["learn"]), "-o", str(brain), "--quiet"]) == 0
    return {**d, "brain": brain}


@pytest.fixture
def work(toy, tmp_path) -> dict[str, Path]:
    """A copy of the toy set's CSVs and brain in ``tmp_path`` (images stay shared)."""
    out = {}
    for key in ("learn", "test", "brain"):
        dst = tmp_path / toy[key].name
        dst.write_bytes(toy[key].read_bytes())
        out[key] = dst
    for key in ("learn", "test"):  # the CSVs name images relative to themselves
        text = toy[key].read_text().replace("img/", f"{toy[key].parent / 'img'}/")
        out[key].write_text(text)
    return out


def _fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


# (case, output path maker, words the message must hold)
FILE_CASES = {
    "the brain itself": (lambda w, t: w["brain"], ["also an input"]),
    "the test CSV": (lambda w, t: w["test"], ["also an input"]),
    "a link to the brain": (
        lambda w, t: (t / "link.json").symlink_to(w["brain"]) or t / "link.json",
        ["also an input"],
    ),
    "a folder": (lambda w, t: t, ["not a folder"]),
    "a missing folder": (lambda w, t: t / "nope" / "x.json", ["does not exist"]),
    "a FIFO": (lambda w, t: _fifo(t / "pipe.json"), ["not a regular file"]),
}


@pytest.mark.parametrize("case", sorted(FILE_CASES))
def test_test_json_output_refused(work, tmp_path, capsys, case):
    make, words = FILE_CASES[case]
    target = make(work, tmp_path)
    argv = ["test", str(work["brain"]), str(work["test"]), "--json", str(target), "--quiet"]
    line = refused_without_changes(argv, capsys, tmp_path, "--json", *words)
    assert str(target) in line or target.name in line


# learn -o BRAIN replacing a brain is its job: the other cases, and its own CSV as output.
@pytest.mark.parametrize(
    "case", sorted(set(FILE_CASES) - {"the brain itself", "a link to the brain"})
)
def test_learn_output_refused(work, tmp_path, capsys, case):
    make, words = FILE_CASES[case]
    target = work["learn"] if case == "the test CSV" else make(work, tmp_path)
    argv = ["learn", str(work["learn"]), "-o", str(target), "--quiet"]
    refused_without_changes(argv, capsys, tmp_path, "--output", *words)


def test_learn_checks_the_json_before_replacing_the_brain(work, tmp_path, capsys):
    argv = ["learn", str(work["learn"]), "-o", str(work["brain"]),
            "--json", str(tmp_path / "ro" / "x.json"), "--quiet"]  # fmt: skip
    refused_without_changes(argv, capsys, tmp_path, "--json", "does not exist")


def test_two_outputs_naming_one_file(work, tmp_path, capsys):
    out = tmp_path / "same.npz"
    argv = ["learn", str(work["learn"]), "-o", str(out), "--json", str(out), "--quiet"]
    refused_without_changes(argv, capsys, tmp_path, "same file")


def test_eval_output_is_an_input(work, tmp_path, capsys):
    argv = ["eval", str(work["learn"]), str(work["test"]), "-o", str(work["test"]), "--quiet"]
    refused_without_changes(argv, capsys, tmp_path, "also an input")


def test_symlinked_output_is_written_through(work, tmp_path, capsys):
    real = tmp_path / "real.json"
    real.write_text("{}")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    rc, _, _ = run(["test", str(work["brain"]), str(work["test"]), "--json", str(link),
                    "--quiet"], capsys)  # fmt: skip
    assert rc == 0 and link.is_symlink() and os.readlink(link) == str(real)
    assert json.loads(real.read_text())["n"] == 10


def test_json_dash_is_standard_output(work, capsys):
    rc, out, err = run(["test", str(work["brain"]), str(work["test"]), "--json", "-",
                        "--quiet"], capsys)  # fmt: skip
    assert rc == 0 and json.loads(out)["n"] == 10  # the JSON alone on stdout
    assert "label right" in err  # the table went to stderr
    assert not Path("-").exists()


def test_survey_json_dash(capsys):
    rc, out, _ = run(["survey", "--json", "-"], capsys)
    assert rc == 0 and "questions" in json.loads(out)


# -- output folders ------------------------------------------------------------------------
FOLDER_COMMANDS = {
    "world": ["world", "--walk-s", "0", "--views", "0"],
    "survey": ["survey"],
    "demo": ["demo", "--minutes", "0.05", "--vision-hz", "2", "--quiet"],
    "population": ["population", "--robots", "2", "--no-checks", "--points", "5", "--quiet"],
    "test --plots": None,
}


def _folder_argv(name: str, work: dict[str, Path], out: Path) -> list[str]:
    if name == "test --plots":
        return ["test", str(work["brain"]), str(work["test"]), "--plots", str(out), "--quiet"]
    return [*FOLDER_COMMANDS[name], "--out", str(out)]


def _option(name: str) -> str:
    return "--plots" if name == "test --plots" else "--out"


@pytest.mark.parametrize("name", sorted(FOLDER_COMMANDS))
def test_non_empty_output_folder_is_refused(work, tmp_path, capsys, name):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine, not the command's\n")
    refused_without_changes(_folder_argv(name, work, out), capsys, tmp_path, out, "not empty",
                            "--force")  # fmt: skip


@pytest.mark.parametrize("name", sorted(FOLDER_COMMANDS))
def test_output_folder_that_is_a_file_or_fifo(work, tmp_path, capsys, name):
    for target in (tmp_path / "file", _fifo(tmp_path / "fifo")):
        if not target.exists():
            target.write_text("x")
        refused_without_changes(_folder_argv(name, work, target), capsys, tmp_path, target,
                                "not a folder")  # fmt: skip


@pytest.mark.parametrize("name", ["world", "survey", "test --plots"])
def test_force_replaces_only_the_commands_files(work, tmp_path, capsys, name):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    argv = _folder_argv(name, work, out) + ["--force"]
    rc, _, err = run(argv, capsys)
    assert rc == 0, err
    assert (out / "notes.txt").read_text() == "mine\n"
    first = snapshot(out)
    assert len(first) > 1
    rc, _, err = run(argv, capsys)  # again: its own files replaced, nothing else
    assert rc == 0, err
    assert set(snapshot(out)) == set(first)


def test_population_resumes_its_own_folder_without_force(tmp_path, capsys):
    out = tmp_path / "pop"
    argv = [*FOLDER_COMMANDS["population"], "--out", str(out)]
    assert run(argv, capsys)[0] == 0
    rc, outtext, err = run(argv, capsys)
    assert rc == 0, err
    assert "2 resumed" in outtext


def test_world_force_over_the_folder_its_museum_came_from(tmp_path, capsys):
    w = tmp_path / "w"
    assert run(["world", "--out", str(w), "--walk-s", "0", "--views", "0"], capsys)[0] == 0
    argv = ["world", "--museum", str(w / "museum.json"), "--out", str(w), "--force"]
    refused_without_changes(argv, capsys, tmp_path, "museum.json", "also an input")
