"""The ``berenson`` command line.

Each sub-command lives in ``berenson.commands.<name>`` and defines ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. Heavy imports happen inside ``run``.
User mistakes raise :class:`berenson.errors.BerensonError`; they are printed as one line
(``berenson: error: FILE: problem``) with exit status 2 and no traceback.

The library logs through :mod:`logging` and is quiet by default; the command line shows its
``berenson`` log records of level INFO and above on standard error. With ``--json -`` the
JSON alone goes to standard output and the human-readable messages to standard error. A
closed standard output (``berenson ... | head``) stops the printing, not the work.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import os
import sys
from collections.abc import Iterator, Sequence
from typing import IO, Any

from berenson import __version__
from berenson.errors import BerensonError

# Order is the order shown in --help.
COMMANDS = [
    "learn",
    "test",
    "eval",
    "reproduce",
    "scenes",
    "world",
    "demo",
    "kiosk",
    "population",
    "survey",
    "imitation",
    "faces",
    "bench",
]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="berenson",
        description="Berenson, the museum-visitor robot: learn, test, visit, study.",
    )
    parser.add_argument("--version", action="version", version=f"berenson {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        mod = importlib.import_module(f"berenson.commands.{name}")
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


class _PipeSafe:
    """A text stream that drops its output once the reader has gone (broken pipe)."""

    def __init__(self, stream: IO[str]) -> None:
        self._stream = stream
        self.broken = False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._broke()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._broke()

    def _broke(self) -> None:
        self.broken = True
        # Python flushes stdout at exit; point the descriptor at /dev/null so that it can.
        with contextlib.suppress(OSError, ValueError, AttributeError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextlib.contextmanager
def _streams(json_to_stdout: bool) -> Iterator[None]:
    from berenson import io

    real = _PipeSafe(sys.stdout)
    token = io.json_stdout.set(real)
    try:
        target = sys.stderr if json_to_stdout else real
        with contextlib.redirect_stdout(target):  # type: ignore[type-var]
            yield
    finally:
        io.json_stdout.reset(token)
        with contextlib.suppress(Exception):
            real.flush()


def _console_logging() -> logging.Handler:
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("berenson: %(levelname)s: %(message)s"))
    log = logging.getLogger("berenson")
    log.addHandler(handler)
    if log.level == logging.NOTSET:
        log.setLevel(logging.WARNING)
    return handler


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = _console_logging()
    try:
        with _streams(getattr(args, "json", None) == "-"):
            return int(args._run(args) or 0)
    except BerensonError as exc:
        print(f"berenson: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("berenson: interrupted", file=sys.stderr)
        return 130
    finally:
        logging.getLogger("berenson").removeHandler(handler)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
