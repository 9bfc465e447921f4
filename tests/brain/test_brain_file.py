"""Brain files: safe round trip, atomic save, and bad files (truncated, other version, pickled)."""

from __future__ import annotations

import io
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.brain import Brain, BrainParams, WhereParams
from berenson.brain.brain import FORMAT_VERSION
from berenson.cli import main
from berenson.errors import BerensonError


@pytest.fixture(scope="module")
def brain() -> Brain:
    b = Brain(BrainParams(model="om", where=WhereParams(normalisation_a=1.5)))
    for _ in range(2):
        b.learn(IM.scene("cameraman", 160, 120), "positive")
        b.learn(IM.scene("coins", 150, 110), "negative", centre=(150, 110))
    return b


@pytest.fixture
def brain_file(brain, tmp_path) -> Path:
    p = tmp_path / "brain.npz"
    brain.save(p)
    return p


def _rewrite(src: Path, dst: Path, *, meta=None, drop=(), extra=None, allow_pickle=False) -> Path:
    """Copy a brain file, changing its metadata or arrays."""
    with np.load(src, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files if k not in drop}
    if meta is not None:
        m = json.loads(arrays["meta_json"].tobytes())
        m.update(meta)
        arrays["meta_json"] = np.frombuffer(json.dumps(m).encode(), dtype=np.uint8)
    arrays.update(extra or {})
    np.savez(dst, **arrays)
    return dst


def _same(a, b) -> None:
    assert (a.label, a.position, a.activity) == (b.label, b.position, b.activity)
    np.testing.assert_array_equal(a.competition, b.competition)
    np.testing.assert_array_equal(a.competition_y, b.competition_y)
    np.testing.assert_array_equal(a.point_labels, b.point_labels)
    np.testing.assert_array_equal(a.votes, b.votes)


def test_round_trip_gives_identical_answers(brain, brain_file):
    loaded = Brain.load(brain_file)
    assert loaded.labels == brain.labels and loaded.params == brain.params
    assert loaded.n_neurons == brain.n_neurons and loaded.n_learned_ == brain.n_learned_
    np.testing.assert_array_equal(loaded.saw.weights_, brain.saw.weights_)
    np.testing.assert_array_equal(loaded.values.weights_, brain.values.weights_)
    np.testing.assert_array_equal(loaded.theta_lx.weights_, brain.theta_lx.weights_)
    np.testing.assert_array_equal(loaded.theta_ly.weights_, brain.theta_ly.weights_)
    for img in (IM.scene("cameraman", 200, 140), IM.scene("coins", 120, 90), IM.textured()):
        for model in ("nm", "om"):
            _same(brain.answer(img, model=model), loaded.answer(img, model=model))


def test_learning_goes_on_identically_after_loading(brain, brain_file):
    a, b = brain.copy(), Brain.load(brain_file)
    for x in (IM.textured(), IM.scene("coins", 170, 130)):
        a.learn(x, "neutral")
        b.learn(x, "neutral")
    np.testing.assert_array_equal(a.saw.weights_, b.saw.weights_)
    np.testing.assert_array_equal(a.saw.last_win_, b.saw.last_win_)
    np.testing.assert_array_equal(a.values.weights_, b.values.weights_)


def test_custom_labels_round_trip(tmp_path):
    b = Brain(labels=("vase", "statue", "neutral"))
    b.learn(IM.scene("coins", 160, 120), "statue")
    b.save(tmp_path / "b.npz")
    assert Brain.load(tmp_path / "b.npz").labels == ("vase", "statue", "neutral")


def test_empty_brain_round_trip(tmp_path):
    Brain().save(tmp_path / "e.npz")
    e = Brain.load(tmp_path / "e.npz")
    assert e.n_neurons == 0 and e.answer(IM.textured()).label is None


def test_file_is_loadable_without_pickle(brain_file):
    with np.load(brain_file, allow_pickle=False) as z:
        assert all(z[k].dtype != object for k in z.files)
        meta = json.loads(z["meta_json"].tobytes())
    assert meta["format"] == "berenson-brain" and meta["format_version"] == FORMAT_VERSION


def test_save_is_atomic(brain, brain_file, monkeypatch):
    before = brain_file.read_bytes()

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez_compressed", boom)
    with pytest.raises(OSError):
        brain.save(brain_file)
    assert brain_file.read_bytes() == before
    assert [p.name for p in brain_file.parent.iterdir()] == [brain_file.name]


# -- bad files ------------------------------------------------------------------------------
@pytest.mark.parametrize("keep", [0.0, 0.1, 0.5, 0.9, 0.999])
def test_truncated_file(brain_file, keep):
    raw = brain_file.read_bytes()
    brain_file.write_bytes(raw[: int(len(raw) * keep)])
    with pytest.raises(BerensonError, match="brain.npz") as ei:
        Brain.load(brain_file)
    assert "\n" not in str(ei.value)


