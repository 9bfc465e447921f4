"""A population of robots: lab/museum cumulative learning and preference diversity.

The Paladyn seed's section 6. Population P learns the lab database (T1, eps1 0.3), each robot
in its own order; it splits in pairs: P1 relearns in the lab (T2, new images of the same
objects), P2 learns one museum day (T2, eps1 0.6, that day's values), P1's T2 as long as its
partner's day. Every robot is tested on the same goal-annotated images (iteration of matching,
eq. 5) after T1 and after T2; P2 robots also get the checks of Table 1.

Each robot is one independent task (learn, check, test) so a run spreads over local processes
or a Dask cluster; each result is written atomically as it finishes and a killed run resumes
without redoing finished robots.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import importlib
import inspect
import json
import logging
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.experiments.datasets import (
    FRAME,
    VALUES,
    Goal,
    Sample,
    StudyData,
    check_images,
    extract_views,
    load_image,
    sample_centre,
)
from berenson.experiments.population_stats import (
    compare_mad,
    iteration_of_matching,
    summarise,
)
from berenson.io import write_json
from berenson.neural.saw import SAWParams

RESULT_VERSION = 1
_log = logging.getLogger(__name__)


class Robot(Protocol):
    """What the study needs of a robot (the :class:`berenson.brain.Brain` API)."""

    def learn(self, image: np.ndarray, label: str, centre: Any = None, **kw: Any) -> Any: ...

    def answer(self, image: np.ndarray) -> Any: ...

    def scan(self, image: np.ndarray, n_points: int = 200) -> Any: ...


@dataclass(frozen=True)
class PopulationParams:
    """The protocol of the study; defaults are the seed's (Paladyn section 6.1-6.2)."""

    n_robots: int = 16
    eps1_t1: float = 0.3
    eps1_t2: float = 0.6
    t1_per_object: int = 17
    check_per_object: int = 5
    n_points: int = 200
    shuffle_t1: bool = True
    checks: bool = True
    p1_images: str = "new"

    def __post_init__(self) -> None:
        if self.p1_images not in ("new", "t1"):
            raise ValueError(f"p1_images must be 'new' or 't1', got {self.p1_images!r}")
        if self.n_robots < 2 or self.n_robots % 2:
            raise ValueError(f"n_robots must be even and >= 2 (P1/P2 pairs), got {self.n_robots}")
        for name in ("eps1_t1", "eps1_t2"):
            v = getattr(self, name)
            if not (0.0 < v <= 1.0):
                raise ValueError(f"{name} must be in (0, 1], got {v}")
        if self.t1_per_object < 1:
            raise ValueError(f"t1_per_object must be >= 1, got {self.t1_per_object}")
        if self.check_per_object < 0:
            raise ValueError(f"check_per_object must be >= 0, got {self.check_per_object}")
        if not (1 <= self.n_points <= 10_000):
            raise ValueError(f"n_points must be in [1, 10000], got {self.n_points}")


#: The population robots' SAW: the seeds' 500 neurons; once full, a new view teaches its
#: nearest neuron's associations and moves no prototype (``when_full="associate"``). The seed's
#: analysis of the study (Paladyn section 6.4) assumes that a second lab learning "only
#: reinforces the weights, leaving their outputs identical", which a prototype that moves
#: with every new view cannot give: on the dev data "adapt" and the Brain's default
#: "redundant" changed P1's answers as much as P2's (Fisher p = 1, 0.33); see
#: docs/population.md.
POPULATION_SAW = SAWParams(when_full="associate")


@dataclass(frozen=True)
class RobotSpec:
    """How to build one robot: a factory ``module:attr`` (or callable) called as
    ``factory(labels=..., rng=..., **options)``; the default builds a Brain."""

    factory: str | Callable[..., Robot] = "berenson.experiments.population:make_brain"
    options: tuple[tuple[str, Any], ...] = ()

    def build(self, labels: Sequence[str], rng: np.random.Generator) -> Robot:
        """A fresh robot."""
        fn = self.factory
        if isinstance(fn, str):
            mod, _, attr = fn.partition(":")
            try:
                fn = getattr(importlib.import_module(mod), attr)
            except (ImportError, AttributeError) as exc:
                raise BerensonError(f"cannot load robot factory {self.factory!r} ({exc})") from None
        try:
            return fn(labels=tuple(labels), rng=rng, **dict(self.options))
        except TypeError as exc:  # not a factory taking labels= and rng=
            raise BerensonError(
                f"robot factory {self.factory!r} cannot be called with labels= and rng= ({exc})"
            ) from None

    def describe(self) -> str:
        """A stable text naming the factory and its options (for the run's fingerprint)."""
        fn = self.factory
        name = fn if isinstance(fn, str) else f"{fn.__module__}:{fn.__qualname__}"
        return f"{name}{sorted(self.options)}"


