"""The museum-visit report: map, timeline, snapshots (PNG), summary.json and index.html."""

from __future__ import annotations

import html
import math
from pathlib import Path
from typing import Any

import numpy as np

from berenson.body.head import EXPRESSIONS
from berenson.experiments.visit.run import VisitResult
from berenson.io import write_image, write_json, write_text

#: Value colours (RGB): red positive, blue negative, yellow neutral, pink surprise.
VALUE_RGB = {
    "positive": (220, 30, 30),
    "negative": (30, 60, 220),
    "neutral": (230, 200, 0),
    "surprise": (240, 100, 200),
}
EXPRESSION_VALUE = {
    "joy": "positive",
    "sadness": "negative",
    "neutral": "neutral",
    "surprise": "surprise",
}


def plot_timeline(result: VisitResult, path: str | Path | None = None, *,
                  fig: Any | None = None) -> Any:  # fmt: skip
    """The visit over time in three panels: the face's expression, the heading field's
    activity with the robot's heading, and the motor commands with the route phase. Drawn
    into ``fig`` (a ``Figure`` or ``SubFigure``) if given, else a new figure laid out tight;
    the figure (saved as PNG if ``path``)."""
    from matplotlib.colors import ListedColormap

    from berenson.plotting import figure_or_new, save_figure

    tl = result.timeline
    t = tl["t_s"]
    own = fig is None
    fig = figure_or_new(fig, figsize=(10, 6.5))
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [1, 3, 1.2]})
    cols = [np.array(VALUE_RGB[EXPRESSION_VALUE[e]]) / 255 for e in EXPRESSIONS]
    ex = np.asarray(tl["expression"])[None, :]
    if t.size:
        axes[0].imshow(
            ex,
            aspect="auto",
            cmap=ListedColormap(cols),
            vmin=-0.5,
            vmax=3.5,
            extent=(t[0], t[-1] + 0.1, 0, 1),
        )
    axes[0].set_yticks([])
    axes[0].set_title(
        "face: joy (red), sadness (blue), neutral (yellow), surprise (pink)", fontsize=9
    )
    act = np.asarray(tl["activity"])
    if act.size:
        axes[1].imshow(
            act.T,
            aspect="auto",
            origin="lower",
            cmap="magma",
            extent=(t[0], t[-1] + 0.1, -180, 180),
        )
        axes[1].plot(
            t,
            np.degrees(tl["heading_rad"]),
            ".",
            color="cyan",
            markersize=1.5,
            label="robot heading",
        )
        axes[1].legend(loc="upper right", fontsize=7)
    axes[1].set_ylabel("field heading (deg)")
    axes[1].set_title("heading-field activity g(u)", fontsize=9)
    axes[2].plot(t, tl["linear_m_s"], label="linear m/s")
    axes[2].plot(t, tl["angular_rad_s"], label="angular rad/s")
    route = np.asarray(tl["phase"]) == "route"
    axes[2].fill_between(t, -1, 1, where=route, color="0.85", step="post", label="route phase")
    axes[2].set_ylim(-1.05, 1.05)
    axes[2].legend(loc="upper right", fontsize=7, ncol=3)
    axes[2].set_xlabel("simulated time (s)")
    if own:
        fig.tight_layout()
    if path is not None:
        save_figure(fig, path, dpi=90, bbox_inches=None)
    return fig


def _snapshot_image(snap: dict[str, Any]) -> np.ndarray:
    import cv2

    from berenson.body.face import draw_face

    img = cv2.cvtColor(snap["image"], cv2.COLOR_GRAY2RGB)
    for (x, y), lab in zip(snap["points"], snap["point_labels"], strict=False):
        col = VALUE_RGB.get(lab or "", (160, 160, 160))
        cv2.circle(img, (int(x), int(y)), 6, col, 2, cv2.LINE_AA)
    if snap["winner"] is not None:
        x, y = snap["winner"]
        col = VALUE_RGB.get(snap["label"] or "", (255, 255, 255))
        cv2.drawMarker(img, (int(x), int(y)), col, cv2.MARKER_CROSS, 22, 3)
    face = draw_face(snap["face_us"], size_px=img.shape[0])
    return np.concatenate([img, face], axis=1)


