"""Helpers for the hostile-input catalogue (tests/reliability): run a command, check that it
refused with exit 2 and one line naming the file, and that no file changed."""

from __future__ import annotations

import os
import resource
import stat
import subprocess
import sys
import zlib
from collections.abc import Sequence
from pathlib import Path

import pytest

from berenson.cli import main


def snapshot(root: Path) -> dict[str, bytes | str]:
    """Every entry under ``root``: regular files by content, other entries by their kind."""
    out: dict[str, bytes | str] = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            key = str(p.relative_to(root))
            if stat.S_ISLNK(st.st_mode):
                out[key] = "link -> " + os.readlink(p)
            elif stat.S_ISREG(st.st_mode):
                out[key] = p.read_bytes()
            elif stat.S_ISDIR(st.st_mode):
                out[key] = "folder"
            else:
                out[key] = f"special {stat.S_IFMT(st.st_mode)}"
    return out


def run(argv: Sequence[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """``berenson ARGV`` in this process: (exit status, stdout, stderr); argparse exits too."""
    try:
        rc = main(list(argv))
    except SystemExit as exc:  # argparse's own errors
        rc = int(exc.code or 0)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def assert_refused(rc: int, err: str, *names: object) -> str:
    """Exit 2, one line on stderr without a traceback, naming each of ``names``."""
    lines = [line for line in err.strip().splitlines() if line.strip()]
    assert rc == 2, err
    assert "Traceback" not in err, err
    # argparse prints its usage before its one-line error: the error is the last line.
    line = lines[-1]
    assert line.startswith("berenson"), err
    if not err.lstrip().startswith("usage:"):
        assert len(lines) == 1, err
    for name in names:
        assert str(name) in line, (name, line)
    return line


def refused_without_changes(
    argv: Sequence[str], capsys: pytest.CaptureFixture[str], root: Path, *names: object
) -> str:
    """Run ``argv``; it must be refused (see :func:`assert_refused`) and leave ``root`` as it was."""
    before = snapshot(root)
    rc, _, err = run(argv, capsys)
    line = assert_refused(rc, err, *names)
    assert snapshot(root) == before, "a pre-existing file changed"
    return line


MEMORY_LIMIT_BYTES = 1 << 30


def run_limited(
    argv: Sequence[str], cwd: Path, *, timeout_s: float = 120, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """``python -m berenson ARGV`` in a child limited to 1 GB of address space (so a case that
    would allocate gigabytes fails inside the child, not the test machine)."""

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_BYTES, MEMORY_LIMIT_BYTES))

    full_env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                "MKL_NUM_THREADS": "1", **(env or {})}  # fmt: skip
    return subprocess.run(
        [sys.executable, "-m", "berenson", *argv],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout_s,
        preexec_fn=limit,
        env=full_env,
        check=False,
    )


def png_header(width: int, height: int) -> bytes:
    """A PNG whose header claims ``width`` x ``height`` (a few hundred bytes of data)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return len(data).to_bytes(4, "big") + body + zlib.crc32(body).to_bytes(4, "big")

    ihdr = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes([8, 0, 0, 0, 0])
    idat = zlib.compress(b"\x00" * 4096)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")
