"""The visit report's readable parts: the map with a legend, and the HTML tables in words.

The map is drawn with matplotlib's object API (a ``Figure`` of its own, no backend switch):
its size follows the museum's aspect and its labels keep their point size, so they stay
legible whatever the museum's size. Every table row names its figure in words with its unit.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from berenson.experiments.visit.observers import SEEDS_TABLE5
from berenson.plotting import VALUE_COLOURS


def map_figure(
    museum: Any,
    *,
    trajectory: np.ndarray | None,
    learned: dict[str, str],
    taught: dict[str, str],
    observers: np.ndarray | None = None,
    width_in: float = 11.0,
    ax: Any | None = None,
    path: str | Path | None = None,
) -> Any:
    """The museum seen from above: rooms (named), walls, route, artworks in the colour of the
    value the robot learned with a dot for the taught one and their names, the robot's path,
    start and end, where the simulated visitors stood; a legend below the plan.

    Drawn on ``ax`` if given (its figure's size and layout left to the caller), else on a new
    figure ``width_in`` wide laid out tight; returns the figure, saved as PNG if ``path``."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon

    from berenson.plotting import figure_axes, save_figure

    lo, hi = museum.outline.min(axis=0), museum.outline.max(axis=0)
    w, h = max(hi[0] - lo[0], 1e-6), max(hi[1] - lo[1], 1e-6)
    own = ax is None
    fig, ax = figure_axes(ax, figsize=(width_in, max(2.5, min(width_in * h / w, 14.0)) + 1.2))
    for r in museum.rooms:
        ax.add_patch(Polygon(r.polygon, closed=True, facecolor="#f3f1ea", edgecolor="none"))
        c = r.polygon.mean(axis=0)
        ax.text(c[0], hi[1] - 0.03 * h, r.name, ha="center", va="top", fontsize=10,
                color="#777", style="italic")  # fmt: skip
    for o in museum.obstacles:
        ax.add_patch(Polygon(o.polygon, closed=True, facecolor="#999", edgecolor="none"))
    walls = np.asarray(museum.walls).reshape(-1, 4)
    for x1, y1, x2, y2 in walls:
        ax.plot([x1, x2], [y1, y2], color="#333", lw=2.5, solid_capstyle="butt")
    if len(museum.route):
        r = np.vstack([museum.route, museum.route[:1]])
        ax.plot(r[:, 0], r[:, 1], "--", color="#7aa6c2", lw=0.9)
    if trajectory is not None and len(trajectory) > 1:
        tr = np.asarray(trajectory)
        ax.plot(tr[:, 0], tr[:, 1], color="#2ca02c", lw=1.4, alpha=0.85)
        ax.plot(*tr[0, :2], "o", color="#2ca02c", ms=8)
        ax.plot(*tr[-1, :2], "o", mfc="none", mec="black", ms=9, mew=2)
    if observers is not None and len(observers):
        ax.plot(observers[:, 0], observers[:, 1], "^", color="#8c564b", ms=5, alpha=0.8)
    size = math.hypot(w, h)
    for a in museum.artworks:
        col = VALUE_COLOURS.get(learned.get(a.id, "neutral"), VALUE_COLOURS["neutral"])
        if a.footprint is not None:
            ax.add_patch(Polygon(a.footprint, closed=True, facecolor="#e3d5e8", edgecolor="none"))
        ax.plot(a.face[[0, 2]], a.face[[1, 3]], color=col, lw=5, solid_capstyle="butt")
        t = taught.get(a.id)
        dot = a.centre_xy + 0.012 * size * a.normal
        if t in VALUE_COLOURS:
            ax.plot(*dot, "o", color=VALUE_COLOURS[t], ms=5, mec="white", mew=0.6)
        lab = a.centre_xy + 0.035 * size * a.normal
        ha = "left" if a.normal[0] > 0.5 else "right" if a.normal[0] < -0.5 else "center"
        va = "bottom" if a.normal[1] > 0.5 else "top" if a.normal[1] < -0.5 else "center"
        ax.text(lab[0], lab[1], a.name, fontsize=7, ha=ha, va=va, color="#222",
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7})  # fmt: skip
    ax.set_xlim(lo[0] - 0.02 * w, hi[0] + 0.02 * w)
    ax.set_ylim(lo[1] - 0.02 * h, hi[1] + 0.02 * h)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    handles = [
        Line2D([], [], color=VALUE_COLOURS["positive"], lw=5, label="artwork learned as liked"),
        Line2D([], [], color=VALUE_COLOURS["negative"], lw=5, label="learned as disliked"),
        Line2D([], [], color=VALUE_COLOURS["neutral"], lw=5, label="learned as neutral"),
        Line2D([], [], marker="o", ls="", color="#555", label="dot: value taught (same colours)"),
        Line2D([], [], color="#2ca02c", lw=1.4, label="robot's path"),
        Line2D([], [], marker="o", ls="", color="#2ca02c", ms=8, label="start"),
        Line2D([], [], marker="o", ls="", mfc="none", mec="black", ms=9, mew=2, label="end"),
        Line2D([], [], ls="--", color="#7aa6c2", label="route"),
        Line2D([], [], color="#333", lw=2.5, label="wall"),
    ]
    if observers is not None and len(observers):
        handles.append(Line2D([], [], marker="^", ls="", color="#8c564b",
                              label="simulated visitor (where it stood)"))  # fmt: skip
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=4,
              fontsize=8, frameon=False)  # fmt: skip
    if own:
        fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_map(result: Any, path: str | Path | None = None, *, ax: Any | None = None) -> Any:
    """:func:`map_figure` of a visit's result (where the simulated visitors stood included),
    on ``ax`` if given; the figure (saved as PNG if ``path``)."""
    rd = result.summary.get("readability", {})
    obs = rd.get("positions_m")
    return map_figure(result.museum, trajectory=result.trajectory, learned=result.learned,
                      taught=result.taught,
                      observers=None if obs is None else np.asarray(obs, dtype=float),
                      ax=ax, path=path)  # fmt: skip


