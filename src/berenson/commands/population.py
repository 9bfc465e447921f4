"""``berenson population``: the robot-population study (lab vs museum cumulative learning)."""

from __future__ import annotations

import argparse

from berenson.commands._common import finite_float, int_in, seed_int

HELP = "robot population study: lab/museum cumulative learning and preference diversity"


def add_arguments(p: argparse.ArgumentParser) -> None:
    d = p.add_argument_group("data")
    d.add_argument("--data", choices=("builtin", "dev"), default="builtin",
                   help="builtin: scikit-image pictures (default); dev: COIL-100 as the lab, "
                        "paintings as the museum, from the shared dev data")  # fmt: skip
    d.add_argument(
        "--dev-dir", metavar="DIR", help="the dev data folder (default $BERENSON_DATA/dev)"
    )
    d.add_argument("--lab", metavar="CSV", help="lab database (image,label,x,y[,object])")
    d.add_argument("--museum", metavar="CSV", help="museum database (image,label,x,y,object,day)")
    d.add_argument(
        "--tests", metavar="CSV", help="test images with goals (image,gx,gy,tolerance,goal)"
    )
    d.add_argument("--goal-seed", type=seed_int, metavar="N",
                   help="choose the goals again with this seed (default: the shipped goals)")  # fmt: skip
    s = p.add_argument_group("protocol (defaults: the Paladyn seed)")
    s.add_argument("--robots", type=int, default=16, help="robots in P, split in P1/P2 pairs (16)")
    s.add_argument("--seed", type=seed_int, default=0, help="seed of the run (default 0)")
    s.add_argument("--eps1-lab", type=finite_float(), default=0.3, help="T1 learning rate (0.3)")
    s.add_argument("--eps1-museum", type=finite_float(), default=0.6, help="T2 learning rate (0.6)")
    s.add_argument("--t1-per-object", type=int, default=17, help="T1 images per lab object (17)")
    s.add_argument("--check-per-object", type=int, default=5,
                   help="lab images per object for the Table 1 checks (5)")  # fmt: skip
    s.add_argument("--points", type=int, default=200, help="focus points scanned = the cap (200)")
    s.add_argument("--no-checks", action="store_true", help="skip the Table 1 recognition checks")
    s.add_argument("--same-order", action="store_true",
                   help="all robots learn T1 in the same order (default: each its own)")  # fmt: skip
    s.add_argument("--p1-images", choices=("new", "t1"), default="new",
                   help="P1's second lab learning: new images of the lab objects (default) or "
                        "images of its own T1 learning database, relearned (the seed's "
                        "'weights reinforced, outputs identical')")  # fmt: skip
    s.add_argument("--model", choices=("pi", "pvi", "npvi", "nm", "om-valence", "om"), default="nm",
                   help="brain model (nm; see berenson eval --help)")  # fmt: skip
    s.add_argument("--neurons", type=int_in(None, 200_000), metavar="N",
                   help="SAW neurons per robot (default the seeds' 500; more keeps every lab view)")  # fmt: skip
    s.add_argument("--when-full", choices=("associate", "redundant", "adapt", "replace", "freeze"), default="associate",
                   help="what a robot's full SAW does with a new view (default associate: the nearest "
                        "neuron learns the value, no prototype moves; see docs/population.md)")  # fmt: skip
    s.add_argument("--view-source", choices=("gray", "gradient"),
                   help="what the Brain's local views sample (default: the Brain's)")  # fmt: skip
    s.add_argument("--saliency", choices=("off-centre", "on-centre"),
                   help="the Brain's saliency filter (default off-centre, the seeds')")  # fmt: skip
    s.add_argument("--robot", metavar="MODULE:FACTORY",
                   help="another robot factory (called with labels=, rng=); default the Brain")  # fmt: skip
    r = p.add_argument_group("running")
    r.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    r.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask cluster")
    r.add_argument(
        "--retries", type=int, default=2, help="retries of a robot whose worker died (2)"
    )
    r.add_argument("--out", metavar="DIR",
                   help="write tables (CSV, markdown), plots, HTML and per-robot results here; "
                        "a killed run resumes from it")  # fmt: skip
    r.add_argument("--fresh", action="store_true", help="discard earlier robot results in --out")
    r.add_argument("--force", action="store_true",
                   help="write into a non-empty --out folder that is not an earlier population "
                        "run (replacing only the population's files)")  # fmt: skip
    r.add_argument("--json", metavar="PATH", help="write the population JSON here")
    r.add_argument("--sweep", metavar="FIELD=V1,V2,...",
                   help="run once per value of a protocol field (e.g. eps1_t2=0.3,0.6,0.9); "
                        "each in --out/FIELD=V, a summary in --out/sweep.csv")  # fmt: skip
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    from berenson.social.cli import add_teacher_options

    add_teacher_options(p)


