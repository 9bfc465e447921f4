"""Safe file input and output: the one output policy, input limits, atomic writes.

Output policy (docs/reliability.md): every output path is checked before any work
(:func:`check_output_file`, :func:`check_output_dir`); a symlink is written through (its
target is replaced atomically, the link stays); FIFOs, devices and sockets are refused; an
output that is also an input is refused; files are written to a temporary file beside the
target and renamed over it, and temporary files left by a killed run are removed by the next
write beside them. ``-`` as a JSON path means standard output.

Input limits: :func:`check_input_file` refuses FIFOs, devices and files past
``BERENSON_MAX_FILE_MB`` (default 512) before reading; :func:`read_image` checks the pixel
count in the header against ``BERENSON_MAX_IMAGE_PIXELS`` (default 50 million) before
decoding.
"""

from __future__ import annotations

import contextlib
import contextvars
import csv
import json
import math
import os
import stat
import struct
import sys
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from berenson.errors import BerensonError

_IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".webp"}

DEFAULT_MAX_FILE_MB = 512
DEFAULT_MAX_IMAGE_PIXELS = 50_000_000
DEFAULT_MAX_CSV_ROWS = 200_000
# OpenCV's own decoder limit, for formats whose header is not checked here (TIFF).
os.environ.setdefault("OPENCV_IO_MAX_IMAGE_PIXELS", str(DEFAULT_MAX_IMAGE_PIXELS))

#: Where ``write_json("-")`` writes: the CLI points it at the real standard output while it
#: sends its human-readable messages to standard error.
json_stdout: contextvars.ContextVar[IO[str] | None] = contextvars.ContextVar(
    "json_stdout", default=None
)


def _env_limit(name: str, default: float) -> float:
    text = os.environ.get(name)
    if not text:
        return default
    try:
        value = float(text)
    except ValueError:
        raise BerensonError(f"not a number: {text!r}", path=name) from None
    if not math.isfinite(value) or value <= 0:
        raise BerensonError(f"must be a positive number, got {text!r}", path=name)
    return value


def max_file_bytes() -> int:
    """The largest input file read (``BERENSON_MAX_FILE_MB``, default 512 MB)."""
    return int(_env_limit("BERENSON_MAX_FILE_MB", DEFAULT_MAX_FILE_MB) * 1024 * 1024)


def max_csv_rows() -> int:
    """The most rows read from a CSV (``BERENSON_MAX_CSV_ROWS``, default 200 000)."""
    return int(_env_limit("BERENSON_MAX_CSV_ROWS", DEFAULT_MAX_CSV_ROWS))


def max_image_pixels() -> int:
    """The largest image decoded (``BERENSON_MAX_IMAGE_PIXELS``, default 50 million)."""
    return int(_env_limit("BERENSON_MAX_IMAGE_PIXELS", DEFAULT_MAX_IMAGE_PIXELS))


def check_input_file(
    path: str | os.PathLike[str], *, what: str = "file", max_bytes: int | None = None
) -> Path:
    """``path`` as a readable regular file within the size limit, checked before reading.

    Raises
    ------
    BerensonError
        If it is missing, a folder, a FIFO, device or socket (reading one could hang or never
        end), or larger than ``max_bytes`` (default :func:`max_file_bytes`).
    """
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise BerensonError("no such file", path=p) from None
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None
    if stat.S_ISDIR(st.st_mode):
        raise BerensonError(f"is a folder, not a {what}", path=p)
    if not stat.S_ISREG(st.st_mode):
        raise BerensonError(
            f"is not a regular file (a FIFO, device or socket); refusing to read it as a {what}",
            path=p,
        )
    limit = max_file_bytes() if max_bytes is None else max_bytes
    if st.st_size > limit:
        raise BerensonError(
            f"{what} of {_size(st.st_size)} is larger than the limit of {_size(limit)} "
            f"(raise it with BERENSON_MAX_FILE_MB)",
            path=p,
        )
    return p


def _size(n: int) -> str:
    return f"{n / 2**20:.1f} MB" if n >= 2**20 else f"{n:,} bytes"


