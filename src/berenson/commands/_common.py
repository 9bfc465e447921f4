"""Options and output shared by the recognition commands (learn, test, eval)."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Iterable

from berenson.errors import BerensonError


def finite_float(
    low: float | None = None, high: float | None = None, *, low_open: bool = False
) -> Callable[[str], float]:
    """An argparse ``type`` for a finite float in ``[low, high]`` (NaN and inf refused).

    argparse prints its error as one line and exits with status 2.
    """

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
        if low is not None and (value < low or (low_open and value == low)):
            raise argparse.ArgumentTypeError(
                f"must be {'>' if low_open else '>='} {low:g}, got {text}"
            )
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"must be <= {high:g}, got {text}")
        return value

    parse.__name__ = "number"  # argparse's message: "invalid number value"
    return parse


def int_in(low: int | None = None, high: int | None = None) -> Callable[[str], int]:
    """An argparse ``type`` for an integer in ``[low, high]``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if low is not None and value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {text}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"must be <= {high}, got {text}")
        return value

    parse.__name__ = "integer"
    return parse


#: A seed: numpy's generators take non-negative integers.
seed_int = int_in(0)


def add_model_options(
    p: argparse.ArgumentParser, *, default_model: str | None = "nm", seed: bool = True
) -> None:
    """``--model``, ``--readout``, ``--seed`` (when it changes something), ``--json``, ``--quiet``."""
    from berenson.brain.where import MODELS, READOUTS

    p.add_argument("--model", choices=MODELS, default=default_model,
                   help="where the position comes from: nm (value modulation, normalisation, "
                        "competition; default), npvi (no competition), pvi (value modulation "
                        "only), pi = om (the seeds' old model: position integration, no value), "
                        "om-valence (the first implementation's OM: PVI's overall winner)")  # fmt: skip
    p.add_argument("--readout", choices=READOUTS, default=None,
                   help="what (the seeds, default): label from the what channel, position in "
                        "its row; where-winner: the field's overall (value, position) winner")  # fmt: skip
    if seed:
        p.add_argument(
            "--seed", type=seed_int, default=0, help="seed of the learning order (default 0)"
        )
    p.add_argument(
        "--json", metavar="PATH", help="write the results as JSON ('-': standard output)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_test_options(p: argparse.ArgumentParser) -> None:
    """``--tolerance``, ``--plots``."""
    p.add_argument("--tolerance", type=finite_float(0), default=30.0, metavar="PX",
                   help="located if within this many pixels of the true centre (default 30)")  # fmt: skip
    p.add_argument(
        "--plots", metavar="DIR", help="write Figure 8, Figure 9 and example images here"
    )
    p.add_argument("--force", action="store_true",
                   help="write the plots into a non-empty --plots folder (replacing only them)")  # fmt: skip


def add_brain_options(p: argparse.ArgumentParser) -> None:
    """Model parameters a user may want to change from the command line."""
    g = p.add_argument_group("model parameters")
    g.add_argument("--labels", metavar="A,B,...",
                   help="the value set (default: the four emotional values, or the labels found)")  # fmt: skip
    g.add_argument("--normalisation-a", type=finite_float(), metavar="A",
                   help="normalisation constant A")  # fmt: skip
    g.add_argument("--sigma", type=finite_float(), metavar="NEURONS",
                   help="where-channel Gaussian sd")  # fmt: skip
    g.add_argument("--eps1", type=finite_float(),
                   help="learning rate of the conditioning (default 0.3)")  # fmt: skip
    g.add_argument("--field", choices=("separable", "joint"),
                   help="where channel: separable x then y (the seeds, default) or joint 2-D")  # fmt: skip
    g.add_argument("--saliency", choices=("off-centre", "on-centre"),
                   help="saliency filter on the gradient: off-centre (the seeds, default) or "
                        "on-centre")  # fmt: skip
    g.add_argument("--when-full", choices=("redundant", "adapt", "replace", "associate", "freeze"),
                   help="what the full 500-neuron SAW does with a new view (default redundant)")  # fmt: skip


def brain_params(args: argparse.Namespace):
    """BrainParams from the command-line options (defaults: the seeds')."""
    from berenson.brain import BrainParams, WhereParams

    base = BrainParams()
    where = base.where
    changes = {}
    if getattr(args, "normalisation_a", None) is not None:
        changes["normalisation_a"] = args.normalisation_a
    if getattr(args, "sigma", None) is not None:
        changes["sigma"] = args.sigma
    if getattr(args, "field", None) is not None:
        changes["field"] = args.field
    try:
        if changes:
            where = WhereParams(**{**where.__dict__, **changes})
        kw = {"where": where, "model": args.model or "nm"}
        if getattr(args, "readout", None) is not None:
            kw["readout"] = args.readout
        if getattr(args, "saliency", None) is not None:
            from dataclasses import replace

            kw["frontend"] = replace(base.frontend, saliency_filter=args.saliency)
        if getattr(args, "when_full", None) is not None:
            from dataclasses import replace

            kw["saw"] = replace(base.saw, when_full=args.when_full)
        if getattr(args, "eps1", None) is not None:
            kw["eps1"] = args.eps1
        return base.replace(**kw)
    except ValueError as exc:
        raise BerensonError(f"bad model parameter: {exc}") from None


def parse_labels(args: argparse.Namespace) -> tuple[str, ...] | None:
    """``--labels a,b,c`` as a tuple (None when not given)."""
    if not getattr(args, "labels", None):
        return None
    labs = tuple(x.strip() for x in args.labels.split(",") if x.strip())
    if not labs or len(set(labs)) != len(labs):
        raise BerensonError(f"--labels: give distinct, non-empty labels, got {args.labels!r}")
    return labs


def check_outputs(
    outputs: Iterable[tuple[str | os.PathLike[str] | None, str]],
    *,
    inputs: Iterable[str | os.PathLike[str] | None] = (),
    stdout_ok: tuple[str, ...] = ("--json",),
) -> None:
    """The output policy for output files, applied before any work (see berenson.io).

    ``outputs`` are ``(path, option)`` pairs; ``-`` is standard output for the options in
    ``stdout_ok``.
    """
    from berenson.io import check_distinct_outputs, check_output_file

    outputs = list(outputs)
    inputs = list(inputs)
    for path, option in outputs:
        check_output_file(path, option, inputs=inputs, allow_stdout=option in stdout_ok)
    check_distinct_outputs(outputs)


def check_output_path(path: str | None, option: str, *, inputs: Iterable[str | None] = ()) -> None:
    """Fail early (before any work) if an output file cannot be written (one path)."""
    check_outputs([(path, option)], inputs=inputs)


def prepare_plots(args: argparse.Namespace) -> None:
    """Check the ``--plots`` folder before any work (the output policy)."""
    if getattr(args, "plots", None):
        from berenson.io import check_output_dir

        check_output_dir(args.plots, "--plots", force=getattr(args, "force", False),
                           command=getattr(args, "command", "test"))  # fmt: skip


def print_summaries(summaries: list[dict], *, title: str) -> None:
    """A table of the main figures, one column per model."""
    from rich.console import Console
    from rich.table import Table

    t = Table(title=title)
    t.add_column("figure")
    for s in summaries:
        t.add_column(s["model"].upper(), justify="right")

    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.1f} %"

    def px(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f} px"

    t.add_row("test images", *[str(s["n"]) for s in summaries])
    t.add_row(
        "label right", *[f"{pct(s['label_accuracy'])} ({s['label_count']})" for s in summaries]
    )
    t.add_row(
        f"label right and within {summaries[0]['tolerance_px']:g} px",
        *[f"{pct(s['located_accuracy'])} ({s['located_count']})" for s in summaries],
    )
    t.add_row(
        "well located of recognised", *[pct(s["well_located_of_recognised"]) for s in summaries]
    )
    t.add_row("recognised (label right)", *[str(s["recognised"]) for s in summaries])
    t.add_row("position error mean", *[px(s["position_error_mean_px"]) for s in summaries])
    t.add_row("position error sd", *[px(s["position_error_sd_px"]) for s in summaries])
    t.add_row("x error mean", *[px(s["position_error_x_mean_px"]) for s in summaries])
    t.add_row("x error sd", *[px(s["position_error_x_sd_px"]) for s in summaries])
    t.add_row("test images / s", *[f"{s['test_images_per_s']:.0f}" for s in summaries])
    Console().print(t)
    objs = sorted(summaries[0]["per_object"])
    if objs:
        o = Table(title="per object (label / located)")
        o.add_column("object")
        o.add_column("n", justify="right")
        for s in summaries:
            o.add_column(s["model"].upper(), justify="right")
        for name in objs:
            row = [name, str(summaries[0]["per_object"][name]["n"])]
            for s in summaries:
                d = s["per_object"][name]
                row.append(f"{100 * d['label']:.0f} % / {100 * d['located']:.0f} %")
            o.add_row(*row)
        Console().print(o)
