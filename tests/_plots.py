"""The plotting API every public plotting function follows (see ``berenson.plotting``).

:func:`check_plot_api` runs a plotting function three ways: into the caller's axes or
figure, on its own without a path, and on its own with a path, checking each time what it
returns, what it draws into, what it writes and that matplotlib's backend is left alone.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.figure import Figure


def _drawn(fig: Any) -> bool:
    return bool(fig.axes) and any(ax.has_data() for ax in fig.axes)


def check_plot_api(draw: Callable[..., Any], folder: Path, *, into: str = "ax",
                   extra_axes: int = 0) -> None:  # fmt: skip
    """``draw(path=..., **{into: target})`` obeys the API: ``into`` is ``"ax"`` (one panel,
    the caller's axes) or ``"fig"`` (several panels, the caller's figure and a subfigure);
    ``extra_axes``: axes a one-panel plot adds beside the caller's (a colour bar)."""
    folder.mkdir(parents=True, exist_ok=True)
    backend = matplotlib.get_backend()

    mine = Figure()
    target = mine.subplots() if into == "ax" else mine
    got = draw(**{into: target})
    assert got is mine and _drawn(mine)
    if into == "ax":
        assert target.has_data() and mine.axes[0] is target  # drew on the caller's axes
        assert len(mine.axes) == 1 + extra_axes
    else:
        outer = Figure()
        left, right = outer.subfigures(1, 2)
        assert draw(**{into: right}) is right and _drawn(right) and not left.axes
    assert list(folder.iterdir()) == []  # nothing written without a path

    fig = draw()
    assert isinstance(fig, Figure) and fig is not mine and _drawn(fig)
    assert list(folder.iterdir()) == []

    path = folder / "plot.png"
    fig = draw(path=path)
    assert isinstance(fig, Figure) and _drawn(fig)
    assert [p.name for p in folder.iterdir()] == ["plot.png"]  # no stray temporary file
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    assert matplotlib.get_backend() == backend
