"""Run the world benchmark (camera frames/s, world steps/s) and print its figures as JSON.

Usage: ``python benchmarks/bench_world.py [--quick]`` (also part of ``berenson bench``).
"""

from __future__ import annotations

import json
import sys

from berenson.bench.world import bench_world


def main(argv: list[str] | None = None) -> int:
    """Print the figures of the ``world`` benchmark."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(bench_world("--quick" in args), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