#: Columns of ``timeline.csv`` (one row per 10 Hz motor tick: true pose, face, behaviour).
TIMELINE_COLUMNS = ("t_s", "x_m", "y_m", "heading_rad", "expression", "phase", "linear_m_s",
                    "angular_rad_s", "habituating")  # fmt: skip


def write_timeline_csv(result: VisitResult, path: Path) -> Path:
    """The visit's timeline as CSV, so that simulated observers (or people) can watch it again
    (``observers.observe`` takes these columns)."""
    import csv
    import io

    tl = result.timeline
    n = len(tl["t_s"])
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(TIMELINE_COLUMNS)
    for i in range(n):
        w.writerow([
            f"{tl['t_s'][i]:.2f}", f"{tl['x_m'][i]:.4f}", f"{tl['y_m'][i]:.4f}",
            f"{tl['heading_rad'][i]:.5f}", EXPRESSIONS[int(tl["expression"][i])], tl["phase"][i],
            f"{tl['linear_m_s'][i]:.4f}", f"{tl['angular_rad_s'][i]:.4f}", int(bool(tl["habituating"][i])),
        ])  # fmt: skip
    write_text(path, buf.getvalue())
    return path


def write_report(result: VisitResult, out_dir: str | Path) -> dict[str, Path]:
    """Write summary.json, map.png, timeline.png, snapshot_*.png and index.html under ``out_dir``."""
    out = Path(out_dir)
    files = {
        "summary": out / "summary.json",
        "map": out / "map.png",
        "timeline": out / "timeline.png",
    }
    write_json(files["summary"], result.summary)
    files["timeline_csv"] = write_timeline_csv(result, out / "timeline.csv")
    from berenson.experiments.visit.tables import write_map

    write_map(result, files["map"])
    plot_timeline(result, files["timeline"])
    snaps = []
    for k, s in enumerate(result.snapshots):
        p = out / f"snapshot_{k}.png"
        write_image(p, np.ascontiguousarray(_snapshot_image(s)[..., ::-1]))
        snaps.append((p.name, s))
    from berenson.body.face import draw_face
    from berenson.body.head import DOFS, pose_us

    faces = [draw_face(dict(zip(DOFS, pose_us(e), strict=True)), size_px=120) for e in EXPRESSIONS]
    files["faces"] = out / "faces.png"
    write_image(files["faces"], np.ascontiguousarray(np.concatenate(faces, axis=1)[..., ::-1]))
    files["html"] = out / "index.html"
    write_text(files["html"], _html(result, snaps))
    return files


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "n/a" if math.isnan(v) else f"{v:.3g}"
    return html.escape(str(v))


