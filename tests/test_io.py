"""Safe file I/O: atomic writes keep the previous file on failure; clear image read errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.io import atomic_open, is_image_path, read_image, write_image, write_json, write_text


def _listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize("mode", ["w", "wb"])
def test_exception_inside_atomic_open_keeps_previous_file(tmp_path, mode):
    target = tmp_path / "out.dat"
    target.write_bytes(b"previous contents\n")
    with pytest.raises(RuntimeError, match="crash"):
        with atomic_open(target, mode) as fh:
            fh.write("partial" if mode == "w" else b"partial")
            raise RuntimeError("crash while writing")
    assert target.read_bytes() == b"previous contents\n"
    assert _listing(tmp_path) == ["out.dat"]  # no temporary file left behind


def test_keyboard_interrupt_inside_atomic_open_keeps_previous_file(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("{}")
    with pytest.raises(KeyboardInterrupt):
        with atomic_open(target) as fh:
            fh.write("{")
            raise KeyboardInterrupt
    assert target.read_text() == "{}" and _listing(tmp_path) == ["out.json"]


def test_failed_json_serialisation_keeps_previous_file(tmp_path):
    target = tmp_path / "r.json"
    write_json(target, {"a": 1})
    with pytest.raises(TypeError):
        write_json(target, {"a": object()})
    assert json.loads(target.read_text()) == {"a": 1}
    assert _listing(tmp_path) == ["r.json"]


def test_successful_write_replaces_and_creates_folders(tmp_path):
    target = tmp_path / "deep" / "er" / "x.txt"
    write_text(target, "one")
    write_text(target, "two")
    assert target.read_text() == "two" and _listing(target.parent) == ["x.txt"]


def test_write_json_handles_numpy_and_paths(tmp_path):
    write_json(tmp_path / "a.json", {"i": np.int64(3), "f": np.float32(0.5), "a": np.arange(3),
                                     "p": Path("x/y")})  # fmt: skip
    assert json.loads((tmp_path / "a.json").read_text()) == {
        "i": 3,
        "f": 0.5,
        "a": [0, 1, 2],
        "p": "x/y",
    }


def test_atomic_open_is_write_only(tmp_path):
    with pytest.raises(ValueError):
        with atomic_open(tmp_path / "x", "r"):
            pass


def test_atomic_open_into_unwritable_place(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(BerensonError, match="file"):
        with atomic_open(blocker / "sub" / "x.txt") as fh:
            fh.write("never")


def test_image_round_trip(tmp_path):
    img = (np.arange(240 * 320) % 256).astype(np.uint8).reshape(240, 320)
    write_image(tmp_path / "a.png", img)
    np.testing.assert_array_equal(read_image(tmp_path / "a.png"), img)
    assert is_image_path("A.PNG") and not is_image_path("a.csv")


@pytest.fixture
def png(tmp_path) -> Path:
    p = tmp_path / "ok.png"
    cv2.imwrite(str(p), np.random.default_rng(0).integers(0, 256, (60, 80), dtype=np.uint8))
    return p


@pytest.mark.parametrize(
    "case,message",
    [("missing", "no such file"), ("directory", "folder"), ("empty", "empty"),
     ("text", "not an image"), ("truncated_png", "truncated"), ("truncated_jpg", "truncated"),
     ("garbage_png", "truncated or corrupt")],
)  # fmt: skip
def test_read_image_errors(tmp_path, png, case, message):
    p = tmp_path / f"{case}.png"
    if case == "directory":
        p.mkdir()
    elif case == "empty":
        p.write_bytes(b"")
    elif case == "text":
        p.write_text("hello\n")
    elif case == "truncated_png":
        p.write_bytes(png.read_bytes()[: png.stat().st_size // 2])
    elif case == "truncated_jpg":
        ok, buf = cv2.imencode(".jpg", cv2.imread(str(png)))
        p.write_bytes(buf.tobytes()[: len(buf) // 2])
    elif case == "garbage_png":
        p.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 100)
    with pytest.raises(BerensonError, match=message) as ei:
        read_image(p)
    assert ei.value.path == p and p.name in str(ei.value)


def test_read_image_etc_hostname():
    host = Path("/etc/hostname")
    if not host.is_file() or host.stat().st_size == 0:
        pytest.skip("/etc/hostname missing or empty here")
    with pytest.raises(BerensonError, match="not an image"):
        read_image(host)


@pytest.mark.parametrize(
    "content, message",
    [(b"", "empty CSV file (expected a header a,b)"), (b"a\n1\n", "missing column(s) b"),
     (b"a,b,a\n1,2,3\n", "duplicate column"), (b"a,b\n1,2,3\n", "line 2: more fields"),
     (b"a,b\n1\n", "line 2: fewer fields"), (b"a,b\n,\n", "no rows"),
     (b"a,b\n\xff\xfe,1\n", "bad encoding")],
)  # fmt: skip
def test_read_csv_rows_errors_name_the_file(tmp_path, content: bytes, message: str) -> None:
    from berenson.io import read_csv_rows

    p = tmp_path / "t.csv"
    p.write_bytes(content)
    with pytest.raises(BerensonError, match=re.escape(message)) as e:
        read_csv_rows(p, ("a", "b"))
    assert "t.csv" in str(e.value) and "\n" not in str(e.value)


def test_read_csv_rows_lines_values_and_options(tmp_path) -> None:
    from berenson.io import read_csv_rows

    p = tmp_path / "t.csv"
    p.write_text(" A , B ,c\n 1 , x ,\n\n,,\n2,y,z\n", encoding="utf-8")
    header, rows = read_csv_rows(p, ("a", "b"), lower=True)
    assert header == ["a", "b", "c"]
    assert rows == [(2, {"a": "1", "b": "x", "c": ""}), (5, {"a": "2", "b": "y", "c": "z"})]
    (tmp_path / "h.csv").write_text("a,b\n", encoding="utf-8")
    assert read_csv_rows(tmp_path / "h.csv", ("a", "b"), allow_no_rows=True) == (["a", "b"], [])
    with pytest.raises(BerensonError, match="folder"):
        read_csv_rows(tmp_path, ("a",))


def _png_with_profile(img: np.ndarray) -> bytes:
    """A PNG of ``img`` with a (malformed) iCCP chunk after IHDR, as scikit-image's page.png."""
    import zlib

    ok, buf = cv2.imencode(".png", img)
    assert ok
    raw = buf.tobytes()
    data = b"ICC Profile\x00\x00" + zlib.compress(b"\x00" * 128)
    chunk = len(data).to_bytes(4, "big") + b"iCCP" + data
    chunk += zlib.crc32(b"iCCP" + data).to_bytes(4, "big")
    ihdr_end = 8 + 12 + int.from_bytes(raw[8:12], "big")
    return raw[:ihdr_end] + chunk + raw[ihdr_end:]


def test_read_image_drops_png_colour_profile(tmp_path) -> None:
    from berenson.io import _without_icc_profile

    img = (np.arange(48 * 64, dtype=np.uint32).reshape(48, 64) % 251).astype(np.uint8)
    raw = _png_with_profile(img)
    stripped = _without_icc_profile(raw)
    assert b"iCCP" in raw and b"iCCP" not in stripped
    path = tmp_path / "profiled.png"
    path.write_bytes(raw)
    assert np.array_equal(read_image(path), img)
    assert _without_icc_profile(b"\xff\xd8 not a png iCCP") == b"\xff\xd8 not a png iCCP"
    cut = tmp_path / "cut.png"
    cut.write_bytes(raw[: len(raw) // 2])  # still refused as truncated
    with pytest.raises(BerensonError, match="truncated"):
        read_image(cut)
