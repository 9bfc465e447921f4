"""Safe file input and output: atomic writes, image and CSV reading with one-line errors."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from berenson.errors import BerensonError

_IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".webp"}


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on success rename it over ``path``.

    A crash (or exception) while writing leaves any previous file at ``path`` intact.
    """
    if mode not in ("w", "wb"):
        raise ValueError("atomic_open writes only: mode 'w' or 'wb'")
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BerensonError(f"cannot create folder ({exc.strerror})", path=parent) from None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise BerensonError(f"cannot write here ({exc.strerror})", path=target) from None
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented JSON, atomically."""
    with atomic_open(path, "w") as fh:
        json.dump(data, fh, indent=2, sort_keys=False, default=_json_default)
        fh.write("\n")


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write a text file atomically."""
    with atomic_open(path, "w") as fh:
        fh.write(text)


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def read_csv_rows(
    path: str | os.PathLike[str],
    required: Sequence[str],
    *,
    expected: str | None = None,
    lower: bool = False,
    allow_no_rows: bool = False,
) -> tuple[list[str], list[tuple[int, dict[str, str]]]]:
    """The header and the rows of a UTF-8 CSV that must hold the ``required`` columns.

    Rows come as ``(line, {column: stripped value})``; blank rows are skipped; with ``lower``
    the column names are lower-cased. ``expected`` describes the header in messages (default:
    the required columns).

    Raises
    ------
    BerensonError
        Naming the file (and the line): missing, a folder, not UTF-8 text, unreadable, empty,
        malformed, a missing or duplicate column, a row with more fields than the header or
        without a required one, and no rows at all (unless ``allow_no_rows``).
    """
    p = Path(path)
    if not p.exists():
        raise BerensonError("no such file", path=p)
    if p.is_dir():
        raise BerensonError("is a folder, not a CSV file", path=p)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise BerensonError("not a text CSV file (bad encoding)", path=p) from None
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None
    shape = expected or ",".join(required)
    if not text.strip():
        raise BerensonError(f"empty CSV file (expected a header {shape})", path=p)
    try:
        reader = csv.DictReader(text.splitlines())
        header = [h.strip().lower() if lower else h.strip() for h in (reader.fieldnames or [])]
    except csv.Error as exc:
        raise BerensonError(f"malformed CSV ({exc})", path=p) from None
    missing = [c for c in required if c not in header]
    if missing:
        raise BerensonError(
            f"malformed CSV header: missing column(s) {', '.join(missing)} (expected {shape})",
            path=p,
        )
    if len(set(header)) != len(header):
        raise BerensonError("malformed CSV header: duplicate column names", path=p)
    reader.fieldnames = header
    rows: list[tuple[int, dict[str, str]]] = []
    try:
        for rec in reader:
            i = reader.line_num  # the file's line (blank lines are not rows but are lines)
            if None in rec:
                raise BerensonError(f"line {i}: more fields than header columns", path=p)
            if all(not (v or "").strip() for v in rec.values()):
                continue
            if any(rec[c] is None for c in required):
                raise BerensonError(f"line {i}: fewer fields than header columns", path=p)
            rows.append((i, {k: (v or "").strip() for k, v in rec.items()}))
    except csv.Error as exc:
        raise BerensonError(f"malformed CSV ({exc})", path=p) from None
    if not rows and not allow_no_rows:
        raise BerensonError("CSV has a header but no rows", path=p)
    return header, rows


def read_image(path: str | os.PathLike[str], *, gray: bool = True) -> np.ndarray:
    """Read an image file as uint8 (grayscale by default), with a clear error if it is not one.

    Raises
    ------
    BerensonError
        If the file is missing, unreadable, empty, truncated or not an image.
    """
    import cv2

    p = Path(path)
    if not p.exists():
        raise BerensonError("no such file", path=p)
    if p.is_dir():
        raise BerensonError("is a folder, not an image", path=p)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None
    if not raw:
        raise BerensonError("empty file, not an image", path=p)
    buf = np.frombuffer(_without_icc_profile(raw), dtype=np.uint8)
    flag = cv2.IMREAD_GRAYSCALE if gray else cv2.IMREAD_COLOR
    img = cv2.imdecode(buf, flag)
    if img is None or img.size == 0:
        kind = "truncated or corrupt image" if _looks_like_image(raw) else "not an image"
        raise BerensonError(kind, path=p)
    if _looks_truncated(raw):
        raise BerensonError("truncated or corrupt image", path=p)
    return img


def _without_icc_profile(raw: bytes) -> bytes:
    """A PNG without its ``iCCP`` chunk (colour profile), other files as they are.

    libpng prints a warning on standard error for a malformed profile (scikit-image's
    page.png has one); the profile does not change the decoded pixels, so it is dropped.
    """
    if not raw.startswith(b"\x89PNG\r\n\x1a\n") or b"iCCP" not in raw[:65536]:
        return raw
    out, pos = [raw[:8]], 8
    while pos + 8 <= len(raw):
        n = int.from_bytes(raw[pos : pos + 4], "big")
        kind = raw[pos + 4 : pos + 8]
        end = pos + 12 + n
        if kind == b"IDAT" or end > len(raw):  # the profile comes before the image data
            out.append(raw[pos:])
            return b"".join(out)
        if kind != b"iCCP":
            out.append(raw[pos:end])
        pos = end
    out.append(raw[pos:])
    return b"".join(out)


def _looks_like_image(raw: bytes) -> bool:
    magic = (b"\x89PNG", b"\xff\xd8", b"BM", b"II*\x00", b"MM\x00*", b"P5", b"P6", b"RIFF")
    return raw.startswith(magic)


def _looks_truncated(raw: bytes) -> bool:
    # OpenCV silently decodes a cut JPEG or PNG (grey fill); the end markers tell.
    if raw.startswith(b"\x89PNG"):
        return b"IEND" not in raw[-32:]
    if raw.startswith(b"\xff\xd8"):
        return not raw.rstrip(b"\x00").endswith(b"\xff\xd9")
    return False


def is_image_path(path: str | os.PathLike[str]) -> bool:
    """True if the file name has a common image suffix."""
    return Path(path).suffix.lower() in _IMAGE_SUFFIXES


def write_image(path: str | os.PathLike[str], image: np.ndarray) -> None:
    """Write an image (PNG by suffix) atomically."""
    import cv2

    p = Path(path)
    ok, buf = cv2.imencode(p.suffix or ".png", image)
    if not ok:
        raise BerensonError("cannot encode image", path=p)
    with atomic_open(p, "wb") as fh:
        fh.write(buf.tobytes())
