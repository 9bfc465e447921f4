"""The shared plotting helpers: new or given figures and axes, atomic PNG saving."""

from __future__ import annotations

import matplotlib
from matplotlib.figure import Figure

from berenson.plotting import figure_axes, figure_or_new, save_figure, subplots


def test_subplots_and_figure_axes_new_or_given(tmp_path) -> None:
    backend = matplotlib.get_backend()
    fig, axes = subplots(2, 1, figsize=(3, 4), squeeze=False)
    assert isinstance(fig, Figure) and axes.shape == (2, 1)
    assert tuple(fig.get_size_inches()) == (3, 4)
    mine = Figure()
    ax = mine.subplots()
    assert figure_axes(ax, figsize=(9, 9)) == (mine, ax)  # the caller's figure keeps its size
    new, new_ax = figure_axes(None, figsize=(2, 3))
    assert new is not mine and new_ax.figure is new and tuple(new.get_size_inches()) == (2, 3)
    assert figure_or_new(mine, figsize=(9, 9)) is mine
    own = figure_or_new(None, figsize=(2, 3))
    assert isinstance(own, Figure) and own is not mine and not own.axes
    assert list(tmp_path.iterdir()) == []
    assert matplotlib.get_backend() == backend


def test_save_figure_writes_only_the_png(tmp_path) -> None:
    backend = matplotlib.get_backend()
    fig, ax = subplots()
    ax.plot([0, 1], [1, 0])
    assert save_figure(fig, tmp_path / "f.png") == tmp_path / "f.png"
    assert save_figure(fig, tmp_path / "g.png", dpi=50, bbox_inches=None) == tmp_path / "g.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png", "g.png"]
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    g = (tmp_path / "g.png").read_bytes()  # 6.4 x 4.8 in at 50 dpi, not cropped
    assert (int.from_bytes(g[16:20], "big"), int.from_bytes(g[20:24], "big")) == (320, 240)
    # a subfigure is saved as its whole root figure
    outer = Figure()
    sub = outer.subfigures(1, 2)[1]
    sub.subplots().plot([0, 1])
    save_figure(sub, tmp_path / "s.png")
    assert (tmp_path / "s.png").read_bytes()[:4] == b"\x89PNG"
    assert matplotlib.get_backend() == backend
