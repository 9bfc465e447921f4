"""A population of robots: lab/museum cumulative learning and preference diversity.

The Paladyn seed's section 6. Population P learns the lab database (T1, eps1 0.3), each robot
in its own order; it splits in pairs: P1 relearns in the lab (T2, new images of the same
objects), P2 learns one museum day (T2, eps1 0.6, that day's values), P1's T2 as long as its
partner's day. Every robot is tested on the same goal-annotated images (iteration of matching,
eq. 5) after T1 and after T2; P2 robots also get the checks of Table 1.

Each robot is one independent task (learn, check, test) so a run spreads over local processes
or a Dask cluster; each result is written atomically as it finishes and a killed run resumes
without redoing finished robots.

The parts: the study's definition and each robot's history (``population.study``), one
robot's run (``population.robot``), the run folder's records (``population.store``), where the
robots run (``population.runners``) and the statistics (``population.stats``); this module
runs the whole study, analyses it and sweeps a protocol field, and serves all their names.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from berenson._rng import RngLike
from berenson.errors import BerensonError
from berenson.experiments.datasets import StudyData, check_images

# The study's parts, one module each; their names are served from here too (the public API
# and what workers, tests and older code import).
from berenson.experiments.population.robot import (  # noqa: F401
    _PRELOADED,
    _learn,
    compute_views,
    goal_iterations,
    needed_views,
    recognition_rate,
    run_robot,
)
from berenson.experiments.population.runners import (  # noqa: F401
    PROBE_TIMEOUT_S,
    _dask,
    _die_with_parent,
    _one_cv2_thread,
    _precompute_local,
    _processes,
    _progress,
    _serial,
    connect_scheduler,
)
from berenson.experiments.population.stats import compare_mad, summarise
from berenson.experiments.population.store import (  # noqa: F401
    _load_finished,
    _stored_record,
    _write_manifest,
    record_problem,
    robot_path,
)
from berenson.experiments.population.study import (  # noqa: F401
    POPULATION_SAW,
    RESULT_VERSION,
    PopulationParams,
    PopulationResult,
    Robot,
    RobotPlan,
    RobotSpec,
    Study,
    make_brain,
    plan_study,
)
from berenson.io import write_json


def run_population(
    data: StudyData,
    params: PopulationParams = PopulationParams(),  # noqa: B008
    *,
    spec: RobotSpec = RobotSpec(),  # noqa: B008
    rng: RngLike = None,
    out_dir: str | os.PathLike[str] | None = None,
    workers: int = 1,
    scheduler: Any = None,
    max_retries: int = 2,
    progress: bool = False,
    check_files: bool = True,
    t2_teacher: Callable[[Study, Sequence[RobotPlan]], dict[int, tuple[str, ...]]] | None = None,
    keep_records: bool = True,
) -> PopulationResult:
    """Run the whole study; robots run in parallel and are saved as each finishes.

    Parameters
    ----------
    data
        Lab, museum and test databases.
    params, spec
        The protocol and how to build a robot.
    rng
        Seed of the run (same seed => same results, whatever the number of workers).
    out_dir
        Where per-robot results go (``robots/robot_NNNNNN.json``); finished robots found
        there (same run) are not redone.
    workers
        Local worker processes (1 = in this process).
    scheduler
        A Dask scheduler address ``tcp://HOST:PORT`` (or a ``distributed.Client``); then
        ``workers`` is ignored.
    max_retries
        How many times a robot is retried when its worker dies.
    t2_teacher
        Who teaches the T2 images instead of their labels (the face teacher): called with
        the study and the plans, returns each relabelled robot's T2 values.
    keep_records
        False (with ``out_dir``): the records stay in the folder only, ``robots`` is empty
        and memory does not grow with the robots; analyse them with
        :func:`berenson.experiments.population.stream.analyse_folder`.
    """
    if workers < 1:
        raise BerensonError(f"workers must be >= 1, got {workers}")
    if not keep_records and out_dir is None:
        raise ValueError("keep_records=False needs an out_dir (where the records are kept)")
    t0 = time.perf_counter()
    study, plans = plan_study(data, params, spec=spec, rng=rng)
    if t2_teacher is not None:
        taught = tuple(sorted(t2_teacher(study, plans).items()))
        fp = hashlib.sha256(f"{study.fingerprint}{taught}".encode()).hexdigest()[:16]
        study = dataclasses.replace(study, t2_labels=taught, fingerprint=fp)
    check_refs = [
        (list(dict.fromkeys(s.image for s in data.lab.samples)), data.lab.source or "lab"),
        (list(dict.fromkeys(s.image for s in data.museum.samples)), data.museum.source or "museum"),
        (list(dict.fromkeys(g.image for g in data.tests)), "tests"),
    ] if check_files else []  # fmt: skip
    if scheduler is None:
        for refs, where in check_refs:
            check_images(refs, where=where)
    out = Path(out_dir) if out_dir is not None else None
    done: dict[int, dict | None] = {}
    if out is not None:
        done = _load_finished(out, study, plans, keep=keep_records)
        _write_manifest(out, study, plans)
    todo = [p for p in plans if p.index not in done]
    stats = {"retried": 0}
    result = PopulationResult(study, plans, resumed=len(done))
    try:
        _run(study, todo, out, done, workers, scheduler, max_retries, stats, progress, len(plans),
             check_refs if scheduler is not None else [], keep=keep_records)  # fmt: skip
    finally:
        _PRELOADED.clear()
    result.robots = [done[p.index] for p in plans] if keep_records else []
    result.retried = stats["retried"]
    result.seconds = time.perf_counter() - t0
    return result


def _run(
    study: Study,
    todo: Sequence[RobotPlan],
    out: Path | None,
    done: dict[int, dict | None],
    workers: int,
    scheduler: Any,
    max_retries: int,
    stats: dict,
    progress: bool,
    total: int,
    check_refs: Sequence[tuple[list[str], str]] = (),
    *,
    keep: bool = True,
) -> None:
    with contextlib.ExitStack() as stack:
        tick = stack.enter_context(_progress(progress, total, total - len(todo)))
        if scheduler is not None:
            it = _dask(study, todo, scheduler, max_retries, stats, check_refs)
        elif workers > 1 and len(todo) > 1:
            stack.enter_context(_one_cv2_thread())
            _precompute_local(study, todo, workers)
            it = _processes(study, todo, workers, max_retries, stats)
        else:
            it = _serial(study, todo)
        for plan, rec in it:
            if out is not None:
                write_json(robot_path(out, plan.index), _stored_record(rec))
            done[plan.index] = rec if keep else None
            tick()


# --------------------------------------------------------------------------- analysis


def iteration_matrices(result: PopulationResult) -> dict[str, np.ndarray]:
    """Raw iterations (robots x images) of P (all robots after T1), P1 and P2 (after T2)."""
    rows = result.robots
    return {
        "P": np.array([r["iterations_t1"] for r in rows], dtype=int),
        "P1": np.array([r["iterations_t2"] for r in rows if r["role"] == "P1"], dtype=int),
        "P2": np.array([r["iterations_t2"] for r in rows if r["role"] == "P2"], dtype=int),
    }


def analyse(result: PopulationResult) -> dict[str, Any]:
    """The population JSON: Tables 1-4, the MAD comparison and Fisher's p."""
    p = result.study.params
    cap = p.n_points
    mats = iteration_matrices(result)
    pops = {k: summarise(v, cap).as_dict() for k, v in mats.items()}
    cmp_ = compare_mad(mats["P1"], mats["P2"], cap)
    rows = result.robots
    # The same robots before their second learning: P1's and P2's own share of P, so T2's
    # effect reads without the difference between 16 and 8 robots (min, deviation).
    before = {
        role: summarise(
            np.array([r["iterations_t1"] for r in rows if r["role"] == role], dtype=int), cap
        ).as_dict()
        for role in ("P1", "P2")
    }
    p1 = [r for r in rows if r["role"] == "P1"]
    unchanged = [r["iterations_t1"] == r["iterations_t2"] for r in p1]
    same_answers = float(
        np.mean([np.equal(r["iterations_t1"], r["iterations_t2"]).mean() for r in p1])
    )
    table1 = [
        {
            "robot": r["robot"],
            "role": r["role"],
            "day": r["day"],
            "n_t2": r["n_t2"],
            "t1_lab": r.get("lab_before"),
            "t2_learned": r.get("t2_after"),
            "t2_lab": r.get("lab_after"),
        }
        for r in rows
    ]
    return {
        "study": result.study.data.name,
        "n_robots": len(rows),
        "n_test_images": len(result.study.data.tests),
        "cap": cap,
        "populations": pops,
        "before_t2": before,
        "fisher_p": cmp_.fisher_p,
        "mad_comparison": cmp_.as_dict(),
        "p1_robots_unchanged": int(sum(unchanged)),
        "p1_same_answer_fraction": same_answers,
        "table1": table1,
        "lab_recognition": _lab_summary(rows),
        "params": asdict(p),
        "robot": result.study.spec.describe(),
        "fingerprint": result.study.fingerprint,
        "resumed": result.resumed,
        "retried": result.retried,
        "seconds": result.seconds,
    }


