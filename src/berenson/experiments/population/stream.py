"""The population statistics in one streaming pass over the robots' records.

:func:`berenson.experiments.population.analyse` builds the (robots x images) matrices and
computes Tables 2-4, the MAD comparison and Fisher's test from them. Here the same numbers
come from accumulators fed one record at a time, so a run folder of any size is analysed
with memory that depends on the test images and the cap, not on the robot count: per group
(P after T1, P1 and P2 after T2, P1 and P2 after T1) a count of how many robots matched each
test image at each iteration. Everything in the tables is a function of those counts:
means, sample SDs, minima, successes, the per-image MAD and whether two groups gave the same
answers (the same multiset of iterations).

Exactness: counts, minima, successes, the MAD comparison's counts and Fisher's p are equal to
the in-memory ones. The per-image means are too (an integer sum over a count, divided once,
as numpy does). The SDs, MADs and the averaged fractions are computed from exact integer (or
rational) sums and rounded once, where numpy sums rounded floats robot by robot, so they
agree to rounding (a relative 1e-12 in the tests), not bit for bit.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from berenson.experiments.population.stats import (
    MadComparison,
    PopulationSummary,
    capped,
    mad,
    mad_comparison,
)
from berenson.experiments.population.store import iter_records
from berenson.experiments.population.study import RobotPlan, Study
from berenson.io import atomic_open

POPS = ("P", "P1", "P2")


@dataclass(frozen=True)
class ImageStats:
    """Per-test-image statistics of one group of robots (what the tables and plots use);
    misses count as the cap."""

    n_robots: int
    mean: np.ndarray
    sd: np.ndarray
    minimum: np.ndarray
    mad: np.ndarray
    success: np.ndarray

    @classmethod
    def from_matrix(cls, raw: np.ndarray, cap: int) -> ImageStats:
        """The statistics of a (robots, images) matrix of raw iterations (-1 = no match)."""
        r = np.asarray(raw)
        it = capped(r, cap)
        sd = it.std(axis=0, ddof=1) if r.shape[0] > 1 else np.zeros(r.shape[1])
        return cls(int(r.shape[0]), it.mean(axis=0), sd, it.min(axis=0), mad(it, axis=0),
                   (r >= 0).any(axis=0))  # fmt: skip

    def summary(self) -> PopulationSummary:
        """This group's column of Tables 2-4 (as :func:`population.stats.summarise`)."""
        succ = int(self.success.sum())
        return PopulationSummary(
            n_robots=self.n_robots,
            mean_iterations=float(self.mean.mean()),
            deviation=float(self.sd.mean()),
            mean_min_iterations=float(self.minimum.mean()),
            successes=succ,
            failures=int(self.success.size - succ),
        )


class IterationCounts:
    """How many robots of a group matched each test image at each iteration.

    ``counts[j, k]`` for ``k`` in 1..cap: robots whose first match on image ``j`` was at
    iteration ``k``; ``counts[j, 0]``: robots that never matched it. Memory: images x
    (cap + 1) integers, whatever the number of robots.
    """

    def __init__(self, n_images: int, cap: int) -> None:
        if n_images < 1 or cap < 1:
            raise ValueError(f"need n_images >= 1 and cap >= 1, got {n_images}, {cap}")
        self.cap = int(cap)
        self.counts = np.zeros((n_images, cap + 1), dtype=np.int64)
        self.n_robots = 0
        self._rows = np.arange(n_images)

    def add(self, raw: Sequence[int]) -> None:
        """Count one robot's raw iterations (one per test image, -1 = no match)."""
        r = np.asarray(raw, dtype=np.int64)
        if r.shape != self._rows.shape:
            raise ValueError(f"expected {self._rows.size} iterations, got shape {r.shape}")
        if ((r < -1) | (r == 0) | (r > self.cap)).any():
            raise ValueError(f"iterations must be -1 or in 1..{self.cap}")
        self.counts[self._rows, np.maximum(r, 0)] += 1  # one entry per row: no repeated index
        self.n_robots += 1

    def capped_counts(self) -> np.ndarray:
        """(images, cap): how many robots have each capped iteration 1..cap (a miss is the
        cap): equal rows of two groups = the same multiset of answers on that image."""
        c = self.counts[:, 1:].copy()
        c[:, -1] += self.counts[:, 0]
        return c

    def stats(self) -> ImageStats:
        """The per-image statistics, from exact integer sums (see the module's note)."""
        n = self.n_robots
        if n < 1:
            raise ValueError("no robots counted")
        c = self.capped_counts()
        v = np.arange(1, self.cap + 1, dtype=np.int64)
        s1 = c @ v  # exact: at most n * cap
        mean = np.array([int(s) / n for s in s1])  # int / int: rounded once, as numpy's mean
        if n > 1:
            s2 = c @ (v * v)
            # sum (x - mean)^2 = (n S2 - S1^2) / n, in Python integers (no overflow)
            var = [
                (n * int(a) - int(b) * int(b)) / (n * (n - 1)) for a, b in zip(s2, s1, strict=True)
            ]
            sd = np.sqrt(np.array(var))
        else:
            sd = np.zeros(len(s1))
        # sum |x - S1/n| / n = sum |n x - S1| / n^2
        dev = (c * np.abs(n * v[None, :] - s1[:, None])).sum(axis=1)
        mad_ = np.array([int(d) / (n * n) for d in dev])
        hits = c[:, :-1] > 0  # below the cap; the cap itself may be a hit or a miss
        first = np.where(hits.any(axis=1), hits.argmax(axis=1) + 1, self.cap)
        return ImageStats(n, mean, sd, first.astype(float), mad_, self.counts[:, 1:].any(axis=1))