def _study(args: argparse.Namespace):
    from berenson.errors import BerensonError
    from berenson.experiments import datasets as ds

    user = [args.lab, args.museum, args.tests]
    if any(user) and not all(user):
        raise BerensonError("give --lab, --museum and --tests together (or none of them)")
    if all(user):
        data = ds.load_study(args.lab, args.museum, args.tests, name="user")
    else:
        data = ds.dev_study(args.dev_dir) if args.data == "dev" else ds.shipped_study("builtin")
    if args.goal_seed is not None:
        import dataclasses

        data = dataclasses.replace(
            data, tests=ds.choose_goals([g.image for g in data.tests], rng=args.goal_seed)
        )
    return data


def run(args: argparse.Namespace) -> int:
    import shutil
    from pathlib import Path

    from berenson.errors import BerensonError
    from berenson.experiments import population as pop
    from berenson.experiments.population.report import clean_json, write_report
    from berenson.experiments.population.stream import analyse_folder, analyse_records
    from berenson.io import write_json, write_text

    try:
        params = pop.PopulationParams(
            n_robots=args.robots,
            eps1_t1=args.eps1_lab,
            eps1_t2=args.eps1_museum,
            t1_per_object=args.t1_per_object,
            check_per_object=args.check_per_object,
            n_points=args.points,
            checks=not args.no_checks,
            shuffle_t1=not args.same_order,
            p1_images=args.p1_images,
        )
    except ValueError as exc:
        raise BerensonError(f"bad option: {exc}") from None
    if args.retries < 0:
        raise BerensonError("--retries must be >= 0")
    if args.robot:
        spec = pop.RobotSpec(args.robot)
    else:
        from dataclasses import replace

        options: list[tuple[str, object]] = [("model", args.model)]
        try:
            saw = pop.POPULATION_SAW
            if args.neurons is not None:
                saw = replace(saw, n_max=args.neurons)
            options.append(("saw", replace(saw, when_full=args.when_full)))
        except ValueError as exc:
            raise BerensonError(f"bad --neurons: {exc}") from None
        if args.view_source is not None or args.saliency is not None:
            from berenson.vision.frontend import FrontEndParams

            fe = {"view_source": args.view_source, "saliency_filter": args.saliency}
            options.append(("frontend", FrontEndParams(**{k: v for k, v in fe.items() if v})))
        spec = pop.RobotSpec(options=tuple(options))
    from berenson.commands._common import check_outputs
    from berenson.io import check_output_dir

    check_outputs([(args.json, "--json")], inputs=[args.lab, args.museum, args.tests])
    out = None
    if args.out:  # an earlier run (its manifest) is resumed, anything else needs --force
        out = check_output_dir(args.out, "--out", force=args.force, command="population",
                               resume_marker=("manifest.json", "*/manifest.json"))  # fmt: skip
    data = _study(args)
    runs: list[tuple[str, object, pop.PopulationParams, Path | None]] = [("", None, params, out)]
    if args.sweep:
        name, values = pop.parse_sweep(args.sweep)
        runs = [
            (name, v, pv, folder) for v, pv, folder in pop.sweep_plan(params, name, values, out)
        ]
    from berenson.social.cli import teacher_factory
    from berenson.social.teacher import population_teacher

    face = teacher_factory(args)(args.seed)
    summaries = []
    for name, value, pv, folder in runs:
        if folder is not None and args.fresh:
            shutil.rmtree(folder / "robots", ignore_errors=True)
            (folder / "manifest.json").unlink(missing_ok=True)
        result = pop.run_population(
            data,
            pv,
            spec=spec,
            rng=args.seed,
            out_dir=folder,
            workers=args.workers,
            scheduler=args.scheduler,
            max_retries=args.retries,
            progress=not args.quiet,
            t2_teacher=None if face is None else population_teacher(face),
            keep_records=folder is None,  # with a folder the records stay there only
        )
        # the statistics in one pass over the records (the folder's, read one at a time)
        run_info = {"resumed": result.resumed, "retried": result.retried,
                    "seconds": result.seconds}  # fmt: skip
        if folder is None:
            summary, per_image = analyse_records(result.robots, result.study, **run_info)
        else:
            summary, per_image = analyse_folder(folder, result.study, result.plans,
                                                csv_folder=folder, **run_info)  # fmt: skip
        summary["seed"] = args.seed
        summary.update({"teacher": "mouse"} if face is None else face.summary())
        if folder is not None:
            write_report(summary, per_image, folder)
        if name:
            print(f"--- {name} = {value}")
            summary["sweep"] = {"field": name, "value": value}
        _print(summary, result)
        summaries.append(summary)
    if args.sweep and out is not None:
        write_text(out / "sweep.csv", _sweep_csv(summaries))
    if args.json:
        write_json(args.json, clean_json(summaries if args.sweep else summaries[0]))
    return 0


