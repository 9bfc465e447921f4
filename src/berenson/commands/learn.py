"""``berenson learn LEARN.csv -o brain.npz``: learn a brain from annotated images."""

from __future__ import annotations

import argparse

from berenson.commands._common import (
    add_brain_options,
    add_model_options,
    brain_params,
    check_outputs,
    parse_labels,
)

HELP = "learn a brain from annotated images (CSV: image,label,x,y[,object])"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("learn_csv", metavar="LEARN.csv")
    p.add_argument("-o", "--output", required=True, metavar="BRAIN.npz", help="brain file to write")
    add_model_options(p)
    add_brain_options(p)


def run(args: argparse.Namespace) -> int:
    from berenson.experiments.annotations import read_annotations
    from berenson.experiments.recognition import learn_brain
    from berenson.io import write_json

    check_outputs([(args.output, "--output"), (args.json, "--json")], inputs=[args.learn_csv])
    rows = read_annotations(args.learn_csv)
    brain = learn_brain(rows, args.learn_csv, params=brain_params(args), labels=parse_labels(args),
                        rng=args.seed, progress=not args.quiet)  # fmt: skip
    brain.save(args.output)
    info = {
        "brain": str(args.output),
        "learn_csv": str(args.learn_csv),
        "images": len(rows),
        "labels": list(brain.labels),
        "neurons": brain.n_neurons,
        "model": brain.params.model,
        "seed": args.seed,
    }
    print(
        f"learned {len(rows)} images, {brain.n_neurons} neurons, values {', '.join(brain.labels)} -> {args.output}"
    )
    if args.json:
        write_json(args.json, info)
    return 0
