"""Run the scene-builder benchmark (images built per second) and print its figures as JSON.

Usage: ``python benchmarks/bench_scenes.py [--quick]`` (also part of ``berenson bench`` once
``berenson.bench.scenes`` is listed in ``berenson.bench.AREAS``).
"""

from __future__ import annotations

import json
import sys

from berenson.bench.scenes import bench_scenes


def main(argv: list[str] | None = None) -> int:
    """Print the figures of the ``scenes`` benchmark."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(bench_scenes("--quick" in args), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