def compare_counts(p1: IterationCounts, p2: IterationCounts) -> MadComparison:
    """:func:`population.stats.compare_mad` from two groups' counts."""
    a, b = p1.stats(), p2.stats()
    if a.n_robots == b.n_robots:
        same = (p1.capped_counts() == p2.capped_counts()).all(axis=1)
    else:
        same = np.zeros(a.success.size, dtype=bool)
    return mad_comparison(a.success, b.success, a.mad, b.mad, same)


class _Mean:
    """An exact running mean of floats (rational sum, rounded once); NaN if one is not finite."""

    def __init__(self) -> None:
        self.total, self.n, self.finite = Fraction(0), 0, True

    def add(self, v: float) -> None:
        self.n += 1
        if math.isfinite(v):
            self.total += Fraction(v)
        else:
            self.finite = False

    def value(self) -> float:
        return float(self.total / self.n) if self.finite else float("nan")


class PopulationAccumulator:
    """Tables 1-4, the MAD comparison and the P1 "unchanged" counts, fed one robot record
    (as :func:`population.robot.run_robot` returns it) at a time."""

    def __init__(self, n_images: int, cap: int) -> None:
        self.n_images, self.cap = n_images, cap
        self.after = {p: IterationCounts(n_images, cap) for p in POPS}  # P: after T1
        self.before = {p: IterationCounts(n_images, cap) for p in ("P1", "P2")}
        self.n_robots = 0
        self.p1_unchanged = 0
        self.p1_same_images = 0
        self.table1: list[dict[str, Any]] = []  # 7 numbers a robot: Table 1 lists every robot
        self._lab = {k: _Mean() for k in ("before", "after", "museum_learned")}
        self._max_change = -math.inf

    def add(self, rec: dict[str, Any]) -> None:
        """Count one robot."""
        role, t1, t2 = rec["role"], rec["iterations_t1"], rec["iterations_t2"]
        if role not in ("P1", "P2"):
            raise ValueError(f"robot {rec.get('robot')}: role {role!r} is not P1 or P2")
        self.after["P"].add(t1)
        self.after[role].add(t2)
        self.before[role].add(t1)
        self.n_robots += 1
        if role == "P1":
            same = int(np.equal(t1, t2).sum())
            self.p1_same_images += same
            self.p1_unchanged += int(same == self.n_images)
        elif "lab_before" in rec:
            b, a, learned = (float(rec[k]) for k in ("lab_before", "lab_after", "t2_after"))
            for k, v in zip(self._lab, (b, a, learned), strict=True):
                self._lab[k].add(v)
            self._max_change = (
                max(self._max_change, abs(a - b)) if math.isfinite(a - b) else math.nan
            )
        self.table1.append({"robot": rec["robot"], "role": role, "day": rec["day"],
                            "n_t2": rec["n_t2"], "t1_lab": rec.get("lab_before"),
                            "t2_learned": rec.get("t2_after"), "t2_lab": rec.get("lab_after")})  # fmt: skip

    def image_stats(self) -> dict[str, ImageStats]:
        """Per-image statistics of P, P1 and P2 (for the plots)."""
        return {p: c.stats() for p, c in self.after.items()}

    def lab_recognition(self) -> dict[str, float | None]:
        """P2's mean lab recognition before/after its day, museum images learned, and the
        largest change of one robot (None without the checks)."""
        if self._lab["before"].n == 0:
            return {"before": None, "after": None, "museum_learned": None, "max_change": None}
        out: dict[str, float | None] = {k: m.value() for k, m in self._lab.items()}
        out["max_change"] = float(self._max_change)
        return out

    def summary(self) -> dict[str, Any]:
        """The analysis part of the population JSON (the keys of ``analyse`` that depend on
        the robots)."""
        n_p1 = self.after["P1"].n_robots
        cmp_ = compare_counts(self.after["P1"], self.after["P2"])
        return {
            "n_robots": self.n_robots,
            "cap": self.cap,
            "populations": {p: s.summary().as_dict() for p, s in self.image_stats().items()},
            "before_t2": {p: c.stats().summary().as_dict() for p, c in self.before.items()},
            "fisher_p": cmp_.fisher_p,
            "mad_comparison": cmp_.as_dict(),
            "p1_robots_unchanged": self.p1_unchanged,
            "p1_same_answer_fraction": self.p1_same_images / (self.n_images * n_p1),
            "table1": self.table1,
            "lab_recognition": self.lab_recognition(),
        }


