"""Tables (CSV + markdown), plots in the style of Figures 16-19 and an HTML page for a
population study, with the seeds' numbers beside ours."""

from __future__ import annotations

import html
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from berenson.io import write_json, write_text

# The Paladyn seed's Table 3 (106 test images) and Table 4; Table 1 is ~94 / >=80 / ~94 %.
SEED_TABLE3 = {
    "P": {"mean_iterations": 78.4, "deviation": 30.7, "mean_min_iterations": 46.6, "successes": 66},
    "P1": {
        "mean_iterations": 78.6,
        "deviation": 30.5,
        "mean_min_iterations": 46.6,
        "successes": 66,
    },
    "P2": {
        "mean_iterations": 73.9,
        "deviation": 45.2,
        "mean_min_iterations": 20.5,
        "successes": 76,
    },
}
SEED_TABLE2 = {
    "P": {"mean_iterations": 82, "deviation": 47, "mean_min_iterations": 35},
    "P1": {"mean_iterations": 82, "deviation": 47, "mean_min_iterations": 35},
    "P2": {"mean_iterations": 85, "deviation": 57, "mean_min_iterations": 24},
}
SEED_MAD = {"n_trials": 76, "identical": 38, "p2_more": 24, "p1_more": 4, "equal": 10,
            "p2_only_success": 10, "fisher_p": "< 0.0001"}  # fmt: skip
POPS = ("P", "P1", "P2")
ROWS = (
    ("mean_iterations", "Mean of iterations"),
    ("deviation", "Deviation"),
    ("mean_min_iterations", "Mean of min of iterations"),
    ("successes", "Success (images where a robot matches)"),
    ("failures", "Fails"),
)


