"""``berenson bench``: time the hot loops (vision, learning, world, closed loop)."""

from __future__ import annotations

import argparse
import os

HELP = "time the per-frame loop, SAW learning, the world and the closed loop"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", metavar="PATH", help="write the figures as JSON")
    p.add_argument("--only", metavar="NAME", action="append", help="run only these benchmarks")
    p.add_argument("--quick", action="store_true", help="shorter runs (for tests)")
    p.add_argument("--list", action="store_true", help="list the benchmarks and exit")


def _load() -> list[float] | None:
    """1, 5 and 15 minute load averages (timings on a shared machine mean little without)."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def run(args: argparse.Namespace) -> int:
    import platform

    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from berenson.bench import all_benchmarks
    from berenson.commands._common import check_outputs
    from berenson.errors import BerensonError
    from berenson.io import write_json

    check_outputs([(args.json, "--json")])
    benches = all_benchmarks()
    if args.list:
        for name in benches:
            print(name)
        return 0
    names = args.only or list(benches)
    unknown = [n for n in names if n not in benches]
    if unknown:
        raise BerensonError(f"unknown benchmark(s) {', '.join(unknown)}; see --list")
    console = Console(stderr=True)
    results: dict[str, object] = {
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "load_average_start": _load()},
    }  # fmt: skip
    flat: dict[str, object] = {}
    for name in names:
        with console.status(f"bench {name}"):
            figures = benches[name](args.quick)
        results[name] = figures
        flat.update(figures)
    results["machine"]["load_average_end"] = _load()  # type: ignore[index]
    results.update(flat)  # top-level keys such as frames_per_s for machines
    table = Table(title="berenson bench")
    table.add_column("benchmark")
    table.add_column("figure")
    table.add_column("value", justify="right")
    for name in names:
        for key, val in results[name].items():  # type: ignore[union-attr]
            text = f"{val:,.1f}" if isinstance(val, float) else str(val)
            table.add_row(name, key, escape(text))  # "berenson[artlib]" is not markup
    Console().print(table)
    if args.json:
        write_json(args.json, results)
    return 0