def make_brain(*, labels: Sequence[str], rng: np.random.Generator, **options: Any) -> Robot:
    """The default robot: a :class:`berenson.brain.Brain` with ``BrainParams(**options)``;
    without a ``saw`` option its SAW is :data:`POPULATION_SAW`.

    The Brain is deterministic, so ``rng`` is unused: robots differ by their history only.
    """
    from berenson.brain import Brain, BrainParams

    options.setdefault("saw", POPULATION_SAW)
    try:
        params = BrainParams(**options)
    except (TypeError, ValueError) as exc:
        raise BerensonError(f"bad robot option ({exc})") from None
    return Brain(params, labels=tuple(labels))


@dataclass(frozen=True)
class RobotPlan:
    """One robot's learning history: its T1 order, its T2 role, day and images."""

    index: int
    role: str
    day: int
    t1: tuple[int, ...]
    t2: tuple[int, ...]
    seed: tuple[int, int]


@dataclass(frozen=True)
class Study:
    """Everything a robot task needs; sent once to each worker."""

    data: StudyData
    params: PopulationParams
    spec: RobotSpec
    labels: tuple[str, ...]
    lab_check: tuple[int, ...]
    fingerprint: str
    #: (robot index, value of each T2 image) where a teacher other than the database's labels
    #: (the face teacher, berenson.social) taught that robot's T2; empty: the labels teach
    t2_labels: tuple[tuple[int, tuple[str, ...]], ...] = ()


@dataclass
class PopulationResult:
    """Per-robot results, ordered by robot, and the study they came from."""

    study: Study
    plans: tuple[RobotPlan, ...]
    robots: list[dict[str, Any]] = field(default_factory=list)
    resumed: int = 0
    retried: int = 0
    seconds: float = 0.0


# --------------------------------------------------------------------------- planning


def plan_study(
    data: StudyData,
    params: PopulationParams = PopulationParams(),  # noqa: B008 (frozen, immutable)
    *,
    spec: RobotSpec = RobotSpec(),  # noqa: B008
    rng: RngLike = None,
    labels: Sequence[str] = VALUES,
) -> tuple[Study, tuple[RobotPlan, ...]]:
    """Split the lab database, pair the robots and draw each one's history, reproducibly.

    The lab split (T1 images, the Table 1 check images, the pool of new images for P1's T2)
    is the same for all robots; orders and P1 draws are each robot's own.
    """
    gen = as_generator(rng)
    root = int(gen.integers(2**62))
    split_rng = np.random.default_rng(np.random.SeedSequence(root, spawn_key=(0,)))
    t1, check, pool = _split_lab(data.lab.samples, params, split_rng, data.lab.source)
    days = data.museum.days
    if not days:
        raise BerensonError("the museum database has no days", path=data.museum.source)
    plans = []
    for k in range(params.n_robots):
        pair, role = divmod(k, 2)
        day = days[pair % len(days)]
        day_idx = tuple(i for i, s in enumerate(data.museum.samples) if s.day == day)
        if not day_idx:
            raise BerensonError(f"day {day} has no images", path=data.museum.source)
        r_gen = np.random.default_rng(np.random.SeedSequence(root, spawn_key=(1, k)))
        order = tuple(int(i) for i in (r_gen.permutation(t1) if params.shuffle_t1 else t1))
        if role == 0 and params.p1_images == "t1":
            # P1 goes on learning its own lab learning database (the seed's "two episodes of
            # learning in the laboratory environment"): as many T1 images as its partner's day.
            if len(t1) < len(day_idx):
                raise BerensonError(
                    f"P1 relearns {len(day_idx)} of its {len(t1)} T1 images for day {day}: "
                    "raise t1_per_object",
                    path=data.lab.source,
                )
            t2 = tuple(int(i) for i in r_gen.choice(t1, size=len(day_idx), replace=False))
            plans.append(RobotPlan(k, "P1", day, order, t2, (root, k)))
        elif role == 0:
            if len(pool) < len(day_idx):
                raise BerensonError(
                    f"the lab has {len(pool)} images left for P1's second learning, day {day} "
                    f"needs {len(day_idx)}: lower t1_per_object/check_per_object",
                    path=data.lab.source,
                )
            # P1's T2 must match its partner's day: same pair => same draw size.
            t2 = tuple(int(i) for i in r_gen.choice(pool, size=len(day_idx), replace=False))
            plans.append(RobotPlan(k, "P1", day, order, t2, (root, k)))
        else:
            plans.append(RobotPlan(k, "P2", day, order, day_idx, (root, k)))
    fp = _fingerprint(data, params, spec, labels, root)
    study = Study(data, params, spec, tuple(labels), tuple(check), fp)
    return study, tuple(plans)


