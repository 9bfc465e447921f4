"""Hostile input files, one family per kind (images, CSVs, brains, museums, surveys, numeric
options): each is refused with exit 2 and one line naming the file and the problem, no
traceback, and no pre-existing file changes."""

from __future__ import annotations

import io
import json
import os
import pickle
from pathlib import Path

import cv2
import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from _hostile import refused_without_changes, run
from berenson.cli import build_parser, main


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    d = IM.write_toy_set(tmp_path_factory.mktemp("toy"))
    brain = d["learn"].parent / "brain.npz"
    assert main(["learn", str(d["learn"]), "-o", str(brain), "--quiet"]) == 0
    return {**d, "brain": brain}


def _fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def _link(path: Path, target: str) -> Path:
    path.symlink_to(target)
    return path


# -- images (as rows of a learning CSV) ----------------------------------------------------
def _image_case(case: str, d: Path, toy: dict[str, Path]) -> Path:
    good = (toy["learn"].parent / "img" / "coins_t0.png").read_bytes()
    p = d / f"bad_{case}.png"
    if case == "fifo":
        return _fifo(p)
    if case == "device":
        return _link(p, "/dev/zero")
    if case == "missing":
        return p
    if case == "folder":
        p.mkdir()
        return p
    data = {
        "text": b"hello, not an image\n",
        "empty": b"",
        "truncated": good[: len(good) // 2],
        "one pixel": cv2.imencode(".png", np.zeros((1, 1), np.uint8))[1].tobytes(),
        "too big a file": good,
    }[case]
    p.write_bytes(data)
    return p


IMAGE_CASES = {
    "fifo": "not a regular file",
    "device": "not a regular file",
    "missing": "no such file",
    "folder": "is a folder",
    "text": "not an image",
    "empty": "empty file",
    "truncated": "truncated",
    "one pixel": "too small",
    "too big a file": "larger than the limit",
}


# (with test, the size limit would refuse the brain first: see test_bad_brain)
@pytest.mark.parametrize(
    ("command", "case"),
    [(c, k) for c in ("learn", "test") for k in sorted(IMAGE_CASES)
     if (c, k) != ("test", "too big a file")],
)  # fmt: skip
def test_bad_image_in_a_csv(toy, tmp_path, capsys, monkeypatch, case, command):
    if case == "too big a file":
        monkeypatch.setenv("BERENSON_MAX_FILE_MB", "0.001")
    bad = _image_case(case, tmp_path, toy)
    src = toy["learn" if command == "learn" else "test"]
    rows = src.read_text().replace("img/", f"{src.parent / 'img'}/").splitlines()
    first = rows[1].split(",")
    first[0] = str(bad)
    csv_path = tmp_path / "set.csv"
    csv_path.write_text("\n".join([rows[0], ",".join(first), *rows[2:]]) + "\n")
    out = tmp_path / "brain.npz"
    out.write_bytes(b"previous brain")
    argv = (
        ["learn", str(csv_path), "-o", str(out), "--quiet"]
        if command == "learn"
        else ["test", str(toy["brain"]), str(csv_path), "--quiet"]
    )
    refused_without_changes(argv, capsys, tmp_path, csv_path, "line 2", bad.name,
                            IMAGE_CASES[case])  # fmt: skip


# -- CSVs ----------------------------------------------------------------------------------
def _csv_case(case: str, p: Path, toy: dict[str, Path]) -> Path:
    text = toy["learn"].read_text().replace("img/", f"{toy['learn'].parent / 'img'}/")
    lines = text.splitlines()
    if case == "fifo":
        return _fifo(p)
    if case == "device":
        return _link(p, "/dev/zero")
    data = {
        "not utf-8": b"image,label,x,y\n\xff\xfe\xfa,positive,1,2\n",
        "binary": bytes(range(256)) * 4,
        "inf coordinate": (
            "\n".join([lines[0], lines[1].replace(",,,", ",inf,3,")]) + "\n"
        ).encode(),
        "nan coordinate": (
            "\n".join([lines[0], lines[1].replace(",,,", ",3,nan,")]) + "\n"
        ).encode(),
        "too many rows": (text * 3).encode(),
        "header only": (lines[0] + "\n").encode(),
        "missing column": b"image,label,x\na.png,positive,3\n",
        "huge field": b"image,label,x,y\n" + b"a" * 200_000 + b",positive,,\n",
        "more fields": ("\n".join([lines[0], lines[1] + ",extra,more"]) + "\n").encode(),
    }[case]
    p.write_bytes(data)
    return p


CSV_CASES = {
    "fifo": "not a regular file",
    "device": "not a regular file",
    "not utf-8": "bad encoding",
    "binary": "",
    "inf coordinate": "out of range",
    "nan coordinate": "out of range",
    "too many rows": "BERENSON_MAX_CSV_ROWS",
    "header only": "no rows",
    "missing column": "missing column",
    "huge field": "malformed CSV",
    "more fields": "more fields",
}


@pytest.mark.parametrize("case", sorted(CSV_CASES))
def test_bad_learning_csv(toy, tmp_path, capsys, monkeypatch, case):
    monkeypatch.setenv("BERENSON_MAX_CSV_ROWS", "8")
    bad = _csv_case(case, tmp_path / "learn.csv", toy)
    argv = ["learn", str(bad), "-o", str(tmp_path / "b.npz"), "--quiet"]
    refused_without_changes(argv, capsys, tmp_path, bad, CSV_CASES[case])


# -- brains --------------------------------------------------------------------------------
def _arrays(brain: Path) -> dict[str, np.ndarray]:
    with np.load(brain) as z:
        return {k: z[k] for k in z.files}


def _savez(p: Path, arrays: dict[str, np.ndarray]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    p.write_bytes(buf.getvalue())


def _with_meta(arrays: dict[str, np.ndarray], **changes) -> dict[str, np.ndarray]:
    meta = json.loads(arrays["meta_json"].tobytes())
    meta.update(changes)
    return {**arrays, "meta_json": np.frombuffer(json.dumps(meta).encode(), np.uint8)}


def _brain_case(case: str, p: Path, good: Path) -> Path:
    a = _arrays(good)
    if case == "fifo":
        return _fifo(p)
    if case == "device":
        return _link(p, "/dev/zero")
    if case == "too big a file":
        p.write_bytes(good.read_bytes() + b"\0" * (2 * 1024 * 1024))
    elif case == "npy":
        buf = io.BytesIO()
        np.save(buf, a["saw_weights"])
        p.write_bytes(buf.getvalue())
    elif case == "text":
        p.write_text("this is a text file, not a brain\n")
    elif case == "pickle":
        p.write_bytes(pickle.dumps({"weights": [1, 2, 3]}))
    elif case == "empty":
        p.write_bytes(b"")
    elif case == "truncated":
        raw = good.read_bytes()
        p.write_bytes(raw[: len(raw) // 2])
    elif case in ("nan weights", "inf weights"):
        w = a["value_weights"].astype(float)
        w[0, 0] = np.nan if case == "nan weights" else np.inf
        _savez(p, {**a, "value_weights": w})
    elif case == "string version":
        _savez(p, _with_meta(a, format_version="1"))
    elif case == "future version":
        _savez(p, _with_meta(a, format_version=7))
    elif case == "object array":
        _savez(p, {**a, "saw_weights": np.array([{"x": 1}], dtype=object)})
    elif case == "many arrays":
        _savez(p, {**a, **{f"extra{k}": np.zeros(1) for k in range(20)}})
    return p


BRAIN_CASES = {
    "fifo": "not a regular file",
    "device": "not a regular file",
    "npy": ".npy array",
    "text": "not an .npz archive",
    "pickle": "a pickle",
    "empty": "not an .npz archive",
    "truncated": "truncated or not a brain file",
    "nan weights": "NaN or infinite",
    "inf weights": "NaN or infinite",
    "string version": "must be an integer, got '1'",
    "future version": "version 7 is not supported",
    "object array": "pickled objects",
    "many arrays": "more than a brain file",
    "too big a file": "BERENSON_MAX_FILE_MB",
}


@pytest.mark.parametrize("case", sorted(BRAIN_CASES))
def test_bad_brain(toy, tmp_path, capsys, monkeypatch, case):
    monkeypatch.setenv("BERENSON_MAX_FILE_MB", "1")
    bad = _brain_case(case, tmp_path / "brain.npz", toy["brain"])
    argv = ["test", str(bad), str(toy["test"]), "--json", str(tmp_path / "r.json"), "--quiet"]
    line = refused_without_changes(argv, capsys, tmp_path, bad, BRAIN_CASES[case])
    if case == "text":
        assert "pickle" not in line


# -- museums (YAML and JSON) ---------------------------------------------------------------
GOOD_MUSEUM = """name: tiny
size_m: [10, 8]
walls:
  - [0, 0, 10, 0]
  - [10, 0, 10, 8]
  - [10, 8, 0, 8]
  - [0, 8, 0, 0]
start: {x_m: 5, y_m: 4, theta_deg: 0}
"""


def _museum_case(case: str, d: Path) -> Path:
    p = d / ("museum.json" if case.startswith("json") else "museum.yaml")
    if case == "fifo":
        return _fifo(p)
    if case == "device":
        return _link(p, "/dev/zero")
    text = {
        "deep nesting": "a: " + "[" * 2000 + "]" * 2000 + "\n",
        "json deep nesting": '{"a": ' + "[" * 5000 + "]" * 5000 + "}",
        "python tag": "!!python/object/apply:os.system ['echo pwned']\n",
        "too many walls": GOOD_MUSEUM.replace(
            "walls:\n", "walls:\n" + "  - [1, 1, 2, 2]\n" * 10_001
        ),
        "too big a file": GOOD_MUSEUM + "#" * (5 * 1024 * 1024) + "\n",
        "nan size": GOOD_MUSEUM.replace("[10, 8]", "[.nan, 8]"),
        "not a mapping": "- 1\n- 2\n",
    }.get(case)
    if case == "not utf-8":
        p.write_bytes(b"name: \xff\xfe\n")
    else:
        p.write_text(text)
    return p


MUSEUM_CASES = {
    "fifo": "not a regular file",
    "device": "not a regular file",
    "deep nesting": "nested too deeply",
    "json deep nesting": "nested too deeply",
    "python tag": "not valid YAML",
    "too many walls": "more than the limit",
    "too big a file": "larger than the limit",
    "nan size": "size_m",
    "not a mapping": "must hold a mapping",
    "not utf-8": "not UTF-8",
}


@pytest.mark.parametrize("case", sorted(MUSEUM_CASES))
@pytest.mark.parametrize("command", ["world", "demo"])
def test_bad_museum(tmp_path, capsys, case, command):
    bad = _museum_case(case, tmp_path)
    argv = [command, "--museum", str(bad), "--out", str(tmp_path / "out")]
    if command == "demo":
        argv += ["--minutes", "0.05", "--quiet"]
    refused_without_changes(argv, capsys, tmp_path, bad, MUSEUM_CASES[case])
    assert not (tmp_path / "out").exists()


def test_worlds_museum_json_is_read_by_demo(tmp_path, capsys):
    assert run(["world", "--out", str(tmp_path / "w"), "--walk-s", "0", "--views", "0"],
               capsys)[0] == 0  # fmt: skip
    rc, out, err = run(["demo", "--museum", str(tmp_path / "w" / "museum.json"), "--minutes",
                        "0.05", "--vision-hz", "2", "--quiet", "--out", str(tmp_path / "d")],
                       capsys)  # fmt: skip
    assert rc == 0, err
    assert json.loads((tmp_path / "d" / "summary.json").read_text())["visit_s"] == 3.0


# -- surveys -------------------------------------------------------------------------------
SURVEY_CASES = {
    "inf answer": ("group,question,answer\na,Q1,inf\nb,Q1,3\n", "'inf' is not 1-5"),
    "nan answer": ("group,question,answer\na,Q1,nan\nb,Q1,3\n", "'nan' is not 1-5"),
    "six": ("group,question,answer\na,Q1,6\nb,Q1,3\n", "'6' is not 1-5"),
    "one group": ("group,question,answer\na,Q1,2\na,Q1,3\n", "exactly two groups"),
    "fifo": (None, "not a regular file"),
    "not utf-8": (b"group,question,answer\n\xff,Q1,3\n", "bad encoding"),
}


@pytest.mark.parametrize("case", sorted(SURVEY_CASES))
def test_bad_survey(tmp_path, capsys, case):
    content, words = SURVEY_CASES[case]
    p = tmp_path / "answers.csv"
    if content is None:
        _fifo(p)
    elif isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content)
    argv = ["survey", str(p), "--json", str(tmp_path / "s.json")]
    refused_without_changes(argv, capsys, tmp_path, p, words)


# -- numeric options -----------------------------------------------------------------------
def _float_options() -> list[tuple[str, str]]:
    import argparse

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    found = []
    for name, p in sub.choices.items():
        for action in p._actions:
            assert action.type is not float, f"{name} {action.option_strings}: plain float"
            if getattr(action.type, "__name__", "") == "number":
                found.append((name, action.option_strings[-1]))
    return found


FLOAT_OPTIONS = _float_options()


def test_the_float_options_are_found():
    assert ("test", "--tolerance") in FLOAT_OPTIONS and ("demo", "--minutes") in FLOAT_OPTIONS
    assert ("learn", "--normalisation-a") in FLOAT_OPTIONS and len(FLOAT_OPTIONS) >= 15


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN"])
@pytest.mark.parametrize(("command", "option"), FLOAT_OPTIONS)
def test_non_finite_numbers_are_refused(tmp_path, capsys, command, option, value):
    refused_without_changes([command, f"{option}={value}"], capsys, tmp_path, option, "finite")


@pytest.mark.parametrize("command", ["learn", "eval", "scenes", "world", "demo", "population"])
def test_negative_seed_is_refused(tmp_path, capsys, command):
    refused_without_changes([command, "--seed", "-1"], capsys, tmp_path, "--seed", ">= 0")
