"""Figures of the recognition evaluation: the seeds' Figure 8 and 9, and example images.

Each function returns its :class:`matplotlib.figure.Figure`, draws into the caller's
``fig=``/``ax=`` when given, and saves a PNG only when given a ``path``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from berenson.experiments.recognition import Evaluation
from berenson.plotting import figure_axes, figure_or_new, save_figure, value_colour


def figure8(ev: Evaluation, path: str | Path | None = None, *, fig: Any | None = None) -> Any:
    """Histograms of the position error over recognised images, OM (top: PI, the seeds' old
    model) vs NM (bottom): one panel per model, drawn into ``fig`` (a ``Figure`` or
    ``SubFigure``) if given; the figure."""
    models = [m for m in ("pi", "om", "nm") if m in ev.results]
    fig = figure_or_new(fig, figsize=(7, 2.8 * len(models)))
    axes = fig.subplots(len(models), 1, squeeze=False)
    bins = np.arange(0, 330, 10)
    for ax, m in zip(axes[:, 0], models, strict=True):
        err = np.array([r.error_px for r in ev.results[m] if r.label_ok], dtype=float)
        err = err[np.isfinite(err)]
        ax.hist(np.clip(err, 0, 319), bins=bins, color="#1f77b4" if m == "nm" else "#ff7f0e")
        ax.axvline(ev.tolerance_px, color="k", ls="--", lw=1, label=f"{ev.tolerance_px:g} px")
        title = "with competition (NM)" if m == "nm" else "without competition (OM = PI)"
        mean = f", mean {err.mean():.1f} px, sd {err.std(ddof=1):.1f}" if len(err) > 1 else ""
        ax.set_title(f"{title}: {len(err)} recognised{mean}", fontsize=10)
        ax.set_xlabel("position error (px, 320x240 frame)")
        ax.set_ylabel("images")
        ax.legend(fontsize=8)
    fig.suptitle("Figure 8: position error of recognised objects")
    if path is not None:
        save_figure(fig, path)
    return fig


def figure9(ev: Evaluation, path: str | Path | None = None, *, model: str = "nm",
            ax: Any | None = None) -> Any:  # fmt: skip
    """Per-object label and located rates (bar chart) on ``ax`` if given; the figure."""
    s = ev.summary(model)["per_object"]
    names = sorted(s)
    x = np.arange(len(names))
    fig, ax = figure_axes(ax, figsize=(max(6, 0.6 * len(names) + 2), 3.5))
    ax.bar(x - 0.2, [s[n]["label"] * 100 for n in names], 0.4, label="label right")
    ax.bar(x + 0.2, [s[n]["located"] * 100 for n in names], 0.4, label="label right and located")
    ax.set_xticks(x, names, rotation=45, ha="right", fontsize=8)
    ax.set_ylabel("% of test images")
    ax.set_ylim(0, 100)
    ax.axhline(25, color="grey", ls=":", lw=1, label="chance (4 values)")
    ax.legend(fontsize=8)
    ax.set_title(f"Figure 9: recognition per object ({model.upper()})")
    if path is not None:
        save_figure(fig, path)
    return fig


def example_image(image: np.ndarray, answer: Any, truth_xy: tuple[float, float],
                  truth_label: str, path: str | Path | None = None, *,
                  ax: Any | None = None) -> Any:  # fmt: skip
    """An image with its focus points drawn in the colour of their value, truth and answer,
    on ``ax`` if given; the figure."""
    import cv2
    from matplotlib.patches import Circle

    frame = cv2.resize(np.asarray(image), (320, 240)) if image.shape[:2] != (240, 320) else image
    fig, ax = figure_axes(ax, figsize=(4.8, 3.8))
    ax.imshow(frame, cmap="gray", vmin=0, vmax=255)
    for (x, y), name in zip(answer.points, answer.point_label_names(), strict=True):
        ax.add_patch(Circle((x, y), 6, fill=False, lw=2, color=value_colour(name, answer.labels)))
    ax.plot(*truth_xy, "+", color="lime", ms=14, mew=2, label=f"truth: {truth_label}")
    if answer.position is not None:
        ax.plot(*answer.position, "x", color=value_colour(answer.label, answer.labels), ms=12,
                mew=3, label=f"answer: {answer.label}")  # fmt: skip
    ax.set_axis_off()
    ax.legend(loc="lower right", fontsize=7, framealpha=0.8)
    if path is not None:
        save_figure(fig, path)
    return fig


def write_plots(ev: Evaluation, out_dir: str | Path) -> list[Path]:
    """Figure 8, Figure 9 and the example images into ``out_dir``; the paths written."""
    out = Path(out_dir)
    paths = [out / "figure8_position_error.png"]
    figure8(ev, paths[-1])
    for m in ev.results:
        name = m.replace("/", "-")
        paths.append(out / f"figure9_per_object_{name}.png")
        figure9(ev, paths[-1], model=m)
    model = "nm" if "nm" in ev.results else next(iter(ev.results))
    for i, (img, row, answers) in enumerate(ev.examples):
        tx, ty = row.x * 320 / img.shape[1], row.y * 240 / img.shape[0]
        paths.append(out / f"example_{i:02d}.png")
        example_image(img, answers[model], (tx, ty), row.label, paths[-1])
    return paths
