"""Where the robots of a population run: in this process, on local worker processes (fork,
retried when one dies) or on a Dask cluster (views computed once and shared)."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from berenson.errors import BerensonError
from berenson.experiments.population.robot import (
    _PRELOADED,
    _brain_frontend,
    _check_task,
    _chunks,
    _view_chunks,
    compute_views,
    needed_views,
    run_robot,
)
from berenson.experiments.population.study import (
    RobotPlan,
    Study,
)

_WORKER_STUDY: Study | None = None


def _die_with_parent() -> None:
    """Ask Linux to stop this worker when the run that forked it is killed (no orphans)."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def _init_worker(study: Study | None) -> None:
    global _WORKER_STUDY  # one study per worker process, set once by the pool initializer
    from berenson.experiments.workers import tune_worker

    _die_with_parent()
    tune_worker()
    _WORKER_STUDY = study


def _pool_task(plan: RobotPlan) -> dict[str, Any]:
    assert _WORKER_STUDY is not None
    return run_robot(_WORKER_STUDY, plan)


def _dask_task(study: Study, plan: RobotPlan, *parts: dict) -> dict[str, Any]:
    from berenson.experiments.workers import tune_worker

    tune_worker()
    # The shared views arrive as chunks computed on the workers (Dask moves each chunk to a
    # worker once, worker to worker); install the ones this process has not seen yet.
    for part in parts:
        if part and next(iter(part)) not in _PRELOADED:
            _PRELOADED.update(part)
    return run_robot(study, plan)


def _dask_views(keys: Sequence[tuple[str, Any, int | None, bool]]) -> dict:
    from berenson.experiments.workers import tune_worker

    tune_worker()
    return compute_views(keys)


def _serial(study: Study, todo: Sequence[RobotPlan]) -> Iterator[tuple[RobotPlan, dict]]:
    for plan in todo:
        yield plan, run_robot(study, plan)


def _processes(
    study: Study, todo: Sequence[RobotPlan], workers: int, max_retries: int, stats: dict
) -> Iterator[tuple[RobotPlan, dict]]:
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    tries = {p.index: 0 for p in todo}
    left = list(todo)
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None
    while left:
        broken = False
        with ProcessPoolExecutor(
            max_workers=min(workers, len(left)),
            mp_context=ctx,
            initializer=_init_worker,
            initargs=(study,),
        ) as pool:
            futs = {pool.submit(_pool_task, p): p for p in left}
            while futs:
                done, _ = wait(futs, return_when=FIRST_COMPLETED)
                for f in done:
                    plan = futs.pop(f)
                    try:
                        rec = f.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    left.remove(plan)
                    yield plan, rec
                if broken:
                    break
            if broken:
                for f in futs:
                    f.cancel()
        if broken:
            # A worker died (killed, out of memory): every unfinished robot is tried again.
            for p in left:
                tries[p.index] += 1
                if tries[p.index] > max_retries:
                    raise BerensonError(
                        f"robot {p.index} failed {tries[p.index]} times (a worker process died); "
                        "finished robots are saved, rerun to resume"
                    )
            stats["retried"] += len(left)


def _dask(
    study: Study,
    todo: Sequence[RobotPlan],
    scheduler: Any,
    max_retries: int,
    stats: dict,
    check_refs: Sequence[tuple[list[str], str]] = (),
) -> Iterator[tuple[RobotPlan, dict]]:
    with dask_session(scheduler) as client:
        from distributed import as_completed

        remote = shared_on_cluster(client, study)
        parts: list[Any] = []
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        fe = _brain_frontend(study) if todo else None
        if fe is not None:
            keys = needed_views(study, todo, fe)
            parts = client.map(_dask_views, _view_chunks(keys, 2 * n_workers), pure=False)
        # The images are checked on the cluster (which is what reads them), before any robot:
        # each robot task waits for every check.
        for refs, where in check_refs if todo else ():
            parts += client.map(_check_task, _chunks(refs, 2 * n_workers), where=where, pure=False)
        futs = {}
        for p in todo:
            f = client.submit(
                _dask_task,
                remote,
                p,
                *parts,
                key=f"berenson-robot-{study.fingerprint}-{p.index}",
                retries=max_retries,
                pure=False,
            )
            futs[f.key] = (f, p)
        for f in as_completed([f for f, _ in futs.values()]):
            plan = futs[f.key][1]
            try:
                rec = f.result()
            except BerensonError:
                raise
            except Exception as exc:  # KilledWorker and friends: a worker died too often
                raise BerensonError(
                    f"robot {plan.index} failed on the cluster ({type(exc).__name__}: {exc}); "
                    "finished robots are saved, rerun to resume"
                ) from None
            yield plan, rec


