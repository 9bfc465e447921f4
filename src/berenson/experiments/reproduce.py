"""Paper reproductions, one named entry per table or figure, with the seeds' numbers beside ours.

Three families:

- **recognition** (Paladyn 2018 section 5, RO-MAN 2017 section III-A): 13 objects, 10 learning
  images and 100 test images per object, 4 values (chance 25 %), located when the label is
  right and the centre within 30 px. Scenes are built with :mod:`berenson.experiments.scenes`
  from ``../shared/data/dev`` (COIL-100 objects on cluttered tables, paintings on museum
  walls) or from scikit-image's bundled images (``builtin``).
- **population** (Paladyn 2018 section 6): 16 robots learn the lab (COIL-100), half relearn
  the lab, half learn one museum day each (the paintings), then all scan 106 test images
  for a goal (Table 2 and Figs. 16-17: the first test's 18 images); on the built-in study
  (``builtin``) the test has 18 images.
- **survey** (RO-MAN 2017 Table IV): the two-group statistics of the seed's Table III answers.
- **readability** (RO-MAN 2017 Table V): simulated visitors watch visits of the default museum
  (:mod:`berenson.experiments.visit.readability`).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

from berenson.brain import BrainParams
from berenson.errors import BerensonError
from berenson.experiments.recognition import SEEDS, Evaluation, eval_sets
from berenson.experiments.scenes import SceneParams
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
POPULATION_ENTRIES = {
    "paladyn2018-population": "Paladyn 2018 sec. 6: the population study (the entries below together)",
    "paladyn2018-table1": "Paladyn 2018 Table 1: each robot's lab recognition before and after its second learning",
    "paladyn2018-table2": "Paladyn 2018 Table 2: the first test (18 images): mean, deviation and mean of minimum of the iterations (seeds: 82/82/85, 47/47/57, 35/35/24)",
    "paladyn2018-fig16": "Paladyn 2018 Figure 16: mean and deviation of the iteration of matching, first test (18 images)",
    "paladyn2018-fig17": "Paladyn 2018 Figure 17: mean of the per-image minimum iteration, first test (18 images)",
    "paladyn2018-table3": "Paladyn 2018 Table 3: mean, deviation and mean of minimum of the iterations of matching",
    "paladyn2018-table4": "Paladyn 2018 Table 4: test images where a robot of each population finds the goal",
    "paladyn2018-mad": "Paladyn 2018 sec. 6.3.2: per-image MAD of P1 vs P2 and Fisher's exact test",
    "paladyn2018-fig18": "Paladyn 2018 Figure 18: mean and deviation of the iteration of matching",
    "paladyn2018-fig19": "Paladyn 2018 Figure 19: mean of the per-image minimum iteration",
}
SURVEY_ENTRIES = {
    "roman2017-table4": "RO-MAN 2017 Table IV: survey statistics of the seed's Table III answers (Q1 p = 0.3301)",
}
READABILITY_ENTRIES = {
    "roman2017-table5": "RO-MAN 2017 Table V: simulated visitors read the robot's taste "
    "(seeds: 0.57 = 12/21 over 18 objects mentioned < 3 times, 0.76 = 46/60 over 11 objects)",
}
RECOGNITION_ENTRIES = dict(ENTRIES)
ENTRIES = {**RECOGNITION_ENTRIES, **POPULATION_ENTRIES, **SURVEY_ENTRIES, **READABILITY_ENTRIES}
KINDS = ("coil", "paintings", "builtin", "multi", "multi-paintings", "museum")


def family(entry: str) -> str:
    """``"recognition"``, ``"population"``, ``"survey"`` or ``"readability"``: which protocol
    an entry runs."""
    if entry in RECOGNITION_ENTRIES:
        return "recognition"
    if entry in POPULATION_ENTRIES:
        return "population"
    if entry in SURVEY_ENTRIES:
        return "survey"
    if entry in READABILITY_ENTRIES:
        return "readability"
    raise BerensonError(f"unknown reproduction {entry!r} (one of {', '.join(sorted(ENTRIES))})")


@dataclass
class KindResult:
    """The evaluation of one scene kind."""

    kind: str
    scenes_dir: Path
    evaluation: Evaluation

    def summaries(self) -> dict[str, dict]:
        return {m: self.evaluation.summary(m) for m in self.evaluation.results}


def scenes_for(kind: str, out_dir: Path, *, data_dir: Path | None, seed: int,
               test_per_object: int, progress: bool,
               scene_params: SceneParams | None = None) -> Path:  # fmt: skip
    """Build (or reuse, if complete and built the same way) the scene set of ``kind`` under
    ``out_dir``; a folder built with other parameters is rebuilt."""
    from berenson.experiments.scenes import build_scenes

    if kind == "museum":
        return _museum_scenes_for(out_dir, seed=seed, test_per_object=test_per_object,
                                  progress=progress)  # fmt: skip
    if kind.startswith("multi"):
        return _multi_scenes_for(kind, out_dir, data_dir=data_dir, seed=seed,
                                 test_per_object=test_per_object, progress=progress)  # fmt: skip
    sp = scene_params or SceneParams()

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
    want = {"complete": True, "kind": kind, "seed": seed, "n_objects": 13, "learn_per_object": 10,
            "test_per_object": test_per_object, "source": None if source is None else str(source)}  # fmt: skip
    if meta.exists():
        try:
            info = json.loads(meta.read_text())
            same = all(info.get(k) == v for k, v in want.items())
            if same and SceneParams.from_dict(info.get("params", {})) == sp:
                return target
        except (OSError, ValueError, TypeError):  # unreadable or older: rebuild
            pass
    build_scenes(target, kind=kind, source=source, n_objects=13, learn_per_object=10,
                 test_per_object=test_per_object, rng=seed, progress=progress,
                 overwrite=meta.exists(), params=sp)  # fmt: skip
    return target


def _multi_scenes_for(kind: str, out_dir: Path, *, data_dir: Path | None, seed: int,
                      test_per_object: int, progress: bool) -> Path:  # fmt: skip
    """:func:`scenes_for` for the multi-object kinds (6 targets, 10 learning images each)."""
    from berenson.experiments.scenes.multi import FORMAT_VERSION, MultiParams, build_multi_scenes

    source = None
    if kind == "multi-paintings":
        source = (data_dir or dev_data_dir()) / "aic-paintings"
        if not source.is_dir():
            raise BerensonError(
                "multi-paintings scenes need the shared dev paintings; not found (set "
                "BERENSON_DATA or --data, or use --kind multi)",
                path=source,
            )
    target = out_dir / f"scenes-{kind}-seed{seed}-t{test_per_object}"
    meta = target / "scenes.json"
    want = {"complete": True, "format_version": FORMAT_VERSION, "kind": kind, "seed": seed,
            "n_objects": 6, "learn_per_object": 10,
            "test_per_object": test_per_object, "source": None if source is None else str(source),
            "params": asdict(MultiParams())}  # fmt: skip
    if meta.exists():
        try:
            info = json.loads(meta.read_text())
            if all(info.get(k) == (list(v) if isinstance(v, tuple) else v) for k, v in want.items()
                   if k != "params") and _same_params(info.get("params"), want["params"]):  # fmt: skip
                return target
        except (OSError, ValueError, TypeError):
            pass
    build_multi_scenes(target, kind=kind, source=source, n_objects=6, learn_per_object=10,
                       test_per_object=test_per_object, rng=seed, progress=progress,
                       overwrite=meta.exists())  # fmt: skip
    return target


def _museum_scenes_for(out_dir: Path, *, seed: int, test_per_object: int, progress: bool) -> Path:
    """:func:`scenes_for` for the museum's rendered views (13 x ``test_per_object`` tests)."""
    from berenson.experiments.scenes.museum import FORMAT_VERSION, build_museum_scenes

    target = out_dir / f"scenes-museum-seed{seed}-t{test_per_object}"
    meta = target / "scenes.json"
    want = {"complete": True, "format_version": FORMAT_VERSION, "kind": "museum", "seed": seed,
            "test_views": 13 * test_per_object}  # fmt: skip
    if meta.exists():
        try:
            info = json.loads(meta.read_text())
            if all(info.get(k) == v for k, v in want.items()):
                return target
        except (OSError, ValueError, TypeError):
            pass
    build_museum_scenes(target, test_views=13 * test_per_object, rng=seed, progress=progress,
                        overwrite=meta.exists())  # fmt: skip
    return target