def read_bytes_checked(path: str | os.PathLike[str], *, what: str = "file") -> bytes:
    """The bytes of a regular file within the size limit (see :func:`check_input_file`)."""
    p = check_input_file(path, what=what)
    try:
        return p.read_bytes()
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None


# -- the output policy -------------------------------------------------------------------


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def check_output_file(
    path: str | os.PathLike[str] | None,
    option: str,
    *,
    inputs: Iterable[str | os.PathLike[str] | None] = (),
    allow_stdout: bool = False,
) -> Path | None:
    """Check an output file before any work; returns the path (None for none or ``-``).

    The folder it goes in must exist and be writable; an existing path must be a regular
    file (a symlink is followed: its target is what gets replaced); it must not be one of
    ``inputs``.

    Raises
    ------
    BerensonError
        Naming the option and the path, for each of the cases above.
    """
    if path is None or str(path) == "":
        return None
    if str(path) == "-":
        if allow_stdout:
            return None
        raise BerensonError("'-' (standard output) is not possible here; give a file", path=option)
    p = Path(path)
    real = Path(os.path.realpath(p))
    if real.exists():
        if real.is_dir():
            raise BerensonError(f"{option} must be a file path, not a folder", path=p)
        if not real.is_file():
            raise BerensonError(
                f"{option}: not a regular file (a FIFO, device or socket); refusing to write to it",
                path=p,
            )
    parent = real.parent
    if not parent.exists():
        raise BerensonError(f"{option}: folder {parent} does not exist (create it first)", path=p)
    if not parent.is_dir():
        raise BerensonError(f"{option}: {parent} is not a folder", path=p)
    if not os.access(parent, os.W_OK | os.X_OK):
        raise BerensonError(
            f"{option}: cannot write in folder {parent} (permission denied)", path=p
        )
    for src in inputs:
        if src is not None and str(src) not in ("", "-") and Path(src).exists():
            if _same_file(Path(src), real):
                raise BerensonError(
                    f"{option} is also an input ({src}); refusing to overwrite it", path=p
                )
    return p


def check_distinct_outputs(outputs: Sequence[tuple[str | os.PathLike[str] | None, str]]) -> None:
    """Refuse two options naming the same output file."""
    seen: dict[str, str] = {}
    for path, option in outputs:
        if path is None or str(path) in ("", "-"):
            continue
        key = os.path.realpath(path)
        if key in seen:
            raise BerensonError(f"{option} and {seen[key]} name the same file", path=path)
        seen[key] = option


def check_output_dir(
    path: str | os.PathLike[str], option: str, *, force: bool, command: str,
    resume_marker: tuple[str, ...] = (),
) -> Path:  # fmt: skip
    """Check an output folder before any work (it is created, with its parents, by the
    first file written in it); returns it.

    An existing folder must be empty, or ``force`` given (then the command replaces only its
    own files; other files stay), or hold a file matching one of the ``resume_marker``
    patterns (an earlier run of the same command, which it resumes). Temporary files left there by a killed run are removed.

    Raises
    ------
    BerensonError
        If the path is a file or special file, a non-empty folder without ``force``, or
        cannot be created or written.
    """
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise BerensonError(f"{option}: exists and is not a folder", path=out)
    if out.is_dir():
        remove_stale_temp_files(out)
        busy = any(True for _ in out.iterdir())
        resumable = any(f.is_file() for pat in resume_marker for f in out.glob(pat))
        if busy and not force and not resumable:
            raise BerensonError(
                f"{option}: folder is not empty; use --force to replace {command}'s files in it "
                f"(other files are left alone)",
                path=out,
            )
        writable = out
    else:
        writable = Path(os.path.abspath(out)).parent
        while not writable.exists():
            writable = writable.parent
        if not writable.is_dir():
            raise BerensonError(f"{option}: {writable} is not a folder", path=out)
    if not os.access(writable, os.W_OK | os.X_OK):
        raise BerensonError(f"{option}: cannot write in {writable} (permission denied)", path=out)
    return out


