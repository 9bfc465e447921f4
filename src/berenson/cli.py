"""The ``berenson`` command line.

Each sub-command lives in ``berenson.commands.<name>`` and defines ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. Heavy imports happen inside ``run``.
User mistakes raise :class:`berenson.errors.BerensonError`; they are printed as one line
(``berenson: error: FILE: problem``) with exit status 2 and no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except BerensonError as exc:
        print(f"berenson: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("berenson: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