def _split_lab(
    samples: Sequence[Sample], params: PopulationParams, rng: np.random.Generator, source: str
) -> tuple[list[int], list[int], list[int]]:
    by_obj: dict[str, list[int]] = {}
    for i, s in enumerate(samples):
        by_obj.setdefault(s.object, []).append(i)
    t1, check, pool = [], [], []
    for obj, idx in by_obj.items():
        if len(idx) < params.t1_per_object + params.check_per_object:
            raise BerensonError(
                f"lab object {obj!r} has {len(idx)} images, needs at least "
                f"{params.t1_per_object + params.check_per_object} (T1 + checks)",
                path=source or "lab",
            )
        perm = [idx[i] for i in rng.permutation(len(idx))]
        a, b = params.t1_per_object, params.t1_per_object + params.check_per_object
        t1 += sorted(perm[:a])
        check += sorted(perm[a:b])
        pool += sorted(perm[b:])
    return t1, check, pool


def _fingerprint(
    data: StudyData, params: PopulationParams, spec: RobotSpec, labels: Sequence[str], root: int
) -> str:
    h = hashlib.sha256()
    pd = asdict(params)
    if pd["p1_images"] == "new":
        del pd["p1_images"]  # runs made before the field existed keep their fingerprint
    payload = {
        "version": RESULT_VERSION,
        "params": pd,
        "spec": spec.describe(),
        "labels": list(labels),
        "root": root,
        "lab": [(s.image, s.label, s.x, s.y, s.object) for s in data.lab.samples],
        "museum": [(s.image, s.label, s.x, s.y, s.object, s.day) for s in data.museum.samples],
        "tests": [(g.image, g.gx, g.gy, g.tolerance, g.goal) for g in data.tests],
    }
    h.update(json.dumps(payload, sort_keys=True, default=str).encode())
    return h.hexdigest()[:16]


# --------------------------------------------------------------------------- one robot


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


# --------------------------------------------------------------------------- storage


def robot_path(out_dir: Path, index: int) -> Path:
    """Where robot ``index``'s result is written."""
    return out_dir / "robots" / f"robot_{index:06d}.json"


def _load_finished(out_dir: Path, study: Study, plans: Sequence[RobotPlan]) -> dict[int, dict]:
    manifest = out_dir / "manifest.json"
    if manifest.exists():
        try:
            old = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):  # JSONDecodeError and UnicodeDecodeError
            raise BerensonError("unreadable manifest (not JSON)", path=manifest) from None
        if not isinstance(old, dict):
            raise BerensonError("unreadable manifest (not a JSON object)", path=manifest)
        if old.get("fingerprint") != study.fingerprint:
            raise BerensonError(
                "holds a different run (other data, options or seed): use another --out or --fresh",
                path=out_dir,
            )
    done: dict[int, dict] = {}
    for plan in plans:
        f = robot_path(out_dir, plan.index)
        if not f.exists():
            continue
        try:
            rec = json.loads(f.read_text(encoding="utf-8"))
        except (OSError, ValueError):  # JSONDecodeError and UnicodeDecodeError
            rec = None
        problem = record_problem(rec, study, plan)
        if problem is None:
            done[plan.index] = {k: v for k, v in rec.items() if k != "digest"}
        else:
            _log.warning("%s: %s; this robot is recomputed", f, problem)
    return done