def _temp_prefix(name: str) -> str:
    return f".{name}.{os.getpid()}."


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def remove_stale_temp_files(folder: Path, name: str | None = None) -> int:
    """Remove the temporary files of killed writers in ``folder`` (of ``name`` if given)."""
    pattern = f".{name}.*.tmp" if name else ".*.tmp"
    removed = 0
    try:
        candidates = list(folder.glob(pattern))
    except OSError:
        return 0
    for tmp in candidates:
        parts = tmp.name[1:].rsplit(".", 3)  # NAME, PID, RANDOM, "tmp"
        if len(parts) != 4 or not parts[1].isdigit():
            continue
        if name is not None and parts[0] != name:
            continue
        if not _pid_alive(int(parts[1])):
            with contextlib.suppress(OSError):
                tmp.unlink()
                removed += 1
    return removed


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on success rename it over ``path``.

    A crash (or exception) while writing leaves any previous file at ``path`` intact.
    """
    if mode not in ("w", "wb"):
        raise ValueError("atomic_open writes only: mode 'w' or 'wb'")
    given = Path(path)
    target = Path(os.path.realpath(given)) if given.is_symlink() else given  # write through
    if target.exists() and not target.is_file():
        kind = "a folder" if target.is_dir() else "not a regular file (a FIFO, device or socket)"
        raise BerensonError(f"is {kind}; refusing to replace it", path=given)
    parent = target.parent if str(target.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BerensonError(f"cannot create folder ({exc.strerror})", path=parent) from None
    remove_stale_temp_files(parent, target.name)
    try:
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target.name), suffix=".tmp", dir=parent)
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
    """Write ``data`` as indented JSON, atomically (``-``: standard output).

    NaN and infinity (not JSON) are written as ``null``.
    """
    data = _finite_or_none(data)
    if str(path) == "-":
        out = json_stdout.get() or sys.stdout
        json.dump(data, out, indent=2, default=_json_default, allow_nan=False)
        out.write("\n")
        out.flush()
        return
    with atomic_open(path, "w") as fh:
        json.dump(data, fh, indent=2, sort_keys=False, default=_json_default, allow_nan=False)
        fh.write("\n")


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write a text file atomically."""
    with atomic_open(path, "w") as fh:
        fh.write(text)


def _finite_or_none(obj: Any) -> Any:
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite_or_none(v) for v in obj]
    if isinstance(obj, np.ndarray) and obj.dtype.kind == "f":
        return _finite_or_none(obj.tolist())
    return obj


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
    p = check_input_file(path, what="CSV file")
    shape = expected or ",".join(required)
    limit = max_csv_rows()
    rows: list[tuple[int, dict[str, str]]] = []
    try:
        with open(p, newline="", encoding="utf-8-sig") as fh:  # read row by row
            reader = csv.DictReader(fh)
            try:
                names = reader.fieldnames
            except csv.Error as exc:
                raise BerensonError(f"malformed CSV ({exc})", path=p) from None
            if not names or not any(h.strip() for h in names):
                raise BerensonError(f"empty CSV file (expected a header {shape})", path=p)
            header = [h.strip().lower() if lower else h.strip() for h in names]
            missing = [c for c in required if c not in header]
            if missing:
                raise BerensonError(
                    f"malformed CSV header: missing column(s) {', '.join(missing)} "
                    f"(expected {shape})",
                    path=p,
                )
            if len(set(header)) != len(header):
                raise BerensonError("malformed CSV header: duplicate column names", path=p)
            reader.fieldnames = header
            for rec in reader:
                i = reader.line_num  # the file's line (blank lines are not rows but are lines)
                if None in rec:
                    raise BerensonError(f"line {i}: more fields than header columns", path=p)
                if all(not (v or "").strip() for v in rec.values()):
                    continue
                if any(rec[c] is None for c in required):
                    raise BerensonError(f"line {i}: fewer fields than header columns", path=p)
                if len(rows) >= limit:
                    raise BerensonError(
                        f"more than {limit:,} rows (raise the limit with BERENSON_MAX_CSV_ROWS)",
                        path=p,
                    )
                rows.append((i, {k: (v or "").strip() for k, v in rec.items()}))
    except UnicodeDecodeError:
        raise BerensonError("not a text CSV file (bad encoding)", path=p) from None
    except csv.Error as exc:
        raise BerensonError(f"malformed CSV ({exc})", path=p) from None
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None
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
    raw = read_bytes_checked(p, what="image")
    if not raw:
        raise BerensonError("empty file, not an image", path=p)
    size = image_header_size(raw)
    if size is not None:
        _check_pixels(size, p)
    buf = np.frombuffer(_without_icc_profile(raw), dtype=np.uint8)
    flag = cv2.IMREAD_GRAYSCALE if gray else cv2.IMREAD_COLOR
    img = cv2.imdecode(buf, flag)
    if img is None or img.size == 0:
        kind = "truncated or corrupt image" if _looks_like_image(raw) else "not an image"
        raise BerensonError(kind, path=p)
    if _looks_truncated(raw):
        raise BerensonError("truncated or corrupt image", path=p)
    return img


