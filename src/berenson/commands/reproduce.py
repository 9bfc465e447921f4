"""``berenson reproduce NAME``: rerun a table or figure of the seeds, printed beside theirs."""

from __future__ import annotations

import argparse

from berenson.commands._common import add_brain_options, finite_float, seed_int

HELP = (
    "reproduce a table or figure of the papers (recognition: Paladyn sec. 5, RO-MAN Fig. 8-9, "
    "Table II; population: Paladyn Tables 1-4, Figs. 16-19; survey: RO-MAN Table IV; "
    "readability: RO-MAN Table V)"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    from berenson.experiments.reproduce import ENTRIES, KINDS

    p.add_argument("entry", choices=sorted(ENTRIES), metavar="NAME",
                   help="; ".join(f"{k}: {v}" for k, v in ENTRIES.items()).replace("%", "%%"))  # fmt: skip
    p.add_argument("--kind", action="append", choices=KINDS,
                   help="recognition: scene kind (repeatable; default: coil and paintings from the "
                        "shared data); population: builtin for the built-in study (default: the dev data)")  # fmt: skip
    p.add_argument(
        "--data",
        metavar="DIR",
        help="the dev data folder (default $BERENSON_DATA/dev or ../shared/data/dev)",
    )
    p.add_argument(
        "--workers", type=int, default=1, help="population: local worker processes (default 1)"
    )
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="recognition: a scene parameter (repeatable), e.g. same_hanging=false; "
                        "see berenson scenes")  # fmt: skip
    p.add_argument(
        "--out", metavar="DIR", default="out/reproduce", help="scenes, report and figures"
    )
    p.add_argument(
        "--seed", type=seed_int, default=0, help="seed of the scenes and the learning order"
    )
    p.add_argument(
        "--test-per-object", type=int, default=100, help="test images per object (seeds: 100)"
    )
    p.add_argument("--model", choices=("pi", "pvi", "npvi", "nm", "om-valence", "om"), default="nm",
                   help="population and readability entries: the brain's model (default nm; the "
                        "recognition entries print every step)")  # fmt: skip
    p.add_argument("--visits", type=int, default=8, metavar="N",
                   help="readability: visits, seeds SEED..SEED+N-1 (default 8)")  # fmt: skip
    p.add_argument("--minutes", type=finite_float(), default=None,
                   help="readability: simulated minutes per visit (default: the demo's, 6)")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    add_brain_options(p)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from rich.console import Console
    from rich.table import Table

    from berenson.commands._common import brain_params
    from berenson.commands.scenes import parse_params
    from berenson.errors import BerensonError
    from berenson.experiments.reproduce import (
        comparison_header,
        comparison_rows,
        family,
        run_recognition,
        write_report,
    )

    kind = family(args.entry)
    if kind != "recognition":
        _no_recognition_options(args, kind)
    if kind == "population":
        return _run_population(args)
    if kind == "survey":
        return _run_survey(args)
    if kind == "readability":
        return _run_readability(args)
    if args.test_per_object < 1:
        raise BerensonError("--test-per-object must be >= 1")
    kinds = tuple(dict.fromkeys(args.kind or ("coil", "paintings")))
    params = brain_params(args)
    scene_params = parse_params(args.param)
    out = Path(args.out)
    results = run_recognition(kinds=kinds, out_dir=out, data_dir=Path(args.data) if args.data else None,
                              seed=args.seed, test_per_object=args.test_per_object, params=params,
                              progress=not args.quiet, scene_params=scene_params)  # fmt: skip
    console = Console()
    wide = Console(width=max(console.width, 190))  # eight columns: wrap no figure
    for res in results:
        t = Table(title=f"{args.entry}: {res.kind} scenes, seed {args.seed}")
        for col in comparison_header(res):
            t.add_column(col, justify="left" if col in ("figure", "seeds") else "right")
        for row in comparison_rows(res):
            t.add_row(*row)
        wide.print(t)
    write_report(results, out, entry=args.entry, params=params, scene_params=scene_params)
    console.print(f"report: {out / (args.entry + '.md')}, {out / (args.entry + '.json')}")
    return 0


