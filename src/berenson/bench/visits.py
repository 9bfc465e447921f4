"""Benchmark ``visits``: ``demo --repeat 8 --workers 2`` against the same 8 visits serially.

Both runs go through :func:`~berenson.experiments.visit.parallel.run_visits` (the visit and
its rendered report per seed) into fresh temporary folders; the per-seed results are checked
equal. ``machine_two_process_speedup`` (the population benchmark's fixed workload, measured
here in the same run) is what two processes can gain on this machine at this moment.
"""

from __future__ import annotations

import tempfile
import time

from berenson.bench import register


@register("visits")
def bench_visits(quick: bool) -> dict[str, float | int | str]:
    """Seconds for N visits with one process and with two worker processes."""
    from berenson.bench.population import machine_two_process_speedup
    from berenson.experiments.visit.parallel import TIMING_KEYS, run_visits
    from berenson.experiments.visit.run import VisitParams

    n = 2 if quick else 8
    params = VisitParams(visit_s=2.0 if quick else 30.0, vision_hz=5.0 if quick else 15.0)
    seeds = list(range(n))
    times, results = {}, {}
    for workers in (2, 1):  # 1: in this process, as ``demo --repeat`` runs (OpenCV as set)
        with tempfile.TemporaryDirectory(prefix="berenson-bench-visits-") as tmp:
            t0 = time.perf_counter()
            got = run_visits(params, seeds, tmp, workers=workers)
            times[workers] = time.perf_counter() - t0
        results[workers] = [{k: v for k, v in s.items() if k not in TIMING_KEYS} for s in got]
    if results[1] != results[2]:
        raise AssertionError("parallel visits differ from the serial ones")
    return {
        "visits_n": n,  # not "visits": bench merges figures beside the benchmarks' names
        "visits_visit_s": params.visit_s,
        "visits_serial_s": round(times[1], 2),
        "visits_2_workers_s": round(times[2], 2),
        "visits_speedup_2_workers": round(times[1] / times[2], 2),
        "visits_machine_two_process_speedup": round(
            machine_two_process_speedup(4 if quick else 20), 2
        ),
    }