def _precompute_local(study: Study, todo: Sequence[RobotPlan], workers: int) -> None:
    """Compute the shared views with the worker processes; forked robot workers inherit them."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    fe = _brain_frontend(study)
    if fe is None:
        return
    keys = [k for k in needed_views(study, todo, fe) if k not in _PRELOADED]
    if not keys:
        return
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None
    try:
        with ProcessPoolExecutor(
            max_workers=workers, mp_context=ctx, initializer=_init_worker, initargs=(None,)
        ) as pool:
            for part in pool.map(compute_views, _view_chunks(keys, 4 * workers)):
                _PRELOADED.update(part)
    except BrokenProcessPool:
        pass  # a worker died: the robot workers compute what is missing themselves


PROBE_TIMEOUT_S = 3.0


def _identity(obj: Any) -> Any:
    return obj


def shared_on_cluster(client: Any, obj: Any) -> Any:
    """A future of ``obj`` for many tasks of ``client`` to share, sent to the cluster once.

    A task's result, not scattered data: the scheduler cannot recompute scattered data, so
    when the only worker holding it dies, every task needing it is cancelled ("lost
    scattered data", then "already forgotten"). This one is computed again.
    """
    return client.submit(_identity, obj, pure=False)


@contextlib.contextmanager
def dask_session(scheduler: Any) -> Iterator[Any]:
    """A Dask client of ``scheduler`` (an address or a ``distributed.Client``) for the length
    of the block, closed after it when this opened it; a one-line error without Dask."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise BerensonError(
            "--scheduler needs dask[distributed] (pip install 'berenson[dask]')"
        ) from None
    client, own = connect_scheduler(scheduler)
    try:
        yield client
    finally:
        if own:
            with contextlib.suppress(Exception):
                client.close()


def connect_scheduler(scheduler: Any) -> tuple[Any, bool]:
    """``(client, own)``: a new client of the scheduler at ``tcp://HOST:PORT`` (probed first,
    so a wrong address fails in one line; ``own`` True: the caller closes it), or the
    ``distributed.Client`` it was given."""
    if not isinstance(scheduler, str):
        return scheduler, False
    from distributed import Client

    _probe(scheduler)
    try:
        return Client(scheduler, timeout=10, set_as_default=False), True
    except (OSError, TimeoutError, MemoryError, ValueError) as exc:
        raise BerensonError(f"cannot reach the Dask scheduler ({exc})", path=scheduler) from None


def _probe(address: str) -> None:
    """Fail fast, with one line, when nothing listens at ``tcp://HOST:PORT`` or what listens
    is not a Dask scheduler (which greets first with a small length-prefixed message; an
    HTTP server, say, says nothing, and its answer read as a length could exhaust memory)."""
    import socket
    from urllib.parse import urlsplit

    u = urlsplit(address if "://" in address else f"tcp://{address}")
    if u.scheme not in ("tcp", "tls") or not u.hostname or not u.port:
        raise BerensonError("a scheduler address looks like tcp://HOST:PORT", path=address)
    try:
        conn = socket.create_connection((u.hostname, u.port), timeout=PROBE_TIMEOUT_S)
    except OSError as exc:
        raise BerensonError(f"cannot reach the Dask scheduler ({exc})", path=address) from None
    if u.scheme == "tls":  # the TLS handshake starts on our side: leave it to Dask
        conn.close()
        return
    greeting = b""
    try:
        conn.settimeout(PROBE_TIMEOUT_S)
        while len(greeting) < 16:
            chunk = conn.recv(16 - len(greeting))
            if not chunk:
                break
            greeting += chunk
    except OSError:
        pass
    finally:
        conn.close()
    total = int.from_bytes(greeting[:8], "little") if len(greeting) == 16 else -1
    frames = int.from_bytes(greeting[8:16], "little") if len(greeting) == 16 else -1
    if not (0 < total < 1 << 20 and 0 < frames < 64):
        said = "said nothing" if not greeting else f"answered {greeting[:12]!r}"
        raise BerensonError(
            f"not a Dask scheduler (it {said} within {PROBE_TIMEOUT_S:g} s)", path=address
        )


@contextlib.contextmanager
def _one_cv2_thread() -> Iterator[None]:
    """OpenCV single-threaded while worker processes are forked and run (one worker per
    core, no thread pool on top; set in this process before forking, where it is safe)."""
    import cv2

    before = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        yield
    finally:
        cv2.setNumThreads(before)


@contextlib.contextmanager
def _progress(enabled: bool, total: int, done: int) -> Iterator[Callable[[], None]]:
    from berenson.progress import progress_bar

    with progress_bar(total, "robots", enabled=enabled, completed=done) as bar:
        yield lambda: bar.advance(1)
