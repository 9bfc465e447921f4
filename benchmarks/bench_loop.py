"""Run the closed-loop benchmark (real-time factor) and print its figures as JSON.

Usage: ``python benchmarks/bench_loop.py [--quick]`` (also part of ``berenson bench``).
"""

from __future__ import annotations

import json
import sys

from berenson.bench.loop import bench_loop


def main(argv: list[str] | None = None) -> int:
    """Print the figures of the ``loop`` benchmark."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(bench_loop("--quick" in args), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