def _same_params(got: object, want: dict) -> bool:
    """JSON round trip turns tuples into lists: compare through JSON."""
    return json.loads(json.dumps(got)) == json.loads(json.dumps(want))


def run_recognition(
    *,
    kinds: tuple[str, ...],
    out_dir: Path,
    data_dir: Path | None = None,
    seed: int = 0,
    test_per_object: int = 100,
    params: BrainParams | None = None,
    progress: bool = True,
    scene_params: SceneParams | None = None,
) -> list[KindResult]:
    """Build the scenes and evaluate every step of the ablation and the first implementation's
    readouts on each kind (one learned brain, one perception per test image for all)."""
    results = []
    for kind in kinds:
        d = scenes_for(kind, out_dir, data_dir=data_dir, seed=seed, test_per_object=test_per_object,
                       progress=progress, scene_params=scene_params)  # fmt: skip
        _, ev = eval_sets(d / "learn.csv", d / "test.csv", params=params, models=COLUMNS,
                          rng=seed, progress=progress, n_examples=6)  # fmt: skip
        results.append(KindResult(kind, d, ev))
    return results


#: The models of the recognition table, in order: the ablation (the seeds' OM = PI, then one
#: stage added per column up to NM), then the first implementation's readouts.
COLUMNS: tuple[str, ...] = ("pi", "pvi", "npvi", "nm", "om-valence", "nm/where-winner")
COLUMN_TITLES = {"pi": "OM = PI", "pvi": "PVI", "npvi": "NPVI", "nm": "NM",
                 "om-valence": "OM-valence (w-w)", "nm/where-winner": "NM (w-w)"}  # fmt: skip


