"""``berenson survey``: placeholder while being built (replaced by the owning work)."""

from __future__ import annotations

import argparse

from berenson.errors import BerensonError

HELP = "(survey: under construction)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    pass


def run(args: argparse.Namespace) -> int:
    raise BerensonError("berenson survey is not built yet")
