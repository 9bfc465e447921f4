"""The population study's definition: its protocol (the seed's defaults), how a robot is
built, and each robot's drawn history (:func:`plan_study`), with the run's fingerprint."""

from __future__ import annotations

import hashlib
import importlib
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.experiments.datasets import (
    VALUES,
    Sample,
    StudyData,
)
from berenson.neural.saw import SAWParams

RESULT_VERSION = 1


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

    # named through the population module (which serves make_brain) so that the runs
    # made before the split keep their fingerprint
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
