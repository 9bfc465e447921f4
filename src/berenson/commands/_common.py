"""Options and output shared by the recognition commands (learn, test, eval)."""

from __future__ import annotations

import argparse
from pathlib import Path

from berenson.errors import BerensonError


def add_model_options(p: argparse.ArgumentParser, *, default_model: str | None = "nm") -> None:
    """``--model``, ``--seed``, ``--json``, ``--quiet``."""
    from berenson.brain.where import MODELS, READOUTS

    p.add_argument("--model", choices=MODELS, default=default_model,
                   help="where the position comes from: nm (value modulation, normalisation, "
                        "competition; default), npvi (no competition), pvi (value modulation "
                        "only), pi = om (the seeds' old model: position integration, no value), "
                        "om-valence (the first implementation's OM: PVI's overall winner)")  # fmt: skip
    p.add_argument("--readout", choices=READOUTS, default=None,
                   help="what (the seeds, default): label from the what channel, position in "
                        "its row; where-winner: the field's overall (value, position) winner")  # fmt: skip
    p.add_argument("--seed", type=int, default=0, help="seed of the learning order (default 0)")
    p.add_argument("--json", metavar="PATH", help="write the results as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_test_options(p: argparse.ArgumentParser) -> None:
    """``--tolerance``, ``--plots``."""
    p.add_argument("--tolerance", type=float, default=30.0, metavar="PX",
                   help="located if within this many pixels of the true centre (default 30)")  # fmt: skip
    p.add_argument(
        "--plots", metavar="DIR", help="write Figure 8, Figure 9 and example images here"
    )


def add_brain_options(p: argparse.ArgumentParser) -> None:
    """Model parameters a user may want to change from the command line."""
    g = p.add_argument_group("model parameters")
    g.add_argument("--labels", metavar="A,B,...",
                   help="the value set (default: the four emotional values, or the labels found)")  # fmt: skip
    g.add_argument("--normalisation-a", type=float, metavar="A", help="normalisation constant A")
    g.add_argument("--sigma", type=float, metavar="NEURONS", help="where-channel Gaussian sd")
    g.add_argument("--eps1", type=float, help="learning rate of the conditioning (default 0.3)")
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


def check_output_path(path: str | None, option: str) -> None:
    """Fail early (before any work) if an output path cannot be written."""
    if not path:
        return
    p = Path(path)
    if p.is_dir():
        raise BerensonError(f"{option} must be a file path, not a folder", path=p)
    parent = p.parent if str(p.parent) else Path(".")
    if parent.exists() and not parent.is_dir():
        raise BerensonError(f"{option}: parent is not a folder", path=parent)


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
