"""One robot's run in the population study: learn T1, check, test, learn T2, check, test
(:func:`run_robot`), and the front-end views shared by all robots of a run."""

from __future__ import annotations

import dataclasses
import functools
import inspect
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from berenson.errors import BerensonError
from berenson.experiments.datasets import (
    FRAME,
    Goal,
    Sample,
    check_images,
    extract_views,
    load_image,
    sample_centre,
)
from berenson.experiments.population.stats import (
    iteration_of_matching,
)
from berenson.experiments.population.study import (
    RESULT_VERSION,
    Robot,
    RobotPlan,
    Study,
)


def _is_brain(robot: Robot) -> bool:
    return all(
        hasattr(robot, a) for a in ("learn_views", "frontend", "view_labels", "answer_views")
    )


# Views computed once for a whole run and shared by the workers (installed before the
# robots start: inherited by forked processes, broadcast to Dask workers).
_PRELOADED: dict[tuple[str, Any, int | None, bool], Any] = {}


def _views(ref: str, fe_params: Any, n_points: int | None, learning: bool) -> Any:
    v = _PRELOADED.get((ref, fe_params, n_points, learning))
    return v if v is not None else _views_cached(ref, fe_params, n_points, learning)


def needed_views(
    study: Study, plans: Sequence[RobotPlan], fe_params: Any
) -> list[tuple[str, Any, int | None, bool]]:
    """Every (image, mode) whose views the robots of ``plans`` will ask for."""
    lab, museum = study.data.lab.samples, study.data.museum.samples
    keys: dict[tuple[str, Any, int | None, bool], None] = {}
    t1 = sorted({i for p in plans for i in p.t1})
    for i in t1:
        keys[(lab[i].image, fe_params, None, True)] = None
    for p in plans:
        db = lab if p.role == "P1" else museum
        for i in p.t2:
            keys[(db[i].image, fe_params, None, True)] = None
            if study.params.checks:
                keys[(db[i].image, fe_params, None, False)] = None
    if study.params.checks:
        for i in study.lab_check:
            keys[(lab[i].image, fe_params, None, False)] = None
    for g in study.data.tests:
        keys[(g.image, fe_params, study.params.n_points, False)] = None
    return list(keys)


def compute_views(keys: Sequence[tuple[str, Any, int | None, bool]]) -> dict:
    """Views for a chunk of keys (a task of the shared pre-computation)."""
    return {k: _views_cached(*k) for k in keys}