def comparison_header(res: KindResult) -> list[str]:
    """The columns of :func:`comparison_rows`: figure, seeds, then one per model."""
    return ["figure", "seeds"] + [COLUMN_TITLES.get(m, m) for m in res.evaluation.results]


def comparison_rows(res: KindResult) -> list[list[str]]:
    """(figure, seeds, one cell per model) rows for printing and the markdown report."""
    s = res.summaries()
    models = list(s)

    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.1f} %"

    def px(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f}"

    def row(name: str, seeds: str, cell) -> list[str]:
        return [name, seeds, *[cell(s[m]) for m in models]]

    return [
        row("test images", "1300", lambda d: str(d["n"])),
        row("label right (Paladyn)", f"{pct(SEEDS['label_accuracy'])} (892)",
            lambda d: f"{pct(d['label_accuracy'])} ({d['label_count']})"),
        row("label right and within 30 px (Paladyn)", f"{pct(SEEDS['located_accuracy'])} (747)",
            lambda d: f"{pct(d['located_accuracy'])} ({d['located_count']})"),
        row("recognised (RO-MAN)", "870", lambda d: str(d["recognised"])),
        row("well located of recognised (RO-MAN)", "OM 69.4 % (604), NM 80 % (696)",
            lambda d: f"{pct(d['well_located_of_recognised'])} ({d['located_count']})"),
        row("position error mean, px (Table II)", "OM 29.83 (text: 34.5), NM 25",
            lambda d: px(d["position_error_mean_px"])),
        row("position error sd, px (Table II)", "OM 46.4, NM 37.4",
            lambda d: px(d["position_error_sd_px"])),
        row("x error mean, px", "(Table II's range, 1-320 px, is the width)",
            lambda d: px(d["position_error_x_mean_px"])),
        row("x error sd, px", "", lambda d: px(d["position_error_x_sd_px"])),
        row("chance (4 values)", "25 %", lambda d: ""),
    ]  # fmt: skip