def _lab_summary(rows: Sequence[dict[str, Any]]) -> dict[str, float | None]:
    p2 = [r for r in rows if r["role"] == "P2" and "lab_before" in r]
    if not p2:
        return {"before": None, "after": None, "museum_learned": None, "max_change": None}
    before = np.array([r["lab_before"] for r in p2], float)
    after = np.array([r["lab_after"] for r in p2], float)
    learned = np.array([r["t2_after"] for r in p2], float)
    return {
        "before": float(before.mean()),
        "after": float(after.mean()),
        "museum_learned": float(learned.mean()),
        "max_change": float(np.abs(after - before).max()),
    }


# --------------------------------------------------------------------------- sweeps


def parse_sweep(text: str) -> tuple[str, list[Any]]:
    """``"eps1_t2=0.3,0.6"`` -> (field, values) of :class:`PopulationParams`; clear errors."""
    import dataclasses

    name, eq, vals = text.partition("=")
    name = name.strip()
    fields = {f.name: f for f in dataclasses.fields(PopulationParams)}
    if not eq or name not in fields:
        raise BerensonError(
            f"--sweep wants FIELD=V1,V2,... with FIELD one of {', '.join(fields)}", path=text
        )
    kind = type(getattr(PopulationParams(), name))
    out: list[Any] = []
    for v in filter(None, (x.strip() for x in vals.split(","))):
        try:
            out.append(v.lower() in ("1", "true", "yes") if kind is bool else kind(v))
        except ValueError:
            raise BerensonError(f"--sweep: {v!r} is not a {kind.__name__}", path=text) from None
    if not out:
        raise BerensonError("--sweep: no values", path=text)
    return name, out


def sweep(
    data: StudyData,
    base: PopulationParams,
    name: str,
    values: Sequence[Any],
    *,
    out_dir: str | os.PathLike[str] | None = None,
    **run_kw: Any,
) -> list[dict[str, Any]]:
    """Run the study once per value of one protocol field; each run resumable in its own
    ``out_dir/NAME=VALUE`` folder. Returns one analysed result per value."""
    results = []
    for v, params, sub in sweep_plan(base, name, values, out_dir):
        res = run_population(data, params, out_dir=sub, **run_kw)
        results.append({"value": v, **analyse(res)})
    return results


def sweep_plan(
    base: PopulationParams,
    name: str,
    values: Sequence[Any],
    out_dir: str | os.PathLike[str] | None = None,
) -> list[tuple[Any, PopulationParams, Path | None]]:
    """``(value, protocol, folder)`` for each value of a sweep; every value is checked first."""
    import dataclasses

    plan = []
    for v in values:
        try:
            params = dataclasses.replace(base, **{name: v})
        except ValueError as exc:
            raise BerensonError(f"--sweep {name}={v}: {exc}") from None
        plan.append((v, params, Path(out_dir) / f"{name}={v}" if out_dir is not None else None))
    return plan
