"""The visit's figures in words, with their units (``berenson demo``'s printed summary).

Every figure is named and comes with its unit or its meaning, so a reader who never saw the
code can tell what a number says (issue 13: "no bare numbers").
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from berenson.experiments.visit.observers import SEEDS_TABLE5
from berenson.experiments.visit.run import AIM_APPROACH_RATIO, AIM_FACE_AGREEMENT


def _pct(v: float | None, digits: int = 0) -> str:
    return "n/a" if v is None else f"{100 * v:.{digits}f} %"


def _rate(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.2f}"


def table5_lines(t5: dict[str, dict[str, Any]], *, indent: str = "  ") -> list[str]:
    """Table V, ours beside the seeds' (one line per group)."""
    out = []
    for key, what in (("few", "mentioned 1-2 times"), ("often", "mentioned 3 times or more")):
        r, s = t5[key], SEEDS_TABLE5[key]
        spread = ""
        if r.get("rate_mean") is not None:
            sd = "" if r.get("rate_sd") is None else f" +- {r['rate_sd']:.2f}"
            spread = (f"; over {r['visits']} visits {r['rate_mean']:.2f}{sd} "
                      f"(min {r['rate_min']:.2f}, max {r['rate_max']:.2f})")  # fmt: skip
        out.append(
            f"{indent}objects {what}: {r['objects']} objects, {r['right']} of {r['observations']} "
            f"observations right = {_rate(r['rate'])}{spread}  "
            f"[seeds: {s['objects']} objects, {s['right']}/{s['observations']} = {s['rate']:.2f}]"
        )
    return out


def visit_lines(result: Any) -> list[str]:
    """The summary of one visit, each figure in words with its unit."""
    s = result.summary
    taught = result.taught
    n_pos = sum(v == "positive" for v in taught.values())
    n_neg = sum(v == "negative" for v in taught.values())
    rooms = s["rooms"]
    rd = s["readability"]
    return [
        f"Berenson learned {s['taught_views']} camera views of {len(taught)} artworks "
        f"({n_pos} liked, {n_neg} disliked by its teacher), then visited alone for "
        f"{s['visit_s']:.0f} s ({s['visit_s'] / 60:.1f} simulated minutes).",
        f"  rooms reached: {len(s['rooms_reached'])} of {len(rooms)} "
        f"({', '.join(s['rooms_reached']) or 'none'}); walked {s['distance_m']:.1f} m; "
        f"collisions: {s['collisions']} (simulation steps with the body blocked)",
        f"  time near artworks (within {s['near_m']:g} m, facing them): liked {s['time_near_liked_s']:.0f} s, "
        f"disliked {s['time_near_disliked_s']:.0f} s, neutral (learned as neither) {s['time_near_neutral_s']:.0f} s; "
        f"stops in front of liked artworks: {s['habituation_stops']} "
        f"({s.get('habituation_releases', 0)} ended early); "
        f"turns clear of a contact: {s.get('unblocks', 0)}",
        f"  approach ratio: {s['approach_ratio']:.2f} (aim >= {AIM_APPROACH_RATIO:g}) = {s['approach_ratio_definition']}",
        f"  face agreement: {_pct(s['expression_agreement'])} (aim >= {100 * AIM_FACE_AGREEMENT:.0f} %) = share of "
        f"the {s['agreement_frames']} moments (5 per second) when an artwork filled >= {100 * s['fill_fraction']:.0f} % "
        f"of the view at which the face showed the taught value; head: {s['head']}",
        f"  against what it learned ({_pct(s['learned_agrees_with_taught'])} of artworks learned as taught): "
        f"face agreement {_pct(s['expression_agreement_learned'])}, approach ratio {s['approach_ratio_learned']:.2f}",
        f"  readability (RO-MAN Table V): {rd['params']['n_observers']} simulated visitors watched "
        f"{rd['params']['watch_s']:.0f} s each and marked {rd['observations']} objects, "
        f"{rd['right']} with the robot's taste right ({_pct(rd['rate'])})",
        *table5_lines(rd["table5"], indent="    "),
    ]


def seed_line(seed: int, s: dict[str, Any]) -> str:
    """One visit of ``demo --repeat`` in a line."""
    rd = s["readability"]
    return (
        f"seed {seed}: rooms {len(s['rooms_reached'])}/{len(s['rooms'])}, collisions {s['collisions']}, "
        f"approach ratio {s['approach_ratio']:.2f} (liked {s['time_near_liked_s']:.0f} s, disliked "
        f"{s['time_near_disliked_s']:.0f} s), face agreement {_pct(s['expression_agreement'])} of "
        f"{s['agreement_frames']} moments, visitors right {rd['right']}/{rd['observations']}"
    )


def pooled_lines(agg: dict[str, Any], summaries: Sequence[dict[str, Any]]) -> list[str]:
    """``demo --repeat``'s pooled figures, with the aims and how many visits meet them."""
    n = len(summaries)
    ok_ratio = sum(d["approach_ratio"] >= AIM_APPROACH_RATIO for d in summaries)
    ok_face = sum(
        d["expression_agreement"] is not None and d["expression_agreement"] >= AIM_FACE_AGREEMENT
        for d in summaries
    )
    no_coll = sum(d["collisions"] == 0 for d in summaries)
    lo, hi = agg["every_aim_rate_ci95"]
    return [
        f"{n} visits: every room reached in {agg['visits_reaching_every_room']} of {n}; "
        f"0 collisions in {no_coll} of {n} ({agg['collisions']} in all)",
        f"  approach ratio: pooled {agg['approach_ratio_pooled']:.2f}, median {agg['approach_ratio_median']:.2f}, "
        f"lowest {agg['approach_ratio_min']:.2f}; >= {AIM_APPROACH_RATIO:g} in {ok_ratio} of {n} "
        f"[{agg['approach_ratio_definition']}]",
        f"  face agreement: pooled {_pct(agg['expression_agreement_pooled'], 1)} of {agg['agreement_frames']} moments "
        f"filled by an artwork; >= {100 * AIM_FACE_AGREEMENT:.0f} % in {ok_face} of {n}",
        f"  readability (simulated visitors, RO-MAN Table V): {agg['observations_right']} of "
        f"{agg['observations']} marks right ({_pct(agg['readability_rate'])})",
        *table5_lines(agg["table5"], indent="    "),
        f"  every aim ({agg['aims']}) met in {agg['visits_meeting_every_aim']} of {n} visits: "
        f"rate {agg['every_aim_rate']:.2f}, 95 % interval {lo:.2f}-{hi:.2f} (Wilson; each seed an "
        "independent visit)",
    ]
