"""RO-MAN 2017 Table V from simulated observers over several visits (``reproduce roman2017-table5``).

Each visit (default museum, default length, one seed each) is watched by the visitors of
:mod:`berenson.experiments.visit.observers`; their marks are pooled into Table V, with each group's
rate over the visits (mean, sd, range) beside the seeds'.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from berenson.experiments.visit.observers import SEEDS_TABLE5, pool_table5
from berenson.io import write_json, write_text


def run_table5(
    params: Any,
    seeds: list[int],
    *,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Visit once per seed with ``params`` (a ``VisitParams``); return the pooled Table V, the
    per-visit tables and the visits' figures that go with readability."""
    from berenson.experiments.visit.run import run_visit

    per_visit = []
    for k, seed in enumerate(seeds):
        s = run_visit(replace(params, snapshots=0), rng=seed).summary
        rd = s["readability"]
        per_visit.append({
            "seed": seed, "table5": rd["table5"], "observations": rd["observations"],
            "right": rd["right"], "rooms_reached": s["rooms_reached"],
            "approach_ratio": s["approach_ratio"], "expression_agreement": s["expression_agreement"],
            "per_object": rd["per_object"], "taught": s["taught"],
        })  # fmt: skip
        if progress is not None:
            progress(k + 1, len(seeds))
    obs = sum(v["observations"] for v in per_visit)
    right = sum(v["right"] for v in per_visit)
    return {
        "seeds": seeds,
        "visit_s": params.visit_s,
        "brain_model": params.brain_model,
        "behaviours_off": _off(params),
        "observer_params": _observer_params(params),
        "table5": pool_table5([v["table5"] for v in per_visit]),
        "seeds_table5": SEEDS_TABLE5,
        "observations": obs,
        "right": right,
        "rate": right / obs if obs else None,
        "per_visit": per_visit,
    }


def _off(params: Any) -> list[str]:
    from berenson.experiments.visit.run import _behaviours_off

    return _behaviours_off(params.motor)


def _observer_params(params: Any) -> dict[str, Any]:
    from dataclasses import asdict

    return asdict(params.observers)


def table5_rows(result: dict[str, Any]) -> list[list[str]]:
    """Rows (group, ours: objects / right / observations / rate, spread over visits, seeds)."""
    rows = []
    for key, name in (("few", "OM < 3"), ("often", "OM >= 3")):
        r, s = result["table5"][key], SEEDS_TABLE5[key]
        rate = "-" if r["rate"] is None else f"{r['rate']:.2f}"
        if r["rate_mean"] is None:
            spread = "-"
        else:
            sd = "" if r["rate_sd"] is None else f" +- {r['rate_sd']:.2f}"
            spread = f"{r['rate_mean']:.2f}{sd} ({r['rate_min']:.2f}-{r['rate_max']:.2f}, {r['visits']} visits)"
        rows.append([name, str(r["objects"]), str(r["right"]), str(r["observations"]), rate,
                     spread, f"{s['objects']} / {s['right']} / {s['observations']} / {s['rate']:.2f}"])  # fmt: skip
    return rows


TABLE5_HEADER = ["objects", "n objects", "right", "observed", "rate",
                 "per visit mean +- sd (range)", "seeds n / right / obs. / rate"]  # fmt: skip


def write_table5(
    result: dict[str, Any], out_dir: Path, *, entry: str, title: str
) -> dict[str, Path]:
    """``<entry>.md`` and ``<entry>.json`` in ``out_dir``."""
    from berenson.experiments.population.report import markdown_table

    n = len(result["seeds"])
    off = ", ".join(result["behaviours_off"]) or "none"
    md = [f"# Reproduction: {entry}", "", title, "",
          f"{n} visits of {result['visit_s']:.0f} s on the default museum (seeds {result['seeds'][0]}.."
          f"{result['seeds'][-1]}), brain {result['brain_model'].upper()}, behaviours off: {off}; "
          f"{result['right']} of {result['observations']} marks right overall.", "",
          markdown_table(TABLE5_HEADER, table5_rows(result)), "",
          "An object's count is per visit (an artwork of two visits counts twice). OM: object "
          "mentioned; the seeds' '< 3' and '> 3' leave 3 out, here 3 goes with the frequent ones.", ""]  # fmt: skip
    files = {"md": out_dir / f"{entry}.md", "json": out_dir / f"{entry}.json"}
    write_text(files["md"], "\n".join(md))
    write_json(files["json"], {"entry": entry, **result})
    return files