def analyse_records(
    records: Iterable[dict[str, Any]],
    study: Study,
    *,
    resumed: int = 0,
    retried: int = 0,
    seconds: float = 0.0,
) -> tuple[dict[str, Any], dict[str, ImageStats]]:
    """The population JSON (the keys and values of ``population.analyse``, see the module's
    note on rounding) and the per-image statistics, in one pass over ``records``."""
    p = study.params
    acc = PopulationAccumulator(len(study.data.tests), p.n_points)
    for rec in records:
        acc.add(rec)
    body = acc.summary()
    out = {
        "study": study.data.name,
        "n_robots": body["n_robots"],
        "n_test_images": len(study.data.tests),
        **{k: v for k, v in body.items() if k != "n_robots"},
        "params": asdict(p),
        "robot": study.spec.describe(),
        "fingerprint": study.fingerprint,
        "resumed": resumed,
        "retried": retried,
        "seconds": seconds,
    }
    order = ("study", "n_robots", "n_test_images", "cap", "populations", "before_t2", "fisher_p",
             "mad_comparison", "p1_robots_unchanged", "p1_same_answer_fraction", "table1",
             "lab_recognition", "params", "robot", "fingerprint", "resumed", "retried", "seconds")  # fmt: skip
    return {k: out[k] for k in order}, acc.image_stats()


def analyse_folder(
    out_dir: str | Path,
    study: Study,
    plans: Sequence[RobotPlan],
    *,
    csv_folder: str | Path | None = None,
    **run_info: Any,
) -> tuple[dict[str, Any], dict[str, ImageStats]]:
    """:func:`analyse_records` over the run folder's records, read one at a time; with
    ``csv_folder``, the per-image iterations of each population (``iterations_P.csv``,
    ``_P1``, ``_P2``) are written in the same pass (atomically)."""
    records = iter_records(Path(out_dir), study, plans)
    if csv_folder is None:
        return analyse_records(records, study, **run_info)
    with contextlib.ExitStack() as stack:
        files = {p: stack.enter_context(atomic_open(Path(csv_folder) / f"iterations_{p}.csv"))
                 for p in POPS}  # fmt: skip
        head = "robot," + ",".join(f"img{j}" for j in range(len(study.data.tests))) + "\n"
        for f in files.values():
            f.write(head)
        result = analyse_records(_tee(records, files), study, **run_info)
    return result


def _tee(records: Iterable[dict[str, Any]], files: dict[str, Any]) -> Iterator[dict[str, Any]]:
    """The records, each also written as a row of its populations' iterations CSVs."""
    rows = dict.fromkeys(files, 0)
    for rec in records:
        for pop, key in (("P", "iterations_t1"), (rec["role"], "iterations_t2")):
            files[pop].write(",".join(map(str, [rows[pop], *rec[key]])) + "\n")
            rows[pop] += 1
        yield rec