def _sweep_csv(summaries: list[dict]) -> str:
    cols = ["mean_iterations", "deviation", "mean_min_iterations", "successes"]
    head = ["field", "value", "fisher_p", "p2_more", "p1_more", "lab_before", "lab_after"]
    head += [f"{p}_{c}" for p in ("P", "P1", "P2") for c in cols]
    lines = [",".join(head)]
    for s in summaries:
        lab, m = s["lab_recognition"], s["mad_comparison"]
        row = [s["sweep"]["field"], s["sweep"]["value"], s["fisher_p"], m["p2_more"], m["p1_more"],
               lab["before"], lab["after"]]  # fmt: skip
        row += [s["populations"][p][c] for p in ("P", "P1", "P2") for c in cols]
        lines.append(",".join("" if v is None else str(v) for v in row))
    return "\n".join(lines) + "\n"


def _print(s: dict, result) -> None:
    pops = s["populations"]
    print(
        f"{s['n_robots']} robots, {s['n_test_images']} test images, cap {s['cap']} "
        f"({result.resumed} resumed, {result.retried} retried, {result.seconds:.1f} s)"
    )
    before = s["before_t2"]
    print(f"{'':24}{'P':>8}{'P1':>8}{'P2':>8}   same robots after T1: {'P1':>6}{'P2':>8}")
    for key, name in (
        ("mean_iterations", "mean of iterations"),
        ("deviation", "deviation"),
        ("mean_min_iterations", "mean of min"),
        ("successes", "successes"),
    ):
        print(f"{name:24}" + "".join(f"{pops[p][key]:8.1f}" for p in ("P", "P1", "P2"))
              + " " * 24 + "".join(f"{before[p][key]:8.1f}" for p in ("P1", "P2")))  # fmt: skip
    m = s["mad_comparison"]
    print(
        f"MAD P2 > P1 on {m['p2_more']}, P1 > P2 on {m['p1_more']}, identical {m['identical']} "
        f"of N = {m['n_trials']}; Fisher p = {s['fisher_p']:.3g}"
    )
    n_p1 = sum(1 for r in s["table1"] if r["role"] == "P1")
    print(
        f"P1 keeps {100 * s['p1_same_answer_fraction']:.1f} % of its answers from P "
        f"({s['p1_robots_unchanged']} of {n_p1} robots unchanged)"
    )
    if s.get("teacher") == "face":
        print(f"taught by faces: {100 * s['face_readings_right']:.1f} % of {s['face_readings']} "
              "museum expressions read as meant")  # fmt: skip
    lab = s["lab_recognition"]
    if lab["before"] is not None:
        print(
            f"P2 lab recognition {100 * lab['before']:.1f} % before, {100 * lab['after']:.1f} % after; "
            f"museum learned {100 * lab['museum_learned']:.1f} %"
        )