def _html(result: VisitResult, snaps: list[tuple[str, dict[str, Any]]]) -> str:
    from berenson.experiments.visit.tables import html_table, readability_html, summary_rows

    s = result.summary
    rows = html_table(["figure", "value", "what it means"], summary_rows(s))
    names = {a.id: a.name for a in result.museum.artworks}
    readable = (
        readability_html(s["readability"], result.taught, names) if "readability" in s else ""
    )
    near = "".join(
        f"<tr><td>{html.escape(names.get(a, a))}</td><td style='color:rgb{VALUE_RGB[result.taught.get(a, 'neutral')]}'>"
        f"{html.escape(result.taught.get(a, '-'))}</td><td style='color:rgb{VALUE_RGB[result.learned.get(a, 'neutral')]}'>"
        f"{html.escape(result.learned.get(a, '-'))}</td><td>{v:.1f}</td></tr>"
        for a, v in sorted(s["time_near_s"].items(), key=lambda kv: -kv[1])
    )
    shots = "".join(
        f"<figure><img src='{n}'><figcaption>t = {sn['t_s']:.1f} s, winner {html.escape(str(sn['label']))}, "
        f"face {html.escape(sn['expression'])}</figcaption></figure>"
        for n, sn in snaps
    )
    msgs = "".join(f"<li>{html.escape(m)}</li>" for m in s.get("head_messages", []))
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>Berenson visits the museum</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 8px;text-align:left}} figure{{display:inline-block;margin:6px}}
img{{max-width:100%}}</style></head><body>
<h1>Berenson visits the museum</h1>
<p>Teaching phase: a visitor judged every artwork; the robot was centred on it and learned
{s["taught_views"]} views. Visiting phase: {s["visit_s"]:.0f} simulated seconds alone.</p>
<h2>Summary</h2>{rows}{"<ul>" + msgs + "</ul>" if msgs else ""}
<h2>Is the robot readable? (RO-MAN 2017 Table V)</h2>{readable}
<h2>Trajectory</h2><p>Artworks coloured by the value the robot learned (red liked, blue
disliked, yellow neutral); the dot in front of each is the taught value. Legend below the
plan.</p><img src="map.png">
{_video_html(s.get("video"))}<h2>Timeline</h2><img src="timeline.png">
<p>The head's four expressions (joy, sadness, neutral, surprise), drawn from their servo poses:</p>
<img src="faces.png">
<h2>Camera snapshots</h2><p>Focus points in the colour of their value; cross: the winner.</p>{shots}
<h2>Time near each artwork (within {s.get("near_m", 2.0)} m, facing it)</h2>
<table><tr><th>artwork</th><th>taught value</th><th>learned value</th><th>time near it (s)</th></tr>{near}</table>
<p>Raw numbers: <a href="summary.json">summary.json</a>.</p></body></html>
"""


def _video_html(name: str | None) -> str:
    if not name:
        return ""
    n = html.escape(name)
    media = f"<img src='{n}'>" if n.endswith(".gif") else f"<video controls src='{n}'></video>"
    return (f"<h2>Video</h2><p>Camera with focus points, heading field and map, one frame per "
            f"simulated second: {media} (<a href='{n}'>{n}</a>)</p>")  # fmt: skip


#: Column headers of the per-seed table in words with units.
SEED_COLUMN_WORDS = {
    "seed": "seed", "rooms_reached_share": "share of rooms reached",
    "approach_ratio": "approach ratio", "time_near_liked_s": "near liked (s)",
    "time_near_disliked_s": "near disliked (s)", "time_near_neutral_s": "near neutral (s)",
    "expression_agreement": "face agreement", "agreement_frames": "moments filled by an artwork",
    "collisions": "collisions", "distance_m": "distance (m)",
    "observations": "visitors' marks", "observations_right": "marks right",
    "learned_agrees_with_taught": "artworks learned as taught",
    "realtime_factor_cpu": "speed (x real time, CPU)",
    "meets_every_aim": "meets every aim",
}  # fmt: skip


def write_seeds_report(agg: dict[str, Any], out_dir: str | Path) -> dict[str, Path]:
    """Write seeds.json, seeds.csv, seeds.png and seeds.html for :func:`summarise_visits`
    (each seed's own report is in ``seed_<N>/``)."""
    import csv
    import io

    from berenson.experiments.visit.run import SEED_COLUMNS

    out = Path(out_dir)
    files = {"json": out / "seeds.json", "csv": out / "seeds.csv", "png": out / "seeds.png", "html": out / "seeds.html"}  # fmt: skip
    write_json(files["json"], agg)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(SEED_COLUMNS), lineterminator="\n")
    w.writeheader()
    for r in agg["per_seed"]:
        w.writerow({k: ("" if r[k] is None else r[k]) for k in SEED_COLUMNS})
    write_text(files["csv"], buf.getvalue())

    rows = agg["per_seed"]
    plot_seeds(agg, files["png"])

    head = "".join(f"<th>{html.escape(SEED_COLUMN_WORDS.get(k, k))}</th>" for k in SEED_COLUMNS)
    body = "".join(
        "<tr>" + "".join(
            f"<td><a href='seed_{r['seed']}/index.html'>{r['seed']}</a></td>" if k == "seed" else f"<td>{_fmt(r[k])}</td>"
            for k in SEED_COLUMNS
        ) + "</tr>"
        for r in rows
    )  # fmt: skip
    from berenson.experiments.visit.tables import html_table, table5_header, table5_rows

    n = len(rows)
    pooled = html_table(["figure", "value", "what it means"], [
        ("visits reaching every room", f"{agg.get('visits_reaching_every_room', 'n/a')} of {n}", ""),
        ("visits meeting every aim", f"{agg['visits_meeting_every_aim']} of {n} (rate 95 % interval "
         "{:.2f}-{:.2f}, Wilson)".format(*agg["every_aim_rate_ci95"]), agg["aims"]),
        ("approach ratio, pooled", _fmt(agg["approach_ratio_pooled"]), agg.get("approach_ratio_definition", "")),
        ("approach ratio, median / lowest", f"{_fmt(agg['approach_ratio_median'])} / {_fmt(agg['approach_ratio_min'])}", "over the visits"),
        ("time near liked / disliked artworks", f"{agg['time_near_liked_s']:.0f} s / {agg['time_near_disliked_s']:.0f} s", "all visits together"),
        ("face agreement, pooled", _fmt(agg["expression_agreement_pooled"]),
         f"share of the {agg['agreement_frames']} moments filled by an artwork at which the face showed its taught value"),
        ("collisions", str(agg["collisions"]), "all visits together"),
        ("distance walked", f"{agg['distance_m']:.0f} m", "all visits together"),
        ("simulated visitors' marks right", f"{agg.get('observations_right', 'n/a')} of {agg.get('observations', 'n/a')}", ""),
    ])  # fmt: skip
    if "table5" in agg:
        pooled += "<h2>Readability (RO-MAN 2017 Table V), all visits</h2>" + html_table(
            table5_header(True), table5_rows(agg["table5"])
        )
    write_text(
        files["html"],
        f"""<!doctype html><html><head><meta charset="utf-8"><title>Berenson: {len(rows)} visits</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 8px;text-align:left}} img{{max-width:100%}}</style></head><body>
<h1>Berenson visits the museum: {len(rows)} seeds</h1>
<p>Each seed draws the visitors' judgements, the teaching and the visit anew. Pooled figures add
the seconds and the frames of every visit.</p>
<h2>Pooled</h2>{pooled}
<h2>Per seed</h2><img src="seeds.png"><table><tr>{head}</tr>{body}</table>
<p>Raw numbers: <a href="seeds.json">seeds.json</a>, <a href="seeds.csv">seeds.csv</a>.</p></body></html>
""",
    )
    return files


