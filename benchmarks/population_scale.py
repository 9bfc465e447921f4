"""A population at scale on a Dask LocalCluster, with wall time and peak memory.

Usage::

    python benchmarks/population_scale.py --robots 1000 --workers 2 --out out/pop1000

Starts a LocalCluster (one thread per worker process, ``--memory-limit`` per worker, on
127.0.0.1), runs ``berenson population --robots N --scheduler ADDRESS --out DIR`` against it
(the robots are streamed to ``DIR/robots/`` as they finish; a killed run rerun with the same
options resumes), then prints and writes ``DIR/scale.json``: wall time, seconds per robot,
the machine's load averages at the start and end, the peak resident memory of every process (``ru_maxrss``: this process, which holds the
client, the scheduler and the nannies, and each worker) and their sum, and the projection for ``--project`` robots on the same
cores. Extra arguments after ``--`` go to ``berenson population``.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import resource
import sys
import time
from pathlib import Path


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def main(argv: list[str] | None = None) -> int:
    """Run the study on a fresh LocalCluster and report its cost."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--memory-limit", default="1GiB", help="per worker (Dask pauses past 80 %%)")
    ap.add_argument("--out", default="out/population-scale")
    ap.add_argument("--project", type=int, default=10_000, help="robots to project the cost of")
    args, rest = ap.parse_known_args(argv)
    rest = [a for a in rest if a != "--"]

    import distributed

    from berenson.cli import main as berenson

    with (
        distributed.LocalCluster(
            n_workers=args.workers,
            threads_per_worker=1,
            processes=True,
            memory_limit=args.memory_limit,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # None still binds 8787 for /metrics
            silence_logs=logging.CRITICAL,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        client.wait_for_workers(args.workers)
        out = Path(args.out)
        before = len(list((out / "robots").glob("robot_*.json"))) if out.is_dir() else 0
        load_start = os.getloadavg()
        t0 = time.perf_counter()
        rc = berenson(["population", "--robots", str(args.robots), "--scheduler",
                       cluster.scheduler_address, "--out", str(out), *rest])  # fmt: skip
        wall = time.perf_counter() - t0
        load_end = os.getloadavg()
        workers = client.run(_peak_rss_mb)
    if rc != 0:
        return rc
    ran = args.robots - before
    client_mb = _peak_rss_mb()
    total = client_mb + sum(workers.values())
    per_robot = wall / ran if ran else float("nan")
    report = {
        "robots": args.robots,
        "robots_run": ran,
        "resumed": before,
        "workers": args.workers,
        "memory_limit_per_worker": args.memory_limit,
        "wall_s": round(wall, 1),
        "load_average_1_5_15_min": {
            "start": [round(v, 2) for v in load_start],
            "end": [round(v, 2) for v in load_end],
        },
        "s_per_robot": round(per_robot, 3),
        "core_s_per_robot": round(per_robot * args.workers, 3),
        "peak_rss_mb": {
            "client_and_scheduler": round(client_mb, 1),
            "workers": [round(v, 1) for v in workers.values()],
            "sum": round(total, 1),
        },
        "projection": {
            "robots": args.project,
            "core_hours": round(per_robot * args.workers * args.project / 3600.0, 2),
            "hours_on_these_cores": round(per_robot * args.project / 3600.0, 2),
        },
    }
    (out / "scale.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
