"""``berenson test brain.npz TEST.csv``: test a learned brain on annotated images."""

from __future__ import annotations

import argparse

from berenson.commands._common import (
    add_model_options,
    add_test_options,
    check_outputs,
    prepare_plots,
)

HELP = "test a learned brain on annotated images and print the recognition figures"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("brain", metavar="BRAIN.npz")
    p.add_argument("test_csv", metavar="TEST.csv")
    add_model_options(p, default_model=None, seed=False)  # testing draws nothing at random
    add_test_options(p)


def run(args: argparse.Namespace) -> int:
    from berenson.brain import Brain
    from berenson.experiments.annotations import read_annotations

    check_outputs([(args.json, "--json")], inputs=[args.brain, args.test_csv])
    prepare_plots(args)
    brain = Brain.load(args.brain)
    rows = read_annotations(args.test_csv, require_centre=True)
    from berenson.brain.where import canonical_model

    model = canonical_model(args.model or brain.params.model)
    return report(brain, rows, args, model, source={"brain": str(args.brain)})


def report(brain, rows, args: argparse.Namespace, model: str, *, source: dict) -> int:
    """Evaluate, print the table, write JSON and plots (shared with ``eval``)."""
    from berenson.commands._common import print_summaries
    from berenson.experiments.recognition import evaluate
    from berenson.io import write_json

    if getattr(args, "readout", None):
        brain.params = brain.params.replace(readout=args.readout)
    # with plots, the seeds' comparison: OM (pi) beside NM
    other = "pi" if model != "pi" else "nm"
    models = (model, other) if args.plots else (model,)
    ev = evaluate(brain, rows, args.test_csv, models=models, tolerance_px=args.tolerance,
                  progress=not args.quiet, n_examples=6 if args.plots else 0)  # fmt: skip
    summaries = [ev.summary(m) for m in models]
    print_summaries(
        summaries, title=f"berenson {getattr(args, 'command', 'test')}: {args.test_csv}"
    )
    if args.json:
        out = dict(summaries[0])
        out.update(source)
        out.update({"test_csv": str(args.test_csv), "seed": getattr(args, "seed", None), "labels": list(brain.labels),
                    "neurons": brain.n_neurons})  # fmt: skip
        if len(summaries) > 1:
            out["other_models"] = {s["model"]: s for s in summaries[1:]}
        write_json(args.json, out)
    if args.plots:
        from berenson.experiments.recognition_plots import write_plots

        paths = write_plots(ev, args.plots)
        print(f"wrote {len(paths)} figures to {args.plots}")
    return 0
