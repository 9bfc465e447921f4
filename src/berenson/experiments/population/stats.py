"""The statistics of the population study (Paladyn seed, section 6.2-6.3 and appendix).

Iterations of matching are kept raw with ``-1`` for "never matched"; the tables count a miss
as the cap (200 in the seed's Table 5).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


def iteration_of_matching(
    xs: np.ndarray,
    ys: np.ndarray,
    labels: Sequence[str] | np.ndarray,
    *,
    gx: float,
    gy: float,
    goal: str,
    tolerance: float = 0.08,
    frame: tuple[int, int] = (320, 240),
) -> int:
    """Equation 5: the first focus point (1-based, in scan order) inside the goal area with
    the goal value; -1 when none.

    ``xs``, ``ys`` are pixels of the ``frame`` (width, height); ``gx``, ``gy`` and the
    tolerance are fractions of the image size, as in the seed (plus or minus 0.08).
    """
    x = np.asarray(xs, dtype=float) / frame[0]
    y = np.asarray(ys, dtype=float) / frame[1]
    lab = np.asarray(labels, dtype=object)
    eps = 1e-9  # a point exactly on the border of the area counts as inside
    hit = (np.abs(x - gx) <= tolerance + eps) & (np.abs(y - gy) <= tolerance + eps) & (lab == goal)
    idx = np.flatnonzero(hit)
    return int(idx[0]) + 1 if idx.size else -1


def capped(raw: np.ndarray, cap: int) -> np.ndarray:
    """Raw iterations (``-1`` = no match) with misses counted as ``cap``, as floats."""
    a = np.asarray(raw, dtype=float)
    return np.where(a < 0, float(cap), a)


def mad(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Mean absolute deviation around the mean (appendix): ``sum |x - mean| / n``."""
    v = np.asarray(values, dtype=float)
    return np.abs(v - v.mean(axis=axis, keepdims=True)).mean(axis=axis)


@dataclass(frozen=True)
class PopulationSummary:
    """One column of Tables 2-4 for one population (robots x test images)."""

    n_robots: int
    mean_iterations: float
    deviation: float
    mean_min_iterations: float
    successes: int
    failures: int

    def as_dict(self) -> dict[str, float | int]:
        """The JSON form (the keys of the population JSON)."""
        return dict(self.__dict__)


def summarise(raw: np.ndarray, cap: int) -> PopulationSummary:
    """Tables 2-4 for one population.

    Parameters
    ----------
    raw
        (robots, images) raw iterations of matching (-1 = no match).
    cap
        Value given to a miss (the number of focus points scanned).

    Returns
    -------
    Mean over images of the per-image mean; mean over images of the per-image standard
    deviation across robots (sample SD, ddof=1, as the seed's Table 5 shows); mean of the
    per-image minimum; number of images where at least one robot matches, and the rest.
    """
    r = np.asarray(raw)
    if r.ndim != 2 or r.shape[0] < 1 or r.shape[1] < 1:
        raise ValueError(f"raw must be (robots, images) with both >= 1, got shape {r.shape}")
    it = capped(r, cap)
    sd = it.std(axis=0, ddof=1) if r.shape[0] > 1 else np.zeros(r.shape[1])
    succ = int((r >= 0).any(axis=0).sum())
    return PopulationSummary(
        n_robots=int(r.shape[0]),
        mean_iterations=float(it.mean(axis=0).mean()),
        deviation=float(sd.mean()),
        mean_min_iterations=float(it.min(axis=0).mean()),
        successes=succ,
        failures=int(r.shape[1] - succ),
    )


@dataclass(frozen=True)
class MadComparison:
    """The per-image MAD comparison of P1 and P2 and Fisher's exact test (section 6.3.2)."""

    n_trials: int
    identical: int
    p2_more: int
    p1_more: int
    equal: int
    p2_only_success: int
    p1_only_success: int
    fisher_p: float
    odds_ratio: float

    def as_dict(self) -> dict[str, float | int]:
        """The JSON form."""
        return dict(self.__dict__)


def fisher_diversity(p2_more: int, p1_more: int, n_trials: int) -> tuple[float, float]:
    """Fisher's exact test (two-sided) of the two proportions "P2 more diverse" and "P1 more
    diverse" out of the same ``n_trials`` images: the table
    ``[[p2_more, n - p2_more], [p1_more, n - p1_more]]``.

    With the seed's counts (24 and 4 of 76) this gives p = 3.8e-5, the published p < 0.0001.
    """
    from scipy.stats import fisher_exact

    if min(p2_more, p1_more) < 0 or max(p2_more, p1_more) > n_trials:
        raise ValueError("counts must be in [0, n_trials]")
    if n_trials == 0:
        return 1.0, float("nan")
    res = fisher_exact([[p2_more, n_trials - p2_more], [p1_more, n_trials - p1_more]])
    return float(res.pvalue), float(res.statistic)


def compare_mad(raw_p1: np.ndarray, raw_p2: np.ndarray, cap: int) -> MadComparison:
    """Compare the per-image MAD of P1 and P2 over the images where at least one of the two
    populations matches (the seed's N = 76 of 106)."""
    a, b = np.asarray(raw_p1), np.asarray(raw_p2)
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1]:
        raise ValueError(f"need (robots, images) arrays on the same images: {a.shape} {b.shape}")
    s1, s2 = (a >= 0).any(axis=0), (b >= 0).any(axis=0)
    ia, ib = capped(a, cap), capped(b, cap)
    m1, m2 = mad(ia, axis=0), mad(ib, axis=0)
    if a.shape[0] == b.shape[0]:
        same = (np.sort(ia, axis=0) == np.sort(ib, axis=0)).all(axis=0)
    else:
        same = np.zeros(a.shape[1], dtype=bool)
    return mad_comparison(s1, s2, m1, m2, same)


def mad_comparison(
    s1: np.ndarray, s2: np.ndarray, m1: np.ndarray, m2: np.ndarray, same: np.ndarray
) -> MadComparison:
    """The MAD comparison from per-image figures: where each population matches (``s1``,
    ``s2``), their MADs (``m1``, ``m2``) and where their answers are the same (``same``).

    Shared by :func:`compare_mad` (from the raw iterations) and the streamed statistics (from
    counts), so that both count the trials, the ties and Fisher's test the same way.
    """
    trial = s1 | s2
    close = np.isclose(m1, m2, rtol=0.0, atol=1e-9)
    n = int(trial.sum())
    p2_more = int((trial & ~close & (m2 > m1)).sum())
    p1_more = int((trial & ~close & (m1 > m2)).sum())
    p, odds = fisher_diversity(p2_more, p1_more, n)
    return MadComparison(
        n_trials=n,
        identical=int((trial & same).sum()),
        p2_more=p2_more,
        p1_more=p1_more,
        equal=int((trial & close & ~same).sum()),
        p2_only_success=int((s2 & ~s1).sum()),
        p1_only_success=int((s1 & ~s2).sum()),
        fisher_p=p,
        odds_ratio=odds,
    )