def _chunks(items: Sequence[Any], n: int) -> list[Sequence[Any]]:
    n = max(1, min(n, len(items)))
    size = -(-len(items) // n)
    return [items[i : i + size] for i in range(0, len(items), size)]


def _view_chunks(keys: Sequence[tuple[str, Any, int | None, bool]], n: int) -> list[list]:
    """``keys`` dealt into ``n`` chunks of about equal cost: a test scan (up to 200 points)
    costs far more than a learning view (5 points), so contiguous slices are unbalanced."""
    n = max(1, min(n, len(keys)))
    by_cost = sorted(keys, key=lambda k: -(k[2] or 0))  # stable: same keys, same chunks
    return [by_cost[i::n] for i in range(n)]


def _check_task(refs: Sequence[str], where: str) -> None:
    """A cluster task: the images of one chunk load (same check as before a local run)."""
    check_images(refs, where=where)


def _brain_frontend(study: Study) -> Any:
    """The front-end parameters of the study's robots, or None if they are not Brains."""
    probe = study.spec.build(study.labels, np.random.default_rng(0))
    return probe.frontend.params if _is_brain(probe) else None  # type: ignore[attr-defined]


@functools.lru_cache(maxsize=8192)
def _views_cached(ref: str, fe_params: Any, n_points: int | None, learning: bool) -> Any:
    """Front-end views of an image, once per process: they depend on the image only, not on
    what a robot learned, so all robots of a worker share them."""
    return extract_views(load_image(ref), n_points=n_points, learning=learning, params=fe_params)


def _learn(robot: Robot, sample: Sample, eps1: float, *, pass_eps: bool) -> None:
    if _is_brain(robot):
        views = _views(sample.image, robot.frontend.params, None, True)  # type: ignore[attr-defined]
        centre = None
        if sample.x is not None or "#" in sample.image:
            centre = sample_centre(sample, load_image(sample.image).shape)
        robot.learn_views(views, robot.label_index(sample.label), centre, eps1=eps1)  # type: ignore[attr-defined]
        return
    img = load_image(sample.image)
    centre = (
        None if sample.x is None and "#" not in sample.image else sample_centre(sample, img.shape)
    )
    if pass_eps:
        robot.learn(img, sample.label, centre=centre, eps1=eps1)
    else:
        robot.learn(img, sample.label, centre=centre)


def _accepts_eps1(robot: Robot) -> bool:
    try:
        return "eps1" in inspect.signature(robot.learn).parameters
    except (TypeError, ValueError):
        return False


def _scan_points(scan: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y, label arrays from a scan (a Brain Answer, an object with array attributes, or a
    list of points)."""
    if hasattr(scan, "point_labels") and hasattr(scan, "points"):
        pts = np.asarray(scan.points, float).reshape(-1, 2)
        names = np.array([*scan.labels, None], dtype=object)
        return pts[:, 0], pts[:, 1], names[np.asarray(scan.point_labels, int)]
    if hasattr(scan, "x") and hasattr(scan, "label"):
        return np.asarray(scan.x, float), np.asarray(scan.y, float), np.asarray(scan.label, object)
    pts = list(scan.points if hasattr(scan, "points") else scan)
    if not pts:
        return np.zeros(0), np.zeros(0), np.zeros(0, object)
    if isinstance(pts[0], dict):
        get = lambda p, k: p[k]  # noqa: E731
    elif hasattr(pts[0], "label"):
        get = getattr  # type: ignore[assignment]
    else:
        return (
            np.array([p[0] for p in pts], float),
            np.array([p[1] for p in pts], float),
            np.array([p[2] for p in pts], object),
        )
    return (
        np.array([get(p, "x") for p in pts], float),
        np.array([get(p, "y") for p in pts], float),
        np.array([get(p, "label") for p in pts], object),
    )


def goal_iterations(robot: Robot, goals: Sequence[Goal], *, n_points: int = 200) -> list[int]:
    """The iteration of matching (eq. 5) of one robot on each goal image (-1 = none)."""
    if _is_brain(robot):
        return [_brain_iteration(robot, g, n_points) for g in goals]
    out = []
    frame = _frame(robot)
    for g in goals:
        xs, ys, labs = _scan_points(robot.scan(load_image(g.image), n_points=n_points))
        out.append(
            iteration_of_matching(
                xs[:n_points],
                ys[:n_points],
                labs[:n_points],
                gx=g.gx,
                gy=g.gy,
                goal=g.goal,
                tolerance=g.tolerance,
                frame=frame,
            )
        )
    return out


def _frame(robot: Robot) -> tuple[int, int]:
    fe = getattr(getattr(robot, "params", None), "frontend", None)
    if fe is not None:
        return int(fe.width_px), int(fe.height_px)
    return tuple(getattr(robot, "frame_size", FRAME))  # type: ignore[return-value]


def _brain_iteration(robot: Any, g: Goal, n_points: int) -> int:
    # Each focus point's value depends on its own view only, so only the views inside the
    # goal area need recognising: same answer as robot.scan(), a fraction of the work.
    from berenson.vision.frontend import Views

    views = _views(g.image, robot.frontend.params, n_points, False)
    w, h = _frame(robot)
    eps = 1e-9
    inside = np.flatnonzero(
        (np.abs(views.points[:, 0] / w - g.gx) <= g.tolerance + eps)
        & (np.abs(views.points[:, 1] / h - g.gy) <= g.tolerance + eps)
    )
    if inside.size == 0:
        return -1
    sub = Views(
        points=views.points[inside],
        saliency=views.saliency[inside],
        views=views.views[inside],
        scale=views.scale,
    )
    ei = robot.view_labels(sub)  # type: ignore[attr-defined]
    hits = inside[ei == robot.label_index(g.goal)]
    return int(hits[0]) + 1 if hits.size else -1


def recognition_rate(robot: Robot, samples: Sequence[Sample]) -> float:
    """Fraction of images whose answer has the right value (the checks of Table 1)."""
    if not samples:
        return float("nan")
    if _is_brain(robot):
        fe = robot.frontend.params  # type: ignore[attr-defined]
        right = sum(
            robot.answer_views(_views(s.image, fe, None, False)).label == s.label  # type: ignore[attr-defined]
            for s in samples
        )
    else:
        right = sum(str(robot.answer(load_image(s.image)).label) == s.label for s in samples)
    return right / len(samples)


def run_robot(study: Study, plan: RobotPlan) -> dict[str, Any]:
    """One robot's whole history: T1, checks, test, T2, checks, test. Pure in (study, plan)."""
    t0 = time.perf_counter()
    p = study.params
    lab, museum = study.data.lab.samples, study.data.museum.samples
    gen = np.random.default_rng(np.random.SeedSequence(plan.seed[0], spawn_key=(2, plan.seed[1])))
    robot = study.spec.build(study.labels, gen)
    pass_eps = _accepts_eps1(robot)
    if not pass_eps and (p.eps1_t1 != p.eps1_t2):
        raise BerensonError(
            "the robot's learn() takes no eps1, so T1 and T2 learning rates cannot differ"
        )
    for i in plan.t1:
        _learn(robot, lab[i], p.eps1_t1, pass_eps=pass_eps)
    check = [lab[i] for i in study.lab_check]
    rec: dict[str, Any] = {
        "version": RESULT_VERSION,
        "fingerprint": study.fingerprint,
        "robot": plan.index,
        "role": plan.role,
        "day": plan.day,
        "n_t1": len(plan.t1),
        "n_t2": len(plan.t2),
    }
    if p.checks:
        rec["lab_before"] = recognition_rate(robot, check)
    rec["iterations_t1"] = goal_iterations(robot, study.data.tests, n_points=p.n_points)
    t2_db = lab if plan.role == "P1" else museum
    taught = dict(study.t2_labels).get(plan.index)
    for k, i in enumerate(plan.t2):
        s = t2_db[i] if taught is None else dataclasses.replace(t2_db[i], label=taught[k])
        _learn(robot, s, p.eps1_t2, pass_eps=pass_eps)
    if p.checks:
        rec["t2_after"] = recognition_rate(robot, [t2_db[i] for i in plan.t2])
        rec["lab_after"] = recognition_rate(robot, check)
    rec["iterations_t2"] = goal_iterations(robot, study.data.tests, n_points=p.n_points)
    rec["seconds"] = time.perf_counter() - t0
    return rec