def write_report(results: list[KindResult], out_dir: Path, *, entry: str, params: BrainParams,
                 scene_params: SceneParams | None = None) -> dict:  # fmt: skip
    """Markdown + JSON + figures; returns the JSON document."""
    from dataclasses import asdict

    from berenson.experiments.recognition_plots import figure8, figure9, write_plots

    doc: dict = {"entry": entry, "seeds": SEEDS, "params": params.to_dict(),
                 "scene_params": asdict(scene_params or SceneParams()), "kinds": {}}  # fmt: skip
    md = [f"# Reproduction: {entry}", "", ENTRIES[entry], ""]
    for res in results:
        figdir = out_dir / f"figures-{res.kind}"
        if entry in ("recognition", "roman2017-fig8", "roman2017-fig9"):
            if entry == "roman2017-fig8":
                figure8(res.evaluation, figdir / "figure8_position_error.png")
            elif entry == "roman2017-fig9":
                for m in ("pi", "nm"):
                    figure9(res.evaluation, figdir / f"figure9_per_object_{m}.png", model=m)
            else:
                write_plots(res.evaluation, figdir)
        summaries = res.summaries()
        if "pi" in summaries:  # the key of the first implementation: om is now an alias of pi
            summaries["om"] = {**summaries["pi"], "model": "om"}
        doc["kinds"][res.kind] = {"scenes": str(res.scenes_dir), **summaries}
        header = comparison_header(res)
        md += [f"## {res.kind} scenes ({res.scenes_dir})", "", "| " + " | ".join(header) + " |",
               "|" + "---|" * len(header)]  # fmt: skip
        md += ["| " + " | ".join(r) + " |" for r in comparison_rows(res)]
        md += [
            "",
            "OM = PI is the seeds' old model; PVI, NPVI and NM add value modulation, "
            "normalisation and competition; (w-w): the where-winner readout of the first "
            "implementation (label and position from the field's overall winner).",
        ]
        md += ["", f"Figures: `{figdir}`", ""]
    write_text(out_dir / f"{entry}.md", "\n".join(md) + "\n")
    write_json(out_dir / f"{entry}.json", doc)
    return doc


# --------------------------------------------------------------------------- population


#: The entries of Paladyn's first test (18 images); the others use the 106-image test.
FIRST_TEST_ENTRIES = ("paladyn2018-table2", "paladyn2018-fig16", "paladyn2018-fig17")


def population_data(kind: str, data_dir: Path | None = None, *, first_test: bool = False):
    """The study of the population entries: ``"dev"`` (COIL-100 lab, paintings museum, 106
    test images from the shared dev data, or with ``first_test`` the 18 of the first test) or
    ``"builtin"`` (scikit-image pictures, 18 test images either way)."""
    from berenson.experiments.datasets import dev_study, shipped_study

    if kind == "dev":
        return dev_study(data_dir, tests="first_tests" if first_test else "tests")
    if kind == "builtin":
        return shipped_study("builtin")
    raise BerensonError(
        f"the population entries run on the dev data or --kind builtin, not {kind!r}"
    )


def run_population_entry(
    *,
    kind: str,
    out_dir: Path,
    data_dir: Path | None = None,
    seed: int = 0,
    workers: int = 1,
    progress: bool = True,
    first_test: bool = False,
) -> tuple[dict, Path]:
    """Run (or resume) the seed's population protocol; returns the analysis and its folder
    (tables, figures, per-robot results and report.html, see ``berenson population``).
    ``first_test``: the dev study's 18-image first test (Table 2, Figs. 16-17)."""
    from berenson.experiments import population as pop
    from berenson.experiments.population.report import write_report as write_population
    from berenson.experiments.population.stream import analyse_folder

    first = first_test and kind == "dev"
    data = population_data(kind, data_dir, first_test=first)
    folder = out_dir / f"population-{kind}{'-first' if first else ''}-seed{seed}"
    result = pop.run_population(data, pop.PopulationParams(), rng=seed, out_dir=folder,
                                workers=workers, progress=progress, keep_records=False)  # fmt: skip
    summary, per_image = analyse_folder(folder, result.study, result.plans, csv_folder=folder,
                                        resumed=result.resumed, retried=result.retried,
                                        seconds=result.seconds)  # fmt: skip
    summary["seed"] = seed
    if first_test:
        summary["seed_table"] = "table2"  # the seeds' numbers beside ours: the first test
    write_population(summary, per_image, folder)
    return summary, folder


