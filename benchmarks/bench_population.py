"""Run the population benchmark (the seeds' protocol size; Dask 1 vs 2 workers) as JSON.

Usage: ``python benchmarks/bench_population.py [--quick]`` (also part of ``berenson bench``).
"""

from __future__ import annotations

import json
import sys

from berenson.bench.population import bench_population


def main(argv: list[str] | None = None) -> int:
    """Print the figures of the ``population`` benchmark."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(bench_population("--quick" in args), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
