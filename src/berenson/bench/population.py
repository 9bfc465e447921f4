"""Benchmarks for the population area (registered with berenson.bench.register).

``population``: the seeds' protocol size (16 robots, about 1150 learning images, 106 test
images of 200 focus points) timed with two local worker processes, then on a Dask
LocalCluster with one and with two workers (the speed-up). Without the shared dev data (and
with ``quick``) it runs the built-in study instead, smaller. ``machine_two_process_speedup``
is what two processes gain on a fixed numpy workload here (2.0 on two free cores): the
ceiling of ``dask_speedup_1_to_2`` on this machine at this moment.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from berenson.bench import register


def _baseline_s(loops: int = 20) -> float:
    """A fixed numpy workload like the robots' (L1 distances of views to 500 prototypes)."""
    rng = np.random.default_rng(0)
    w = rng.random((500, 400), dtype=np.float32)
    x = rng.random((64, 400), dtype=np.float32)
    t0 = time.perf_counter()
    for _ in range(loops):
        np.abs(x[:, None, :] - w[None, :, :]).mean(axis=2).argmin(axis=1)
    return time.perf_counter() - t0


def _baseline_in_process(loops: int) -> float:
    import os

    for k, v in _ONE_THREAD.items():
        os.environ.setdefault(k, v)
    return _baseline_s(loops)


def machine_two_process_speedup(loops: int = 20) -> float:
    """How much faster two processes do two baseline workloads than one process does one
    after the other (2.0 = two independent cores): the ceiling of a two-worker speed-up here."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(2, mp_context=ctx) as ex:
        list(ex.map(_baseline_in_process, [1, 1]))  # both workers started
        alone = ex.submit(_baseline_in_process, loops).result()
        both = list(ex.map(_baseline_in_process, [loops, loops]))
    return 2.0 * alone / max(both)


_ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def one_thread() -> None:
    """One compute thread in this process (OpenCV, BLAS): a worker per core, no oversubscription."""
    import cv2

    cv2.setNumThreads(1)


@register("population")
def bench_population(quick: bool) -> dict[str, float | int | str]:
    """Seconds for a whole study (checks off), locally and on Dask with 1 and 2 workers."""
    import dataclasses

    from berenson.experiments import datasets as ds
    from berenson.experiments import population as pop
    from berenson.paths import dev_data_dir

    if not quick and dev_data_dir().is_dir():
        data = ds.shipped_study("dev")
        params = pop.PopulationParams(checks=False)
        study = "dev"
    else:
        data = ds.shipped_study("builtin")
        params = pop.PopulationParams(
            n_robots=4 if quick else 16, t1_per_object=5 if quick else 17, checks=False
        )
        if quick:
            data = dataclasses.replace(data, tests=data.tests[:4])
        study = "builtin"
    base = _baseline_s(4 if quick else 20)
    t0 = time.perf_counter()
    res = pop.run_population(data, params, rng=0, workers=2)
    local_s = time.perf_counter() - t0
    # T1 lab images plus the museum's: the seeds' "about 1150" (1024 + 128)
    n_learn = len(res.plans[0].t1) + len(data.museum)
    out: dict[str, float | int | str] = {
        "study": study,
        "robots": params.n_robots,
        "learning_images": n_learn,
        "test_images": len(data.tests),
        "focus_points": params.n_points,
        "local_2proc_s": round(local_s, 2),
        "local_2proc_robots_per_s": round(params.n_robots / local_s, 3),
        "local_vs_baseline": round(local_s / base, 1),
        "baseline_s": round(base, 4),
    }
    try:
        import distributed
    except ImportError:
        out["dask"] = "not installed"
        return out
    times = {}
    for n in (1, 2):
        with (
            distributed.LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                # quick: threads (checks the path, not the speed-up); else real processes
                processes=not quick,
                protocol="tcp://",
                host="127.0.0.1",
                dashboard_address="127.0.0.1:0",  # None still binds 8787 (/metrics)
                silence_logs=logging.CRITICAL,
                **({} if quick else {"env": _ONE_THREAD}),
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            client.run(one_thread)  # also: workers up before the clock starts
            t0 = time.perf_counter()
            r = pop.run_population(data, params, rng=0, scheduler=client)
            times[n] = time.perf_counter() - t0
            assert [x["iterations_t2"] for x in r.robots] == [
                x["iterations_t2"] for x in res.robots
            ]
    out["dask_1_worker_s"] = round(times[1], 2)
    out["dask_2_workers_s"] = round(times[2], 2)
    out["dask_speedup_1_to_2"] = round(times[1] / times[2], 2)
    out["machine_two_process_speedup"] = round(machine_two_process_speedup(4 if quick else 20), 2)
    out["dask_speedup_vs_machine"] = round(
        out["dask_speedup_1_to_2"] / out["machine_two_process_speedup"], 3
    )
    out["dask_workers"] = "threads" if quick else "processes"
    return out
