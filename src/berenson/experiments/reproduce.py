"""Paper reproductions of the recognition evaluation, one named entry per table or figure.

The protocol of the seeds (Paladyn 2018 section 5, RO-MAN 2017 section III-A): 13 objects,
10 learning images and 100 test images per object, 4 values (chance 25 %), located when the
label is right and the centre within 30 px. Scenes are built with
:mod:`berenson.experiments.scenes` from ``../shared/data/dev`` (COIL-100 objects on cluttered
tables, paintings on museum walls) or from scikit-image's bundled images (``builtin``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from berenson.brain import BrainParams
from berenson.errors import BerensonError
from berenson.experiments.recognition import SEEDS, Evaluation, eval_sets
from berenson.io import write_json, write_text
from berenson.paths import dev_data_dir

# name -> (what it reproduces, which outputs matter)
ENTRIES = {
    "recognition": "all of the recognition evaluation (the entries below together)",
    "paladyn2018-recognition": "Paladyn 2018 sec. 5: 68 % label, 57 % located of 1300 test images",
    "roman2017-table2": "RO-MAN 2017 Table II: position error mean/sd with vs without competition",
    "roman2017-fig8": "RO-MAN 2017 Figure 8: histograms of position error, OM vs NM",
    "roman2017-fig9": "RO-MAN 2017 Figure 9: label and located rate per object",
}
KINDS = ("coil", "paintings", "builtin")


@dataclass
class KindResult:
    """The evaluation of one scene kind."""

    kind: str
    scenes_dir: Path
    evaluation: Evaluation

    def summaries(self) -> dict[str, dict]:
        return {m: self.evaluation.summary(m) for m in ("om", "nm")}


def scenes_for(kind: str, out_dir: Path, *, data_dir: Path | None, seed: int,
               test_per_object: int, progress: bool) -> Path:  # fmt: skip
    """Build (or reuse, if complete and identical) the scene set of ``kind`` under ``out_dir``."""
    from berenson.experiments.scenes import build_scenes

    source = None
    if kind in ("coil", "paintings"):
        base = data_dir or dev_data_dir()
        source = base / ("coil-100" if kind == "coil" else "aic-paintings")
        if not source.is_dir():
            raise BerensonError(
                f"{kind} scenes need the shared real images; not found (set BERENSON_DATA or "
                f"--data, or use --kind builtin)",
                path=source,
            )
    target = out_dir / f"scenes-{kind}-seed{seed}-t{test_per_object}"
    meta = target / "scenes.json"
    if meta.exists():
        try:
            info = json.loads(meta.read_text())
            if info.get("complete") and info.get("seed") == seed:
                return target
        except (OSError, json.JSONDecodeError):
            pass
    build_scenes(target, kind=kind, source=source, n_objects=13, learn_per_object=10,
                 test_per_object=test_per_object, rng=seed, progress=progress,
                 overwrite=meta.exists())  # fmt: skip
    return target


def run_recognition(
    *,
    kinds: tuple[str, ...],
    out_dir: Path,
    data_dir: Path | None = None,
    seed: int = 0,
    test_per_object: int = 100,
    params: BrainParams | None = None,
    progress: bool = True,
) -> list[KindResult]:
    """Build the scenes and evaluate OM and NM on each kind (same learned brain for both)."""
    results = []
    for kind in kinds:
        d = scenes_for(kind, out_dir, data_dir=data_dir, seed=seed,
                       test_per_object=test_per_object, progress=progress)  # fmt: skip
        _, ev = eval_sets(d / "learn.csv", d / "test.csv", params=params, models=("nm", "om"),
                          rng=seed, progress=progress, n_examples=6)  # fmt: skip
        results.append(KindResult(kind, d, ev))
    return results


def comparison_rows(res: KindResult) -> list[tuple[str, str, str, str]]:
    """(figure, seeds, OM, NM) rows for printing and the markdown report."""
    s = res.summaries()

    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.1f} %"

    def px(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f}"

    om, nm = s["om"], s["nm"]
    return [
        ("test images", "1300", str(om["n"]), str(nm["n"])),
        ("label right (Paladyn)", f"{pct(SEEDS['label_accuracy'])} (892)",
         f"{pct(om['label_accuracy'])} ({om['label_count']})", f"{pct(nm['label_accuracy'])} ({nm['label_count']})"),
        ("label right and within 30 px (Paladyn)", f"{pct(SEEDS['located_accuracy'])} (747)",
         f"{pct(om['located_accuracy'])} ({om['located_count']})", f"{pct(nm['located_accuracy'])} ({nm['located_count']})"),
        ("well located of recognised (RO-MAN)", "OM 69.4 % (604/870), NM 80 % (696/870)",
         pct(om["well_located_of_recognised"]), pct(nm["well_located_of_recognised"])),
        ("position error mean, px (Table II)", "OM 29.83 (text: 34.5), NM 25",
         px(om["position_error_mean_px"]), px(nm["position_error_mean_px"])),
        ("position error sd, px (Table II)", "OM 46.4, NM 37.4",
         px(om["position_error_sd_px"]), px(nm["position_error_sd_px"])),
        ("chance (4 values)", "25 %", "", ""),
    ]  # fmt: skip


def write_report(results: list[KindResult], out_dir: Path, *, entry: str, params: BrainParams) -> dict:
    """Markdown + JSON + figures; returns the JSON document."""
    from berenson.experiments.recognition_plots import figure8, figure9, write_plots

    doc: dict = {"entry": entry, "seeds": SEEDS, "params": params.to_dict(), "kinds": {}}
    md = [f"# Reproduction: {entry}", "", ENTRIES[entry], ""]
    for res in results:
        figdir = out_dir / f"figures-{res.kind}"
        if entry in ("recognition", "roman2017-fig8", "roman2017-fig9"):
            if entry == "roman2017-fig8":
                figure8(res.evaluation, figdir / "figure8_position_error.png")
            elif entry == "roman2017-fig9":
                for m in ("om", "nm"):
                    figure9(res.evaluation, figdir / f"figure9_per_object_{m}.png", model=m)
            else:
                write_plots(res.evaluation, figdir)
        doc["kinds"][res.kind] = {"scenes": str(res.scenes_dir), **res.summaries()}
        md += [f"## {res.kind} scenes ({res.scenes_dir})", "", "| figure | seeds | OM | NM |",
               "|---|---|---|---|"]  # fmt: skip
        md += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in comparison_rows(res)]
        md += ["", f"Figures: `{figdir}`", ""]
    write_text(out_dir / f"{entry}.md", "\n".join(md) + "\n")
    write_json(out_dir / f"{entry}.json", doc)
    return doc