def write_map(result: Any, path: Path) -> Path:
    """``map.png`` of a visit (see :func:`map_figure`); the path."""
    plot_map(result, path)
    return path


# ------------------------------------------------------------------------------- tables


def _num(v: Any, fmt: str = "{:.2f}") -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    return fmt.format(v)


def _pct(v: Any) -> str:
    return "n/a" if v is None else f"{100 * v:.1f} %"


def html_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """An HTML table (cells already formatted; escaped here)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def summary_rows(s: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(figure in words, value with unit, what it means) for one visit's summary."""
    near = f"within {s.get('near_m', 2.0):g} m, facing it"
    rows = [
        ("visit length", f"{s['visit_s']:.0f} s", "simulated time the robot walked alone"),
        ("rooms reached", f"{len(s.get('rooms_reached', []))} of {len(s.get('rooms', []))}",
         ", ".join(s.get("rooms_reached", [])) or "none"),
        ("distance walked", f"{s['distance_m']:.1f} m", "length of the true path"),
        ("collisions", str(s["collisions"]), "simulation steps with the body blocked"),
        ("time near liked artworks", f"{s['time_near_liked_s']:.0f} s", near + " (taught liked)"),
        ("time near disliked artworks", f"{s['time_near_disliked_s']:.0f} s", near + " (taught disliked)"),
        ("time near neutral artworks", f"{s.get('time_near_neutral_s', 0.0):.0f} s",
         near + " (learned as neither)"),
        ("approach ratio", _num(s["approach_ratio"]), s.get("approach_ratio_definition", "")),
        ("face agreement", _pct(s["expression_agreement"]),
         f"share of the {s['agreement_frames']} moments (5 a second) when an artwork filled the "
         f"view at which the face showed its taught value"),
        ("artworks learned as taught", _pct(s["learned_agrees_with_taught"]),
         "the robot's answer seen centred from 2 m equals the visitor's judgement"),
        ("face agreement, against what it learned", _pct(s["expression_agreement_learned"]),
         "the same against the learned values (separates the loop from recognition errors)"),
        ("approach ratio, against what it learned", _num(s["approach_ratio_learned"]), ""),
        ("stops in front of liked artworks", str(s.get("habituation_stops", 0)),
         "habituation " + ("on" if s.get("habituation") else "off")
         + f"; {s.get('habituation_releases', 0)} ended early, the view no longer liked"),
        ("turns clear of a contact", str(s.get("unblocks", 0)),
         "times the robot stood still against something at its shoulder and turned clear"),
        ("behaviours switched off", ", ".join(s.get("behaviours_off", [])) or "none", ""),
        ("brain read-out", str(s.get("brain_model", "nm")).upper(), "NM: normalisation + competition; OM: old model"),
        ("head", str(s["head"]), ""),
        ("speed", f"{s['realtime_factor']:.1f} x real time", "simulated seconds per wall-clock second"),
    ]  # fmt: skip
    return rows


def table5_rows(t5: dict[str, dict[str, Any]]) -> list[list[str]]:
    """Table V rows, ours beside the seeds' (with the spread over visits when pooled)."""
    out = []
    for key, name in (("few", "mentioned 1-2 times"), ("often", "mentioned 3 times or more")):
        r, sd = t5[key], SEEDS_TABLE5[key]
        spread = ""
        if r.get("rate_mean") is not None:
            dev = "" if r.get("rate_sd") is None else f" +- {r['rate_sd']:.2f}"
            spread = f"{r['rate_mean']:.2f}{dev} ({r['rate_min']:.2f}-{r['rate_max']:.2f})"
        out.append([name, str(r["objects"]), str(r["right"]), str(r["observations"]),
                    _num(r["rate"]), *([spread] if "rate_mean" in r else []),
                    f"{sd['objects']}", f"{sd['right']} / {sd['observations']}", f"{sd['rate']:.2f}"])  # fmt: skip
    return out


def table5_header(pooled: bool) -> list[str]:
    return ["objects", "number of objects", "right", "observations", "rate (right / observations)",
            *(["rate per visit: mean +- sd (range)"] if pooled else []),
            "seeds: objects", "seeds: right / observations", "seeds: rate"]  # fmt: skip


def readability_html(rd: dict[str, Any], taught: dict[str, str], names: dict[str, str]) -> str:
    """The observers' section of a visit report: Table V and the marks per artwork."""
    p = rd["params"]
    per = rd["per_object"]
    rows = [[names.get(a, a), taught.get(a, "-"), str(d["mentioned"]), str(d["right"])]
            for a, d in sorted(per.items(), key=lambda kv: -kv[1]["mentioned"])]  # fmt: skip
    return (
        f"<p>{p['n_observers']} simulated visitors each came upon the robot, stood "
        f"{p['stand_min_m']:g}-{p['stand_max_m']:g} m from it and watched it for {p['watch_s']:.0f} s "
        f"({100 * p['attentive_share']:.0f} % attentive, the others looking {100 * p['glance_share']:.0f} % "
        f"of the time); they mark an artwork the robot looked at (within {p['near_m']:g} m) for "
        f"{p['notice_s']:g} s, and read its taste from the face and from approach versus turning "
        f"away. {rd['right']} of {rd['observations']} marks were right ({_pct(rd['rate'])}).</p>"
        + html_table(table5_header(False), table5_rows(rd["table5"]))
        + "<h3>Marks per artwork</h3>"
        + html_table(["artwork", "taught value", "times mentioned", "times right"], rows)
    )