def population_tables(entry: str, summary: dict) -> list[tuple[str, list[str], list[list]]]:
    """(title, header, rows) of the tables an entry shows, the seed's columns included."""
    from berenson.experiments.population.report import mad_rows, summary_rows, table1_rows

    header, rows = summary_rows(summary)
    cap = summary["cap"]
    n = summary["n_test_images"]
    t3 = (
        f"Table 3: iterations of matching ({n} test images, cap {cap})",
        header,
        [r for r in rows if r[0] not in ("Success (images where a robot matches)", "Fails")],
    )
    t2 = (f"Table 2: iterations of matching, first test ({n} test images, cap {cap})", *t3[1:])
    fig1617 = (
        "Figures 16-17: the per-population bars (mean, deviation, mean of minimum), first test",
        header,
        [
            r
            for r in rows
            if r[0] in ("Mean of iterations", "Deviation", "Mean of min of iterations")
        ],
    )
    t4 = (
        f"Table 4: test images where a robot matches ({n} test images)",
        header,
        [r for r in rows if r[0] in ("eps1", "Success (images where a robot matches)", "Fails")],
    )
    t1h, t1r = table1_rows(summary)
    t1 = (
        "Table 1: recognition before and after the second learning "
        "(seed: ~94 % lab before, >= 80 % museum learned, ~94 % lab after)",
        t1h,
        t1r,
    )
    mh, mr = mad_rows(summary)
    mad = ("Section 6.3.2: per-image MAD of P1 vs P2, Fisher's exact test", mh, mr)
    fig = (
        "Figures 18-19: the per-population bars (mean, deviation, mean of minimum)",
        header,
        [
            r
            for r in rows
            if r[0] in ("Mean of iterations", "Deviation", "Mean of min of iterations")
        ],
    )
    return {
        "paladyn2018-population": [t1, t3, t4, mad],
        "paladyn2018-table1": [t1],
        "paladyn2018-table3": [t3],
        "paladyn2018-table4": [t4],
        "paladyn2018-mad": [mad],
        "paladyn2018-fig18": [fig],
        "paladyn2018-fig19": [fig],
        "paladyn2018-table2": [t2],
        "paladyn2018-fig16": [fig1617],
        "paladyn2018-fig17": [fig1617],
    }[entry]  # fmt: skip


def write_population_entry(entry: str, summary: dict, folder: Path, out_dir: Path) -> dict:
    """``<entry>.md`` and ``<entry>.json`` beside the study's folder; returns the JSON."""
    from berenson.experiments.population.report import clean_json, markdown_table

    figures = {"paladyn2018-fig18": ["fig_mean_iterations.png"],
               "paladyn2018-fig19": ["fig_min_iterations.png"],
               "paladyn2018-fig16": ["fig_mean_iterations.png"],
               "paladyn2018-fig17": ["fig_min_iterations.png"],
               "paladyn2018-population": ["fig_mean_iterations.png", "fig_min_iterations.png",
                                          "fig_mad.png"]}.get(entry, [])  # fmt: skip
    md = [f"# Reproduction: {entry}", "", ENTRIES[entry], "",
          f"Study `{summary['study']}`, {summary['n_robots']} robots, seed {summary['seed']}; "
          f"all tables, per-robot results and report.html in `{folder}`.", ""]  # fmt: skip
    for title, header, rows in population_tables(entry, summary):
        md += [f"## {title}", "", markdown_table(header, rows)]
    md += [f"![{f}]({folder.name}/{f})" for f in figures]
    write_text(out_dir / f"{entry}.md", "\n".join(md) + "\n")
    doc = {"entry": entry, "folder": str(folder), "figures": [str(folder / f) for f in figures],
           **clean_json(summary)}  # fmt: skip
    write_json(out_dir / f"{entry}.json", doc)
    return doc


# --------------------------------------------------------------------------- survey


def run_survey_entry(entry: str, out_dir: Path) -> tuple[dict, str]:
    """The seed's Table III answers analysed as its Table IV; writes ``<entry>.md``/``.json``."""
    from berenson.experiments.population.report import clean_json
    from berenson.experiments.survey import (
        EXAMPLE,
        analyse_survey,
        read_answers,
        table4_figure,
        table4_markdown,
    )

    result = analyse_survey(read_answers(EXAMPLE))
    md = table4_markdown(result, seed=True)
    fig = table4_figure(result, out_dir / f"{entry}.png")
    write_text(out_dir / f"{entry}.md",
               f"# Reproduction: {entry}\n\n{ENTRIES[entry]}\n\n{md}\n![{fig.name}]({fig.name})\n")  # fmt: skip
    write_json(
        out_dir / f"{entry}.json", {"entry": entry, "answers": str(EXAMPLE), **clean_json(result)}
    )
    return result, md
