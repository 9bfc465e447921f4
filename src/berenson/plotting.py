"""Shared plotting: figures through matplotlib's object API, value colours of the seeds.

Figures are :class:`matplotlib.figure.Figure` objects made directly, so the caller's
matplotlib backend (a notebook's inline one, say) is never switched or touched.

Every public plotting function of the package follows one pattern: it returns its
``Figure``; it takes ``ax=`` (one panel) or ``fig=`` (several panels: a ``Figure`` or a
``SubFigure`` to fill) to draw into the caller's figure, and then leaves that figure's layout
alone; it saves a PNG only when given a ``path``.
"""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import Any

# The seeds' colours: red positive, blue negative, yellow neutral, pink surprise.
VALUE_COLOURS = {
    "positive": "#e41a1c",
    "negative": "#1f4fe0",
    "neutral": "#f2d600",
    "surprise": "#ff69b4",
}
_EXTRA = ["#4daf4a", "#984ea3", "#ff7f00", "#a65628", "#17becf", "#7f7f7f", "#bcbd22", "#8c564b"]


def value_colour(label: str | None, labels: tuple[str, ...] = ()) -> str:
    """Colour of a value: the seeds' four, then a fixed palette for other labels."""
    if label is None:
        return "#808080"
    if label in VALUE_COLOURS:
        return VALUE_COLOURS[label]
    others = [lab for lab in labels if lab not in VALUE_COLOURS]
    i = others.index(label) if label in others else zlib.crc32(label.encode("utf-8"))
    return _EXTRA[i % len(_EXTRA)]


def subplots(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] | None = None,
             **kwargs: Any) -> tuple[Any, Any]:  # fmt: skip
    """A new ``(Figure, axes)`` like ``pyplot.subplots``, without pyplot or a backend."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def figure_axes(ax: Any | None, *, figsize: tuple[float, float]) -> tuple[Any, Any]:
    """``(figure, ax)``: the given axes and their figure, or a new figure with one axes."""
    if ax is not None:
        return ax.figure, ax
    return subplots(figsize=figsize)


def figure_or_new(fig: Any | None, *, figsize: tuple[float, float]) -> Any:
    """The given figure (or subfigure) to draw several panels into, or a new ``Figure``."""
    if fig is not None:
        return fig
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


def save_figure(fig: Any, path: str | Path, *, dpi: float = 110,
                bbox_inches: str | None = "tight") -> Path:  # fmt: skip
    """Save a figure as PNG atomically (a ``SubFigure``: its whole root figure); the path."""
    import io

    from berenson.io import atomic_open

    fig = getattr(fig, "figure", fig)  # a SubFigure has no savefig of its own
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches=bbox_inches)
    with atomic_open(path, "wb") as fh:
        fh.write(buf.getvalue())
    return Path(path)
