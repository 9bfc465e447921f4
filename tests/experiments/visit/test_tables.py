"""The visit's map follows the plotting API (``tests/_plots.py``)."""

from __future__ import annotations

import numpy as np
import pytest

from _plots import check_plot_api
from berenson.experiments.visit.run import VisitResult
from berenson.experiments.visit.tables import map_figure, plot_map, write_map


@pytest.fixture(scope="module")
def result() -> VisitResult:
    from berenson.world.museum import default_museum

    museum = default_museum()
    a = museum.artworks[0].id
    traj = np.array([[1.0, 1.0, 0.0], [2.0, 1.5, 0.1], [3.0, 2.0, 0.2]])
    return VisitResult(summary={"readability": {"positions_m": [[1.0, 1.0]]}},
                       taught={a: "positive"}, learned={a: "negative"}, trajectory=traj,
                       timeline={}, snapshots=[], museum=museum)  # fmt: skip


def test_map_figure_api(result, tmp_path) -> None:
    check_plot_api(lambda **kw: map_figure(result.museum, trajectory=None, learned={},
                                           taught={}, **kw), tmp_path)  # fmt: skip


def test_plot_map_api(result, tmp_path) -> None:
    check_plot_api(lambda **kw: plot_map(result, **kw), tmp_path)
    labels = [t.get_text() for t in plot_map(result).axes[0].get_legend().texts]
    assert "simulated visitor (where it stood)" in labels


def test_write_map_writes_its_path(result, tmp_path) -> None:
    assert write_map(result, tmp_path / "map.png") == tmp_path / "map.png"
    assert [p.name for p in tmp_path.iterdir()] == ["map.png"]
