"""The benchmark suite: run registered benchmarks and print their figures as JSON.

Usage: ``python benchmarks/run.py [NAME ...] [--quick]``; with no NAME every benchmark runs
(vision, world, loop, population, scenes). ``berenson bench`` runs the same functions and
also prints a table.
"""

from __future__ import annotations

import json
import sys

from berenson.bench import all_benchmarks


def main(argv: list[str] | None = None) -> int:
    """Run the named benchmarks (all by default) and print ``{name: figures}`` as JSON."""
    args = sys.argv[1:] if argv is None else argv
    quick = "--quick" in args
    benches = all_benchmarks()
    names = [a for a in args if not a.startswith("--")] or list(benches)
    unknown = [n for n in names if n not in benches]
    if unknown:
        print(
            f"unknown benchmark(s): {', '.join(unknown)}; known: {', '.join(benches)}",
            file=sys.stderr,
        )
        return 2
    print(json.dumps({n: benches[n](quick) for n in names}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
