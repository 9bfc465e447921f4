"""Memory of the population statistics: one streaming pass against all records in memory.

Usage::

    python benchmarks/population_stats_memory.py --synthetic 1000 10000
    python benchmarks/population_stats_memory.py --folder out/pop1000 --robots 1000 --data dev

``--synthetic N ...``: seeded random records of N robots (106 test images, cap 200, the dev
study's shape) fed to the streaming accumulator from a generator, and the same records
held in a list and analysed in memory (``population.analyse``). ``--folder``: a finished
``berenson population --out`` run made with the default options and ``--seed 0`` (give its
``--robots`` and ``--data``), analysed from its files both ways. Prints the peak of Python
allocations (``tracemalloc``) and the seconds of each way, and checks that they agree.
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
import time
import tracemalloc
from collections.abc import Callable, Iterator
from typing import Any


def _peak(fn: Callable[[], Any]) -> tuple[Any, float, float]:
    tracemalloc.start()
    t0 = time.perf_counter()
    out = fn()
    s = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return out, peak, s


def _synthetic(n: int, n_img: int = 106, cap: int = 200) -> Iterator[dict]:
    import numpy as np

    g = np.random.default_rng(0)
    for k in range(n):
        t1 = np.where(g.random(n_img) < 0.4, -1, g.integers(1, cap + 1, n_img))
        t2 = np.where(g.random(n_img) < 0.3, t1, g.integers(1, cap + 1, n_img))
        yield {"robot": k, "role": ("P1", "P2")[k % 2], "day": 1, "n_t2": 4,
               "iterations_t1": t1.tolist(), "iterations_t2": t2.tolist(),
               "lab_before": float(g.random()), "lab_after": float(g.random()),
               "t2_after": float(g.random())}  # fmt: skip


def _study(n_robots: int, data: str, n_img: int | None = None):
    import dataclasses

    from berenson.experiments import datasets as ds
    from berenson.experiments import population as pop

    study_data = ds.dev_study() if data == "dev" else ds.shipped_study("builtin")
    if n_img is not None:  # synthetic records: as many test images as they have
        tests = (study_data.tests * (n_img // len(study_data.tests) + 1))[:n_img]
        study_data = dataclasses.replace(study_data, tests=tuple(tests))
    spec = pop.RobotSpec(options=(("model", "nm"), ("saw", pop.POPULATION_SAW)))
    return pop.plan_study(study_data, pop.PopulationParams(n_robots=n_robots), spec=spec, rng=0)


def _compare(streamed: dict, in_memory: dict) -> float:
    """The largest relative difference between the two analyses' numbers."""
    worst = 0.0

    def walk(a: Any, b: Any) -> None:
        nonlocal worst
        if isinstance(b, dict):
            for k in b:
                walk(a[k], b[k])
        elif isinstance(b, list):
            for x, y in zip(a, b, strict=True):
                walk(x, y)
        elif isinstance(b, float) and b == b:
            worst = max(worst, abs(a - b) / max(abs(b), 1e-300))
        elif a != b and not (a != a and b != b):
            raise AssertionError(f"{a!r} != {b!r}")

    walk(streamed, in_memory)
    return worst


def main(argv: list[str] | None = None) -> int:
    """Measure both ways and print one JSON object."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--synthetic", type=int, nargs="*", default=[], metavar="N")
    ap.add_argument("--folder")
    ap.add_argument("--robots", type=int, default=1000)
    ap.add_argument("--data", choices=("builtin", "dev"), default="dev")
    args = ap.parse_args(argv)

    from berenson.experiments import population as pop
    from berenson.experiments.population.store import iter_records
    from berenson.experiments.population.stream import analyse_folder, analyse_records

    def in_memory(study: Any, plans: Any, records: Callable[[], Any]) -> dict:
        return pop.analyse(pop.PopulationResult(study, plans, robots=list(records())))

    def both(study: Any, plans: Any, stream: Callable[[], Any], records: Callable[[], Any]):
        (s, _), mb_s, sec_s = _peak(stream)
        m, mb_m, sec_m = _peak(lambda: in_memory(study, plans, records))
        return {"streamed_peak_mib": round(mb_s, 2), "streamed_s": round(sec_s, 2),
                "in_memory_peak_mib": round(mb_m, 2), "in_memory_s": round(sec_m, 2),
                "max_relative_difference": _compare(s, m)}  # fmt: skip

    import scipy.stats  # noqa: F401  (imported by Fisher's test: not part of either peak)

    report: dict[str, Any] = {}
    for n in args.synthetic:
        study, plans = _study(n, args.data, n_img=106)
        stream = functools.partial(lambda k, s: analyse_records(_synthetic(k), s), n, study)
        report[f"synthetic_{n}"] = both(study, plans, stream, functools.partial(_synthetic, n))
    if args.folder:
        from pathlib import Path

        study, plans = _study(args.robots, args.data)
        out = Path(args.folder)
        report["folder"] = {"robots": args.robots, **both(
            study, plans, lambda: analyse_folder(out, study, plans),
            lambda: iter_records(out, study, plans))}  # fmt: skip
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