def plot_seeds(agg: dict[str, Any], path: str | Path | None = None, *,
               fig: Any | None = None) -> Any:  # fmt: skip
    """Per seed of :func:`summarise_visits`: time near liked and disliked artworks (left) and
    the face's agreement with the taught value (right). Drawn into ``fig`` (a ``Figure`` or
    ``SubFigure``) if given, else a new figure laid out tight; the figure (saved if ``path``)."""
    from berenson.plotting import VALUE_COLOURS, figure_or_new, save_figure

    rows = agg["per_seed"]
    x = np.arange(len(rows))
    own = fig is None
    fig = figure_or_new(fig, figsize=(10, 3.4))
    a1, a2 = fig.subplots(1, 2)
    a1.bar(
        x - 0.2,
        [r["time_near_liked_s"] for r in rows],
        0.4,
        color=VALUE_COLOURS["positive"],
        label="near liked",
    )
    a1.bar(
        x + 0.2,
        [r["time_near_disliked_s"] for r in rows],
        0.4,
        color=VALUE_COLOURS["negative"],
        label="near disliked",
    )
    a1.set_xticks(x, [str(r["seed"]) for r in rows])
    a1.set_xlabel("seed")
    a1.set_ylabel("seconds within 2 m, facing")
    a1.legend()
    agree = [
        np.nan if r["expression_agreement"] is None else r["expression_agreement"] for r in rows
    ]
    a2.bar(x, agree, 0.6, color="#4daf4a")
    for i, r in enumerate(rows):
        a2.text(i, 0.02, str(r["agreement_frames"]), ha="center", va="bottom", fontsize=8)
    a2.set_xticks(x, [str(r["seed"]) for r in rows])
    a2.set_ylim(0, 1.05)
    a2.set_xlabel("seed (number: frames filled by an artwork)")
    a2.set_ylabel("face agrees with taught value")
    if own:
        fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig
