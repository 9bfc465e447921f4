"""The visit's timeline and the per-seed figure follow the plotting API (``tests/_plots.py``)."""

from __future__ import annotations

import numpy as np
import pytest

from _plots import check_plot_api
from berenson.experiments.visit.report import plot_seeds, plot_timeline
from berenson.experiments.visit.run import SEED_COLUMNS, VisitResult


@pytest.fixture(scope="module")
def result() -> VisitResult:
    from berenson.world.museum import default_museum

    n = 40
    t = np.arange(n) * 0.1
    timeline = {"t_s": t, "expression": np.arange(n) % 4,
                "activity": np.random.default_rng(0).random((n, 36)),
                "heading_rad": np.linspace(-1, 1, n), "linear_m_s": np.full(n, 0.3),
                "angular_rad_s": np.sin(t), "phase": ["route" if i < n // 2 else "art" for i in range(n)]}  # fmt: skip
    return VisitResult(summary={}, taught={}, learned={}, trajectory=np.zeros((n, 3)),
                       timeline=timeline, snapshots=[], museum=default_museum())  # fmt: skip


def test_plot_timeline_api(result, tmp_path) -> None:
    check_plot_api(lambda **kw: plot_timeline(result, **kw), tmp_path, into="fig")
    assert len(plot_timeline(result).axes) == 3


def test_plot_seeds_api(tmp_path) -> None:
    row = {k: 0 for k in SEED_COLUMNS} | {"time_near_liked_s": 4.0, "time_near_disliked_s": 1.0,
                                          "expression_agreement": 0.5, "agreement_frames": 8}  # fmt: skip
    agg = {"per_seed": [row | {"seed": 1}, row | {"seed": 2, "expression_agreement": None}]}
    check_plot_api(lambda **kw: plot_seeds(agg, **kw), tmp_path, into="fig")
    left, right = plot_seeds(agg).axes
    assert [t.get_text() for t in left.get_xticklabels()] == ["1", "2"]