def check_image_file(path: str | os.PathLike[str]) -> tuple[int, int] | None:
    """Check an image file without decoding it: a regular file within the size limit, not
    empty, and within the pixel limit; returns its (width, height) when the header tells.

    This is the cheap first pass over a long list of images (each is decoded later, one at
    a time); :func:`read_image` repeats these checks.
    """
    p = check_input_file(path, what="image")
    try:
        with open(p, "rb") as fh:
            head = fh.read(65536)
    except OSError as exc:
        raise BerensonError(f"cannot read ({exc.strerror})", path=p) from None
    if not head:
        raise BerensonError("empty file, not an image", path=p)
    size = image_header_size(head)
    if size is not None:
        _check_pixels(size, p)
    return size


def _check_pixels(size: tuple[int, int], p: Path) -> None:
    w, h = size
    limit = max_image_pixels()
    if w * h > limit:
        raise BerensonError(
            f"image of {w}x{h} pixels is larger than the limit of {limit:,} pixels "
            f"(raise it with BERENSON_MAX_IMAGE_PIXELS)",
            path=p,
        )


def image_header_size(raw: bytes) -> tuple[int, int] | None:
    """(width, height) read from a PNG, JPEG, BMP, PNM or WebP header; None if not found."""
    try:
        if raw.startswith(b"\x89PNG\r\n\x1a\n") and raw[12:16] == b"IHDR":
            return struct.unpack(">II", raw[16:24])
        if raw.startswith(b"BM") and len(raw) >= 26:
            w, h = struct.unpack("<ii", raw[18:26])
            return abs(w), abs(h)
        if raw[:2] in (b"P1", b"P2", b"P3", b"P4", b"P5", b"P6"):
            fields: list[int] = []
            for line in raw[2:4096].split(b"\n"):
                line = line.split(b"#")[0]
                fields += [int(t) for t in line.split()]
                if len(fields) >= 2:
                    return fields[0], fields[1]
            return None
        if raw.startswith(b"RIFF") and raw[8:12] == b"WEBP":
            kind = raw[12:16]
            if kind == b"VP8X":
                w = int.from_bytes(raw[24:27], "little") + 1
                h = int.from_bytes(raw[27:30], "little") + 1
                return w, h
            if kind == b"VP8L":
                b = int.from_bytes(raw[21:25], "little")
                return (b & 0x3FFF) + 1, ((b >> 14) & 0x3FFF) + 1
            if kind == b"VP8 ":
                w, h = struct.unpack("<HH", raw[26:30])
                return w & 0x3FFF, h & 0x3FFF
            return None
        if raw.startswith(b"\xff\xd8"):
            pos = 2
            while pos + 9 < len(raw):
                if raw[pos] != 0xFF:
                    return None
                marker = raw[pos + 1]
                if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
                    pos += 2
                    continue
                n = int.from_bytes(raw[pos + 2 : pos + 4], "big")
                if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
                    h, w = struct.unpack(">HH", raw[pos + 5 : pos + 9])
                    return w, h
                pos += 2 + n
            return None
    except (struct.error, ValueError):
        return None
    return None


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
