"""The population study's figures follow the plotting API (``tests/_plots.py``) and the
report still writes them under their names."""

from __future__ import annotations

import numpy as np
import pytest

from _plots import check_plot_api
from berenson.experiments.population.report import (
    plot_mad,
    plot_mean_iterations,
    plot_min_iterations,
    write_figures,
)


@pytest.fixture(scope="module")
def mats() -> dict[str, np.ndarray]:
    g = np.random.default_rng(3)
    return {p: g.integers(-1, 60, size=(4, 9)) for p in ("P", "P1", "P2")}


@pytest.mark.parametrize("plot", [plot_mean_iterations, plot_min_iterations, plot_mad])
def test_population_plots_api(plot, mats, tmp_path) -> None:
    check_plot_api(lambda **kw: plot(mats, 100, **kw), tmp_path)


def test_mean_iterations_bars_count_misses_at_the_cap() -> None:
    mats = {p: np.array([[-1, 10], [20, 30]]) for p in ("P", "P1", "P2")}
    ax = plot_mean_iterations(mats, 50).axes[0]
    # per-image robot means (35, 20), their mean 27.5; misses count as the cap
    assert [b.get_height() for b in ax.patches] == pytest.approx([27.5] * 3)


def test_write_figures_names(mats, tmp_path) -> None:
    out = write_figures(mats, 100, tmp_path)
    assert {k: p.name for k, p in out.items()} == {"fig_mean": "fig_mean_iterations.png",
                                                   "fig_min": "fig_min_iterations.png",
                                                   "fig_mad": "fig_mad.png"}  # fmt: skip
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in out.values())
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in out.values())