def _run_population(args: argparse.Namespace) -> int:
    from pathlib import Path

    from rich.console import Console
    from rich.table import Table

    from berenson.errors import BerensonError
    from berenson.experiments.population.report import format_number
    from berenson.experiments.reproduce import (
        FIRST_TEST_ENTRIES,
        population_tables,
        run_population_entry,
        write_population_entry,
    )

    kinds = set(args.kind or ["dev"])
    if len(kinds) > 1 or not kinds <= {"dev", "builtin"}:
        raise BerensonError(
            "the population entries take no --kind but builtin (default: the dev data)"
        )
    if args.workers < 1:
        raise BerensonError("--workers must be >= 1")
    out = Path(args.out)
    summary, folder = run_population_entry(kind=kinds.pop(), out_dir=out,
                                           data_dir=Path(args.data) if args.data else None,
                                           seed=args.seed, workers=args.workers,
                                           progress=not args.quiet,
                                           first_test=args.entry in FIRST_TEST_ENTRIES)  # fmt: skip
    console = Console()
    for title, header, rows in population_tables(args.entry, summary):
        t = Table(title=f"{args.entry}: {title}")
        for col in header:
            t.add_column(
                _short(col),
                justify="left" if col in ("measure", "comparison", "robot", "role") else "right",
            )
        for row in rows:
            t.add_row(*[c if isinstance(c, str) else format_number(c) for c in row])
        console.print(t)
    write_population_entry(args.entry, summary, folder, out)
    console.print(f"report: {out / (args.entry + '.md')}, {out / (args.entry + '.json')}, "
                  f"{folder / 'report.html'}")  # fmt: skip
    return 0


_RECOGNITION_ONLY = {"param": "--param", "test_per_object": "--test-per-object",
                     "labels": "--labels", "normalisation_a": "--normalisation-a",
                     "sigma": "--sigma", "eps1": "--eps1", "field": "--field",
                     "when_full": "--when-full", "saliency": "--saliency"}  # fmt: skip


def _no_recognition_options(args: argparse.Namespace, kind: str) -> None:
    """The recognition entries' options are an error elsewhere, not silently ignored."""
    from berenson.errors import BerensonError

    defaults = {"param": [], "test_per_object": 100}
    for dest, flag in _RECOGNITION_ONLY.items():
        if getattr(args, dest, None) != defaults.get(dest):
            raise BerensonError(
                f"{flag} is an option of the recognition entries, not of the {kind} ones "
                f"(the population study's own options: berenson population --help)"
            )
    if kind == "survey" and (args.kind or args.data or args.workers != 1 or args.seed != 0):
        raise BerensonError("the survey entry takes only --out (it analyses the seed's answers)")
    if kind == "readability" and (args.kind or args.data or args.workers != 1):
        raise BerensonError(
            "the readability entry takes --seed, --visits, --minutes, --model and --out"
        )
    if kind != "readability" and (args.visits != 8 or args.minutes is not None):
        raise BerensonError("--visits and --minutes are options of the readability entry")


def _short(column: str) -> str:
    """A console-width column name (the CSV and markdown keep the long ones)."""
    for n in ("106", "18"):
        if column.endswith(f" (seed, {n} img)"):
            return "seed " + column.removesuffix(f" (seed, {n} img)")
    return column.removesuffix(" (ours)").replace(" robots after T1", " after T1")


def _run_survey(args: argparse.Namespace) -> int:
    from pathlib import Path

    from berenson.experiments.reproduce import run_survey_entry

    out = Path(args.out)
    _, md = run_survey_entry(args.entry, out)
    print(md, end="")
    print(f"report: {out / (args.entry + '.md')}, {out / (args.entry + '.json')}")
    return 0


def _run_readability(args: argparse.Namespace) -> int:
    import math
    from pathlib import Path

    from rich.console import Console
    from rich.table import Table

    from berenson.errors import BerensonError
    from berenson.experiments.reproduce import ENTRIES
    from berenson.experiments.visit.readability import (
        TABLE5_HEADER,
        run_table5,
        table5_rows,
        write_table5,
    )
    from berenson.experiments.visit.run import VisitParams

    if not 1 <= args.visits <= 1000:
        raise BerensonError(f"must be in [1, 1000], got {args.visits}", path="--visits")
    params = VisitParams(brain_model=args.model)
    if args.minutes is not None:
        if not (math.isfinite(args.minutes) and 0 < args.minutes <= 600):
            raise BerensonError(f"must be in (0, 600], got {args.minutes:g}", path="--minutes")
        params = VisitParams(visit_s=args.minutes * 60.0, brain_model=args.model)
    console = Console()
    err = Console(stderr=True)
    seeds = [args.seed + k for k in range(args.visits)]

    def progress(done: int, total: int) -> None:
        if not args.quiet:
            err.print(f"visit {done} of {total} done")

    result = run_table5(params, seeds, progress=progress)
    t = Table(
        title=f"{args.entry}: {args.visits} visits of {params.visit_s:.0f} s, simulated visitors"
    )
    for col in TABLE5_HEADER:
        t.add_column(col, justify="left" if col == "objects" else "right")
    for row in table5_rows(result):
        t.add_row(*row)
    console.print(t)
    out = Path(args.out)
    files = write_table5(result, out, entry=args.entry, title=ENTRIES[args.entry])
    console.print(f"report: {files['md']}, {files['json']}")
    return 0