def _record_digest(rec: dict[str, Any]) -> str:
    body = {k: v for k, v in rec.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode("utf-8")).hexdigest()


def _stored_record(rec: dict[str, Any]) -> dict[str, Any]:
    """The record as it is written: JSON-normalised, with its digest."""
    clean = json.loads(json.dumps(rec, default=float))
    clean["digest"] = _record_digest(clean)
    return clean


def record_problem(rec: Any, study: Study, plan: RobotPlan) -> str | None:
    """Why a robot result file cannot be resumed from (None if it can).

    It must be a JSON object of this version and run (fingerprint), for this robot (index,
    role, day, database sizes), its iteration lists one integer per test image, every number
    finite, and its digest must match its content (a tampered file is recomputed).
    """
    if not isinstance(rec, dict):
        return "not a robot result (unreadable or not a JSON object)"
    if rec.get("version") != RESULT_VERSION:
        return f"result version {rec.get('version')!r} is not {RESULT_VERSION}"
    if rec.get("fingerprint") != study.fingerprint:
        return "result of another run (fingerprint differs)"
    want = {"robot": plan.index, "role": plan.role, "day": plan.day,
            "n_t1": len(plan.t1), "n_t2": len(plan.t2)}  # fmt: skip
    for key, value in want.items():
        if rec.get(key) != value:
            return f"{key} is {rec.get(key)!r}, expected {value!r}"
    n = len(study.data.tests)
    for key in ("iterations_t1", "iterations_t2"):
        it = rec.get(key)
        if not (isinstance(it, list) and len(it) == n
                and all(isinstance(v, int) and not isinstance(v, bool) for v in it)):  # fmt: skip
            return f"{key} is not a list of {n} integers"
    for key in ("lab_before", "t2_after", "lab_after", "seconds"):
        v = rec.get(key)
        if v is not None and not (isinstance(v, int | float) and math.isfinite(v)):
            return f"{key} is not a finite number"
    if rec.get("digest") != _record_digest(rec):
        return "content does not match its digest (edited or corrupt)"
    return None


def _write_manifest(out_dir: Path, study: Study, plans: Sequence[RobotPlan]) -> None:
    write_json(
        out_dir / "manifest.json",
        {
            "version": RESULT_VERSION,
            "fingerprint": study.fingerprint,
            "n_robots": len(plans),
            "params": asdict(study.params),
            "robot": study.spec.describe(),
            "study": study.data.name,
        },
    )


# --------------------------------------------------------------------------- executors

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
    try:
        from distributed import as_completed
    except ImportError:
        raise BerensonError(
            "--scheduler needs dask[distributed] (pip install 'berenson[dask]')"
        ) from None
    client, own = connect_scheduler(scheduler)
    try:
        remote = client.scatter(study, broadcast=True, hash=False)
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
    finally:
        if own:
            with contextlib.suppress(Exception):
                client.close()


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
    """
    if workers < 1:
        raise BerensonError(f"workers must be >= 1, got {workers}")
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
    done: dict[int, dict] = {}
    if out is not None:
        done = _load_finished(out, study, plans)
        _write_manifest(out, study, plans)
    todo = [p for p in plans if p.index not in done]
    stats = {"retried": 0}
    result = PopulationResult(study, plans, resumed=len(done))
    try:
        _run(study, todo, out, done, workers, scheduler, max_retries, stats, progress, len(plans),
             check_refs if scheduler is not None else [])  # fmt: skip
    finally:
        _PRELOADED.clear()
    result.robots = [done[p.index] for p in plans]
    result.retried = stats["retried"]
    result.seconds = time.perf_counter() - t0
    return result


def _run(
    study: Study,
    todo: Sequence[RobotPlan],
    out: Path | None,
    done: dict[int, dict],
    workers: int,
    scheduler: Any,
    max_retries: int,
    stats: dict,
    progress: bool,
    total: int,
    check_refs: Sequence[tuple[list[str], str]] = (),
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
            done[plan.index] = rec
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
