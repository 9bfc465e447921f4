"""The wrong messages and small library fixes of the hardening issue, each checked once."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from _hostile import run


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    return IM.write_toy_set(tmp_path_factory.mktemp("toy"))


def test_eval_speaks_as_eval(toy, capsys):
    rc, out, err = run(["eval", str(toy["learn"]), str(toy["test"]), "--quiet"], capsys)
    assert rc == 0, err
    assert "berenson eval:" in out and "berenson test:" not in out


def test_test_has_no_seed_option(toy, tmp_path, capsys):
    # Testing draws nothing at random: a --seed there would do nothing, so there is none.
    rc, _, err = run(["test", "b.npz", str(toy["test"]), "--seed", "3"], capsys)
    assert rc == 2 and "unrecognized arguments: --seed" in err


def test_bench_table_keeps_the_install_hint(monkeypatch, capsys):
    import berenson.bench as bench

    monkeypatch.setattr(bench, "all_benchmarks",
                        lambda: {"fake": lambda quick: {"artlib": "pip install 'berenson[artlib]'"}})  # fmt: skip
    rc, out, _ = run(["bench"], capsys)
    assert rc == 0 and "berenson[artlib]" in out


def test_scenes_from_a_folder_of_six_images_without_objects(tmp_path, capsys):
    src = tmp_path / "pictures"
    src.mkdir()
    rng = np.random.default_rng(0)
    for k in range(6):
        cv2.imwrite(str(src / f"p{k}.png"), (rng.random((90, 120, 3)) * 255).astype(np.uint8))
    rc, out, err = run(["scenes", str(tmp_path / "sc"), "--kind", "folder", "--source", str(src),
                        "--learn-per-object", "1", "--test-per-object", "1", "--quiet",
                        "--no-preview"], capsys)  # fmt: skip
    assert rc == 0, err
    assert "6 objects" in out


def test_setuptools_is_new_enough_for_the_licence_string():
    text = (Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    assert 'license = "MIT"' in text and '"setuptools>=77"' in text
