"""The safe ``.npz`` archive that brain and fer files share: written atomically with a JSON
metadata array, read back without pickle after its headers are checked against size limits.

``kind`` names the file in messages ("brain", "fer"): ``read_archive(p, kind="fer")`` says
"not a fer file", "corrupt fer metadata", ...
"""

from __future__ import annotations

import io
import json
import zipfile
import zlib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from berenson.errors import BerensonError
from berenson.io import atomic_open


def write_archive(
    path: str | Path, meta: Mapping[str, Any], arrays: Mapping[str, np.ndarray]
) -> None:
    """Write ``arrays`` and ``meta`` (as the ``meta_json`` array) to ``path``, atomically."""
    data = {"meta_json": np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8)}
    data.update(arrays)
    with atomic_open(path, "wb") as fh:
        np.savez_compressed(fh, **data)


def read_archive(p: Path, *, kind: str) -> tuple[Any, dict[str, np.ndarray]]:
    """The decoded metadata (any JSON value: the caller checks its shape) and the arrays of an
    archive written by :func:`write_archive`; one-line BerensonError on any problem."""
    from berenson.io import read_bytes_checked

    what = f"{kind} file"
    raw = read_bytes_checked(p, what=what)
    check_archive(raw, p, what=what)
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except ValueError as exc:
        if "pickle" in str(exc).lower():
            raise BerensonError("carries pickled objects; refusing to load it", path=p) from None
        raise BerensonError(f"not a {what} ({exc})", path=p) from None
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError) as exc:
        raise BerensonError(f"truncated or not a {what} ({exc})", path=p) from None
    if "meta_json" not in arrays:
        raise BerensonError(f"not a {what} (no metadata)", path=p)
    try:
        meta = json.loads(arrays["meta_json"].tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise BerensonError(f"corrupt {kind} metadata", path=p) from None
    return meta, arrays


def check_numeric(arrays: Mapping[str, np.ndarray], keys: Iterable[str]) -> None:
    """ValueError unless every one of ``keys`` is present, numeric and finite."""
    for k in keys:
        if k not in arrays:
            raise ValueError(f"missing array {k}")
        a = arrays[k]
        if a.dtype.kind not in "fiu":
            raise ValueError(f"{k} is not numeric ({a.dtype})")
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            raise ValueError(f"{k} holds NaN or infinite values")


#: Limits on a brain file, checked on the archive's headers before any array is allocated.
MAX_BRAIN_ARRAYS = 16
MAX_BRAIN_ARRAY_BYTES = 256 * 1024 * 1024


def check_archive(raw: bytes, p: Path, *, what: str = "brain file") -> None:
    """Refuse what is not a small ``.npz`` of plain numeric arrays, from its headers only
    (brain and fer files: ``what`` names the kind in the messages)."""
    if raw.startswith(b"\x93NUMPY"):
        raise BerensonError(f"a single .npy array, not a {what} (.npz archive)", path=p)
    if raw[:1] == b"\x80" and raw[1:2] in (b"\x02", b"\x03", b"\x04", b"\x05"):
        raise BerensonError(f"a pickle, not a {what}; refusing to load it", path=p)
    if not raw.startswith(b"PK"):
        raise BerensonError(f"not a {what} (not an .npz archive)", path=p)
    try:
        with zipfile.ZipFile(io.BytesIO(raw)) as zf:
            members = zf.infolist()
            if len(members) > MAX_BRAIN_ARRAYS:
                raise BerensonError(
                    f"{len(members)} arrays, more than a {what}'s {MAX_BRAIN_ARRAYS}", path=p
                )
            for m in members:
                if m.file_size > MAX_BRAIN_ARRAY_BYTES:
                    raise BerensonError(
                        f"array {m.filename} of {m.file_size / 2**20:.0f} MB is larger than the "
                        f"limit of {MAX_BRAIN_ARRAY_BYTES / 2**20:.0f} MB",
                        path=p,
                    )
                with zf.open(m) as fh:
                    version = np.lib.format.read_magic(fh)
                    read_header = (
                        np.lib.format.read_array_header_1_0
                        if version == (1, 0)
                        else np.lib.format.read_array_header_2_0
                    )
                    shape, _, dtype = read_header(fh)
                if dtype.hasobject:
                    raise BerensonError("carries pickled objects; refusing to load it", path=p)
                if int(np.prod(shape, dtype=np.float64)) * dtype.itemsize > MAX_BRAIN_ARRAY_BYTES:
                    raise BerensonError(
                        f"array {m.filename} of shape {shape} is larger than the limit", path=p
                    )
    except BerensonError:
        raise
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError) as exc:
        raise BerensonError(f"truncated or not a {what} ({exc})", path=p) from None