def test_corrupt_member_data(brain_file):
    """Bytes flipped inside a compressed member: a one-line error, not a zlib traceback."""
    bad = _bad("corrupt", brain_file, brain_file.parent)
    with pytest.raises(BerensonError, match="bad_corrupt.npz"):
        Brain.load(bad)


def test_other_format_version(brain_file, tmp_path):
    bad = _rewrite(brain_file, tmp_path / "v99.npz", meta={"format_version": 99})
    with pytest.raises(BerensonError, match=r"v99\.npz.*version 99"):
        Brain.load(bad)


def test_pickled_object_array(brain_file, tmp_path):
    bad = tmp_path / "pickled.npz"
    _rewrite(brain_file, bad, extra={"evil": np.array([{"a": 1}, None], dtype=object)})
    with pytest.raises(BerensonError, match=r"pickled\.npz.*pickle"):
        Brain.load(bad)


def test_pickled_metadata(tmp_path):
    bad = tmp_path / "meta.npz"
    np.savez(bad, meta_json=np.array([{"format": "berenson-brain"}], dtype=object))
    with pytest.raises(BerensonError, match="pickle"):
        Brain.load(bad)


@pytest.mark.parametrize(
    "case",
    ["missing", "not_zip", "no_meta", "bad_json", "other_format", "missing_array", "bad_shape",
     "bad_params", "directory", "empty"],
)  # fmt: skip
def test_other_bad_files(brain_file, tmp_path, case):
    p = tmp_path / f"{case}.npz"
    if case == "not_zip":
        p.write_text("hello, I am not a brain\n")
    elif case == "no_meta":
        np.savez(p, saw_weights=np.zeros((1, 400)))
    elif case == "bad_json":
        _rewrite(brain_file, p, extra={"meta_json": np.frombuffer(b"{not json", dtype=np.uint8)})
    elif case == "other_format":
        _rewrite(brain_file, p, meta={"format": "something-else"})
    elif case == "missing_array":
        _rewrite(brain_file, p, drop=("theta_lx",))
    elif case == "bad_shape":
        _rewrite(brain_file, p, extra={"value_weights": np.zeros((3, 7))})
    elif case == "bad_params":
        _rewrite(brain_file, p, meta={"params": {"model": "zz"}})
    elif case == "directory":
        p.mkdir()
    elif case == "empty":
        p.write_bytes(b"")
    with pytest.raises(BerensonError, match=f"{case}.npz") as ei:
        Brain.load(p)
    assert "\n" not in str(ei.value)


# -- through the command line -----------------------------------------------------------------
@pytest.fixture
def test_csv(tmp_path) -> Path:
    IM.write_toy_set(tmp_path / "set")
    return tmp_path / "set" / "test.csv"


def _bad(kind: str, good: Path, tmp_path: Path) -> Path:
    p = tmp_path / f"bad_{kind}.npz"
    if kind == "truncated":
        p.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    elif kind == "version":
        _rewrite(good, p, meta={"format_version": FORMAT_VERSION + 1})
    elif kind == "pickled":
        _rewrite(good, p, extra={"evil": np.array([object()], dtype=object)})
    elif kind == "corrupt":
        raw = bytearray(good.read_bytes())
        with zipfile.ZipFile(io.BytesIO(bytes(raw))) as z:
            info = z.getinfo("saw_weights.npy")
        start = info.header_offset + 30 + len(info.filename) + len(info.extra)
        for k in range(start + 20, start + min(info.compress_size, 400), 7):
            raw[k] ^= 0xFF
        p.write_bytes(bytes(raw))
    return p


@pytest.mark.parametrize("kind", ["truncated", "version", "pickled", "corrupt"])
def test_cli_test_with_bad_brain_file(brain_file, tmp_path, test_csv, capsys, kind):
    bad = _bad(kind, brain_file, tmp_path)
    out_json = tmp_path / "out.json"
    out_json.write_text('{"previous": true}\n')
    rc = main(["test", str(bad), str(test_csv), "--quiet", "--json", str(out_json)])
    err = capsys.readouterr().err
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and bad.name in lines[0] and "Traceback" not in err
    assert out_json.read_text() == '{"previous": true}\n'


def test_console_script_bad_brain_file_no_traceback(brain_file, tmp_path, test_csv):
    bad = _bad("pickled", brain_file, tmp_path)
    proc = subprocess.run(
        [sys.executable, "-c", "import sys; from berenson.cli import main; sys.exit(main())",
         "test", str(bad), str(test_csv), "--quiet"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and bad.name in lines[0] and "pickle" in lines[0]
