"""Many visits at once: ``berenson demo --repeat N --workers K`` or ``--scheduler ADDRESS``.

Each seed's visit is independent and deterministic in its seed, so running them on local
processes or on a Dask cluster gives the same per-seed results as the serial loop. A worker
runs the visit and renders its report into memory; this process writes the files into
``out_dir/seed_K/`` (atomically, ``summary.json`` last), so the output folder is owned here
and a remote cluster needs no shared filesystem. ``out_dir/visits.json`` holds the run's
fingerprint: a rerun with the same options skips the seeds already written (a killed run
resumes), a different run in the same folder is refused.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from berenson.errors import BerensonError
from berenson.experiments.population import _die_with_parent, _one_cv2_thread
from berenson.experiments.population.runners import dask_session, shared_on_cluster
from berenson.experiments.visit.run import VisitParams
from berenson.experiments.workers import tune_worker
from berenson.io import atomic_open, write_json

MANIFEST = "visits.json"
VERSION = 1
# Figures of a visit that depend on the machine's speed, not on the seed.
TIMING_KEYS = ("teaching_wall_s", "wall_s", "realtime_factor", "visit_cpu_s", "realtime_factor_cpu")


def fingerprint(params: VisitParams, museum: Any) -> str:
    """What makes two runs the same: the visit's parameters and the museum (not the seeds)."""
    if museum is None:
        where = "builtin"
    elif getattr(museum, "source", None) and Path(museum.source).is_file():
        where = hashlib.sha256(Path(museum.source).read_bytes()).hexdigest()
    else:
        where = repr(museum)
    text = json.dumps({"version": VERSION, "params": dataclasses.asdict(params), "museum": where},
                      sort_keys=True, default=repr)  # fmt: skip
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def seed_dir(out_dir: str | Path, seed: int) -> Path:
    """Where seed ``seed``'s report goes."""
    return Path(out_dir) / f"seed_{seed}"


def visit_files(params: VisitParams, museum: Any, seed: int) -> dict[str, bytes]:
    """Run one visit and render its report: ``{file name: bytes}``. Pure in the arguments
    (the task a worker runs)."""
    from berenson.experiments.visit.report import write_report
    from berenson.experiments.visit.run import run_visit

    result = run_visit(params, museum=museum, rng=seed)
    with tempfile.TemporaryDirectory(prefix="berenson-visit-") as tmp:
        write_report(result, tmp)
        files = {p.name: p.read_bytes() for p in sorted(Path(tmp).iterdir()) if p.is_file()}
    return files


def _finished(out_dir: Path, fp: str, seeds: Sequence[int]) -> dict[int, dict]:
    manifest = out_dir / MANIFEST
    if not manifest.exists():
        return {}
    try:
        old = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        raise BerensonError("unreadable manifest (not JSON)", path=manifest) from None
    if not isinstance(old, dict) or old.get("fingerprint") != fp:
        raise BerensonError(
            "holds visits of a different run (other options or museum): use another --out",
            path=out_dir,
        )
    done = {}
    for seed in seeds:
        f = seed_dir(out_dir, seed) / "summary.json"
        with contextlib.suppress(OSError, json.JSONDecodeError):
            done[seed] = json.loads(f.read_text(encoding="utf-8"))
    return done


def _save(out_dir: Path, seed: int, files: dict[str, bytes]) -> None:
    folder = seed_dir(out_dir, seed)
    # summary.json last: its presence says the seed's report is complete
    for name in sorted(files, key=lambda n: n == "summary.json"):
        with atomic_open(folder / name, "wb") as fh:
            fh.write(files[name])


# ------------------------------------------------------------------------------ executors

_WORKER: tuple[VisitParams, Any] | None = None


def _init_worker(params: VisitParams, museum: Any) -> None:
    global _WORKER  # one run per worker process, set once by the pool initializer
    _die_with_parent()
    tune_worker()
    _WORKER = (params, museum)


def _pool_task(seed: int) -> tuple[int, dict[str, bytes]]:
    assert _WORKER is not None
    return seed, visit_files(_WORKER[0], _WORKER[1], seed)


def _dask_task(params: VisitParams, museum: Any, seed: int) -> tuple[int, dict[str, bytes]]:
    tune_worker()
    return seed, visit_files(params, museum, seed)


def _processes(
    params: VisitParams, museum: Any, todo: Sequence[int], workers: int
) -> Iterator[tuple[int, dict[str, bytes]]]:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None
    # Fork the workers now, before a progress bar starts its thread, with one OpenCV thread
    # for the children to inherit.
    with _one_cv2_thread():
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(todo)), mp_context=ctx,
            initializer=_init_worker, initargs=(params, museum),
        )  # fmt: skip
        futs = [pool.submit(_pool_task, s) for s in todo]
    return _drain(pool, futs)


def _drain(pool: Any, futs: list) -> Iterator[tuple[int, dict[str, bytes]]]:
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    try:
        for f in as_completed(futs):
            yield f.result()
    except BrokenProcessPool:
        raise BerensonError(
            "a worker process died; finished visits are saved, rerun to resume"
        ) from None
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(
    params: VisitParams, museum: Any, todo: Sequence[int], scheduler: Any
) -> Iterator[tuple[int, dict[str, bytes]]]:
    with dask_session(scheduler) as client:
        from distributed import as_completed

        # the museum goes to the cluster once, not with every task
        remote = shared_on_cluster(client, museum) if museum is not None else None
        futs = [client.submit(_dask_task, params, remote, s, pure=False) for s in todo]
        for f in as_completed(futs):
            try:
                yield f.result()
            except BerensonError:
                raise
            except Exception as exc:  # KilledWorker and friends
                raise BerensonError(
                    f"a visit failed on the cluster ({type(exc).__name__}: {exc}); "
                    "finished visits are saved, rerun to resume"
                ) from None


def run_visits(
    params: VisitParams,
    seeds: Sequence[int],
    out_dir: str | Path,
    *,
    museum: Any = None,
    workers: int = 1,
    scheduler: Any = None,
    progress: bool = False,
) -> list[dict]:
    """Visit once per seed, in parallel, each report in ``out_dir/seed_K``; the summaries in
    seed order (the same as :func:`~berenson.experiments.visit.run_visit` gives serially).

    Parameters
    ----------
    params, museum
        As for ``run_visit`` (``museum`` None: the built-in museum).
    seeds
        One visit per seed.
    out_dir
        The run folder; seeds already written there by the same run are not redone.
    workers
        Local worker processes (1: in this process).
    scheduler
        A Dask scheduler address ``tcp://HOST:PORT`` (or a ``distributed.Client``); then
        ``workers`` is ignored.
    progress
        Show a progress bar of the visits done.
    """
    if workers < 1:
        raise BerensonError(f"must be >= 1, got {workers}", path="--workers")
    out = Path(out_dir)
    fp = fingerprint(params, museum)
    done = _finished(out, fp, seeds)
    write_json(out / MANIFEST, {"version": VERSION, "fingerprint": fp, "seeds": list(seeds)})
    todo = [s for s in seeds if s not in done]
    if scheduler is not None:
        it = _dask(params, museum, todo, scheduler)
    elif workers > 1 and len(todo) > 1:
        it = _processes(params, museum, todo, workers)
    else:
        it = ((s, visit_files(params, museum, s)) for s in todo)
    from berenson.progress import track

    for seed, files in track(it, "visits", total=len(todo), enabled=progress):
        _save(out, seed, files)
        done[seed] = json.loads(files["summary.json"])  # as a resumed seed reads it
    return [done[s] for s in seeds]
