"""``berenson eval LEARN.csv TEST.csv``: learn a brain, then test it."""

from __future__ import annotations

import argparse

from berenson.commands._common import (
    add_brain_options,
    add_model_options,
    add_test_options,
    brain_params,
    check_outputs,
    parse_labels,
    prepare_plots,
)

HELP = "learn from one annotated set and test on another (learn + test)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("learn_csv", metavar="LEARN.csv")
    p.add_argument("test_csv", metavar="TEST.csv")
    p.add_argument("-o", "--output", metavar="BRAIN.npz", help="also save the learned brain")
    add_model_options(p)
    add_test_options(p)
    add_brain_options(p)


def run(args: argparse.Namespace) -> int:
    from berenson.commands.test import report
    from berenson.experiments.annotations import check_labels, infer_labels, read_annotations
    from berenson.experiments.recognition import learn_brain

    check_outputs([(args.json, "--json"), (args.output, "--output")],
                  inputs=[args.learn_csv, args.test_csv])  # fmt: skip
    prepare_plots(args)
    learn_rows = read_annotations(args.learn_csv)
    test_rows = read_annotations(args.test_csv, require_centre=True)
    labels = parse_labels(args) or infer_labels(learn_rows)
    check_labels(test_rows, labels, args.test_csv)
    brain = learn_brain(learn_rows, args.learn_csv, params=brain_params(args), labels=labels,
                        rng=args.seed, progress=not args.quiet)  # fmt: skip
    status = report(
        brain, test_rows, args, brain.params.model, source={"learn_csv": str(args.learn_csv)}
    )
    if args.output:  # only once the test set has been read and checked
        brain.save(args.output)
    return status