def clean_json(obj: Any) -> Any:
    """Replace non-finite floats (inf odds ratios, NaN rates) by None so the JSON is valid."""
    if isinstance(obj, dict):
        return {k: clean_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [clean_json(v) for v in obj]
    if isinstance(obj, float | np.floating) and not math.isfinite(float(obj)):
        return None
    return obj


def format_number(v: Any, digits: int = 1) -> str:
    """A table cell: integers as they are, floats with ``digits`` decimals, None/NaN as -."""
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return "-"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A markdown table; numbers printed with one decimal (integers as they are)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += [
        "| " + " | ".join(format_number(c) if not isinstance(c, str) else c for c in r) + " |"
        for r in rows
    ]
    return "\n".join(lines) + "\n"


def _csv(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows([["" if c is None else c for c in r] for r in rows])
    return buf.getvalue()


def summary_rows(out: dict[str, Any]) -> tuple[list[str], list[list[Any]]]:
    """Tables 2-4 with the seed's Table 3/4 beside ours (its Table 2, the first test of 18
    images, when ``out["seed_table"] == "table2"``; it gives no success count: "-")."""
    before = out.get("before_t2", {})
    same = [p for p in ("P1", "P2") if p in before]  # the same robots after T1 only
    first = out.get("seed_table") == "table2"
    n_seed = 18 if first else 106
    header = ["measure", *[f"{p} (ours)" for p in POPS], *[f"{p} robots after T1 (ours)" for p in same],
              *[f"{p} (seed, {n_seed} img)" for p in POPS]]  # fmt: skip
    rows = []
    eps = out["params"]
    rows.append(["eps1", eps["eps1_t1"], eps["eps1_t2"], eps["eps1_t2"],
                 *[eps["eps1_t1"]] * len(same), 0.3, 0.6, 0.6])  # fmt: skip
    for key, name in ROWS:
        ours = [out["populations"][p][key] for p in POPS]
        ours_before = [before[p].get(key) for p in same]
        if first:
            seed = [SEED_TABLE2[p].get(key, "-") for p in POPS]
        else:
            seed = [SEED_TABLE3[p].get(key, 106 - SEED_TABLE3[p]["successes"]) for p in POPS]
        rows.append([name, *ours, *ours_before, *seed])
    return header, rows


def table1_rows(out: dict[str, Any]) -> tuple[list[str], list[list[Any]]]:
    """Table 1: each P2 robot's lab recognition before/after its museum day (and P1's)."""
    header = ["robot", "role", "day", "T2 images", "T1/lab %", "T2/learned %", "T2/lab %"]
    rows = []
    for r in out["table1"]:
        pct = [
            None if v is None else 100.0 * v for v in (r["t1_lab"], r["t2_learned"], r["t2_lab"])
        ]
        rows.append([f"R{r['robot']}", r["role"], r["day"], r["n_t2"], *pct])
    return header, rows


def mad_rows(out: dict[str, Any]) -> tuple[list[str], list[list[Any]]]:
    """The MAD comparison (section 6.3.2) with the seed's counts."""
    m = out["mad_comparison"]
    keys = ("n_trials", "identical", "p2_more", "p1_more", "equal", "p2_only_success", "fisher_p")
    names = ("images where P1 or P2 matches (N)", "identical answers", "MAD P2 > MAD P1",
             "MAD P1 > MAD P2", "equal MAD, different answers", "only P2 matches",
             "Fisher's exact p")  # fmt: skip
    rows = [
        [n, m[k] if k != "fisher_p" else f"{m[k]:.3g}", SEED_MAD[k]]
        for k, n in zip(keys, names, strict=True)
    ]
    return ["comparison", "ours", "seed"], rows


def write_report(
    out: dict[str, Any], mats: dict[str, Any], folder: str | os.PathLike[str]
) -> dict[str, Path]:
    """Write results.json, the tables (CSV + markdown), per-image iterations, the plots and
    an HTML page into ``folder``; returns what was written.

    ``mats``: each population's (robots, images) raw iterations, or its per-image statistics
    (:class:`~berenson.experiments.population.stream.ImageStats`) from a streamed analysis,
    which wrote the ``iterations_*.csv`` files itself as it read the robots.
    """
    f = Path(folder)
    written: dict[str, Path] = {}
    write_json(f / "results.json", clean_json(out))
    written["json"] = f / "results.json"
    md = [
        f"# Population study ({out['study']}, {out['n_robots']} robots, {out['n_test_images']} test images)\n"
    ]
    for name, fn, title in (
        ("summary", summary_rows, f"Tables 2-4: iterations of matching (cap {out['cap']})"),
        ("table1", table1_rows, "Table 1: recognition before and after the second learning"),
        ("mad", mad_rows, "MAD comparison of P1 and P2 and Fisher's exact test"),
    ):
        header, rows = fn(out)
        write_text(f / f"{name}.csv", _csv(header, rows))
        written[name] = f / f"{name}.csv"
        md.append(f"## {title}\n\n{markdown_table(header, rows)}")
    lab = out["lab_recognition"]
    if lab["before"] is not None:
        md.append(
            f"P2 lab recognition: {100 * lab['before']:.1f} % before, {100 * lab['after']:.1f} % "
            f"after (largest change of one robot {100 * lab['max_change']:.1f} points); "
            f"museum images learned: {100 * lab['museum_learned']:.1f} %. Seed: ~94 %, >= 80 %, ~94 %.\n"
        )
    md.append(
        f"P1 robots answering exactly as before their second lab learning: "
        f"{out['p1_robots_unchanged']} of {out['populations']['P1']['n_robots']} "
        f"(same iteration on {100 * out['p1_same_answer_fraction']:.1f} % of robot-images).\n"
    )
    write_text(f / "tables.md", "\n".join(md))
    written["markdown"] = f / "tables.md"
    cap = out["cap"]
    for pop, m in mats.items():
        if not isinstance(m, np.ndarray):
            continue  # statistics of a streamed run: its iterations CSVs are written
        header = ["robot", *[f"img{j}" for j in range(m.shape[1])]]
        rows = [[i, *row.tolist()] for i, row in enumerate(m)]
        write_text(f / f"iterations_{pop}.csv", _csv(header, rows))
    written.update(write_figures(mats, cap, f))
    write_text(f / "report.html", _html("\n".join(md), written))
    written["html"] = f / "report.html"
    return written


def write_figures(mats: dict[str, Any], cap: int, folder: Path) -> dict[str, Path]:
    """Write :func:`plot_mean_iterations`, :func:`plot_min_iterations` and :func:`plot_mad`
    into ``folder``; their paths."""
    folder = Path(folder)
    out = {"fig_mean": folder / "fig_mean_iterations.png",
           "fig_min": folder / "fig_min_iterations.png", "fig_mad": folder / "fig_mad.png"}  # fmt: skip
    plot_mean_iterations(mats, cap, out["fig_mean"])
    plot_min_iterations(mats, cap, out["fig_min"])
    plot_mad(mats, cap, out["fig_mad"])
    return out


_POP_COLOURS = {"P": "#7f7f7f", "P1": "#1f4fe0", "P2": "#e41a1c"}


def _per_image(mats: dict[str, Any], cap: int) -> dict[str, Any]:
    """Each population's per-image statistics: given (ImageStats), or of its matrix."""
    from berenson.experiments.population.stream import ImageStats

    return {p: m if isinstance(m, ImageStats) else ImageStats.from_matrix(m, cap)
            for p, m in mats.items()}  # fmt: skip


def plot_mean_iterations(mats: dict[str, Any], cap: int,
                         path: str | os.PathLike[str] | None = None, *,
                         ax: Any | None = None) -> Any:  # fmt: skip
    """Figures 16/18: mean of the per-image average iteration per population, with the
    table's deviation as error bar, on ``ax`` if given; the figure (saved if ``path``)."""
    from berenson.plotting import figure_axes, save_figure

    its = _per_image(mats, cap)
    fig, ax = figure_axes(ax, figsize=(4.5, 3.5))
    # bar: mean over images of the robots' average; error bar: the table's "Deviation"
    # (mean over images of the SD across robots), the diversity the seed compares
    means = [its[p].mean.mean() for p in POPS]
    devs = [its[p].sd.mean() for p in POPS]
    ax.bar(POPS, means, yerr=devs, color=[_POP_COLOURS[p] for p in POPS], capsize=6)
    ax.set_ylabel("iteration of matching")
    ax.set_title("Mean iteration and deviation (cf. Fig. 16/18)")
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_min_iterations(mats: dict[str, Any], cap: int,
                        path: str | os.PathLike[str] | None = None, *,
                        ax: Any | None = None) -> Any:  # fmt: skip
    """Figures 17/19: mean of the per-image minimum iteration per population, on ``ax`` if
    given; the figure (saved if ``path``)."""
    from berenson.plotting import figure_axes, save_figure

    its = _per_image(mats, cap)
    fig, ax = figure_axes(ax, figsize=(4.5, 3.5))
    ax.bar(POPS, [its[p].minimum.mean() for p in POPS], color=[_POP_COLOURS[p] for p in POPS])
    ax.set_ylabel("mean of per-image minimum iteration")
    ax.set_title("Mean of the minimum iteration (cf. Fig. 17/19)")
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_mad(mats: dict[str, Any], cap: int, path: str | os.PathLike[str] | None = None,
             *, ax: Any | None = None) -> Any:  # fmt: skip
    """Per-image MAD of P1 against P2 (the diversity per test image), on ``ax`` if given;
    the figure (saved if ``path``)."""
    from berenson.plotting import figure_axes, save_figure

    its = _per_image(mats, cap)
    fig, ax = figure_axes(ax, figsize=(4.5, 4))
    m1, m2 = its["P1"].mad, its["P2"].mad
    ax.scatter(m1, m2, s=14, color="#333333")
    top = max(float(np.max(m1, initial=0)), float(np.max(m2, initial=0)), 1.0)
    ax.plot([0, top], [0, top], color="#999999", lw=1)
    ax.set_xlabel("MAD of P1 (per image)")
    ax.set_ylabel("MAD of P2 (per image)")
    ax.set_title("Diversity per test image")
    if path is not None:
        save_figure(fig, path)
    return fig


def _html(markdown: str, files: dict[str, Path]) -> str:
    body = html.escape(markdown)
    imgs = "".join(
        f'<img src="{html.escape(p.name)}" style="max-width:32%">'
        for k, p in files.items()
        if k.startswith("fig_")
    )
    return (
        "<!doctype html><meta charset='utf-8'><title>Berenson population study</title>"
        f"<pre style='font-family:monospace'>{body}</pre><div>{imgs}</div>\n"
    )
