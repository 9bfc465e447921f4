"""``berenson demo``: teach Berenson in the simulated museum, let it visit, write the report."""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Callable, Iterator
from pathlib import Path

from berenson.errors import BerensonError

HELP = "teach Berenson, let it visit the simulated museum alone, and write an HTML report"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--minutes", type=float, default=3.0, help="simulated minutes of visit (default 3)"
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--museum", metavar="FILE", default=None, help="museum file (default: the built-in museum)"
    )
    p.add_argument(
        "--out", metavar="DIR", default="out/demo", help="report folder (default out/demo)"
    )
    p.add_argument(
        "--habituation", action="store_true", help="stop in front of liked artworks for a while"
    )
    p.add_argument(
        "--show-doubt", action="store_true",
        help="show on the face when the views are ambiguous (asymmetric brows; the seeds' future work)",
    )  # fmt: skip
    p.add_argument(
        "--vision-hz", type=float, default=15.0, help="camera frames per second (default 15, seeds)"
    )
    p.add_argument(
        "--head-port", metavar="PORT", default=None, help="SSC-32 serial port for the real head"
    )
    p.add_argument(
        "--without", action="append", choices=("appreciation", "route", "exploration"), default=[],
        metavar="BEHAVIOUR",
        help="switch a behaviour off, for ablations (repeatable): appreciation, route, exploration",
    )  # fmt: skip
    p.add_argument(
        "--repeat", type=int, default=1, metavar="N",
        help="visit N times with seeds SEED..SEED+N-1 (reports in DIR/seed_K, pooled in DIR/seeds.html)",
    )  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    from berenson.social.cli import add_teacher_options

    add_teacher_options(p)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from berenson.experiments.visit import VisitParams, run_visit, summarise_visits
    from berenson.experiments.visit_report import write_report, write_seeds_report

    if not (math.isfinite(args.minutes) and 0 < args.minutes <= 600):
        raise BerensonError(f"must be in (0, 600], got {args.minutes:g}", path="--minutes")
    if not (math.isfinite(args.vision_hz) and 0 < args.vision_hz <= 60):
        raise BerensonError(f"must be in (0, 60], got {args.vision_hz:g}", path="--vision-hz")
    museum = None
    if args.museum is not None:
        from berenson.world.museum import load_museum

        museum = load_museum(args.museum)
    console = Console(stderr=True)
    from berenson.body.head import HeadParams

    params = VisitParams(
        visit_s=args.minutes * 60.0, vision_hz=args.vision_hz, habituation=args.habituation,
        motor=_motor_params(args.without), head=HeadParams(show_doubt=args.show_doubt),
    )  # fmt: skip

    def warn(msg: str) -> None:
        console.print(f"[yellow]berenson: warning: {msg}[/yellow]")

    if not 1 <= args.repeat <= 1000:
        raise BerensonError(f"must be in [1, 1000], got {args.repeat}", path="--repeat")
    seeds = [args.seed + k for k in range(args.repeat)]
    quiet = args.quiet or not console.is_terminal
    from berenson.social.cli import teacher_factory

    make_teacher = teacher_factory(args)
    summaries = []
    with _progress(console, quiet, params.visit_s * len(seeds)) as update:
        for k, seed in enumerate(seeds):
            out = Path(args.out) if len(seeds) == 1 else Path(args.out) / f"seed_{seed}"
            result = run_visit(params, museum=museum, rng=seed, head_port=args.head_port, warn=warn,
                               progress=lambda t, k=k: update(k * params.visit_s + t),
                               teacher=make_teacher(seed))  # fmt: skip
            files = write_report(result, out)
            summaries.append(result.summary)
            if len(seeds) == 1:
                _print_visit(result, files)
            else:
                s = result.summary
                agree = s["expression_agreement"]
                print(f"seed {seed}: approach ratio {s['approach_ratio']:.2f} (liked {s['time_near_liked_s']:.0f} s, "
                      f"disliked {s['time_near_disliked_s']:.0f} s), face {'n/a' if agree is None else f'{100 * agree:.0f} %'} "
                      f"of {s['agreement_frames']} frames, {s['collisions']} collisions")  # fmt: skip
    if len(seeds) > 1:
        agg = summarise_visits(summaries, seeds)
        files = write_seeds_report(agg, args.out)
        pooled = agg["expression_agreement_pooled"]
        print(f"{len(seeds)} visits: approach ratio pooled {agg['approach_ratio_pooled']:.2f}, median "
              f"{agg['approach_ratio_median']:.2f}, above 1 in {agg['seeds_with_approach_ratio_above_1']} of {len(seeds)}; "
              f"face agreed in {'n/a' if pooled is None else f'{100 * pooled:.1f} %'} of {agg['agreement_frames']} frames; "
              f"{agg['collisions']} collisions")  # fmt: skip
        if params.head.show_doubt:
            print(_doubt_line(agg["doubt_frames"], agg["expression_agreement_doubtful_pooled"],
                              agg["expression_agreement_clear_pooled"], digits=1))  # fmt: skip
        print(f"  report: {files['html']}  summary: {files['json']}")
    return 0


def _motor_params(without: list[str]):
    """Motor parameters with the named behaviours switched off (``--without``)."""
    from dataclasses import replace

    from berenson.motor.controller import MotorParams

    mp = MotorParams()
    if "appreciation" in without:
        mp = replace(mp, behaviours=replace(mp.behaviours, appreciation_gain=0.0))
    if "route" in without:
        mp = replace(mp, use_route=False)
    if "exploration" in without:
        mp = replace(mp, use_exploration=False)
    return mp


@contextlib.contextmanager
def _progress(console, quiet: bool, total_s: float) -> Iterator[Callable[[float], None]]:
    if quiet:
        yield lambda t: None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed:.0f}/{task.total:.0f} s"),
                  TimeRemainingColumn(), console=console, transient=True) as prog:  # fmt: skip
        task = prog.add_task("visiting", total=total_s)
        yield lambda t: prog.update(task, completed=t)


def _print_visit(result, files: dict) -> None:
    s = result.summary
    agree = s["expression_agreement"]
    print(f"Berenson learned {s['taught_views']} views of {len(result.taught)} artworks "
          f"({sum(v == 'positive' for v in result.taught.values())} liked, "
          f"{sum(v == 'negative' for v in result.taught.values())} disliked), then visited for {s['visit_s']:.0f} s.")  # fmt: skip
    print(f"  walked {s['distance_m']:.1f} m, {s['collisions']} collisions; near liked artworks "
          f"{s['time_near_liked_s']:.0f} s, near disliked {s['time_near_disliked_s']:.0f} s "
          f"(approach ratio {s['approach_ratio']:.2f})")  # fmt: skip
    print(f"  face agreed with the taught value in "
          f"{'n/a' if agree is None else f'{100 * agree:.0f} %'} of {s['agreement_frames']} frames filled by an artwork; "
          f"head: {s['head']}")  # fmt: skip
    learned = s["expression_agreement_learned"]
    print(
        f"  against what it learned ({100 * s['learned_agrees_with_taught']:.0f} % of artworks learned as taught): "
        f"face {'n/a' if learned is None else f'{100 * learned:.0f} %'}, "
        f"approach ratio {s['approach_ratio_learned']:.2f}"
    )
    if s.get("teacher") == "face":
        right = s["face_readings_right"]
        print(f"  taught by faces: the robot read {100 * right:.0f} % of {s['face_readings']} expressions as meant "
              f"(visitors {', '.join(s['face_visitors'])})")  # fmt: skip
    if s.get("show_doubt"):
        print(_doubt_line(s["doubt_frames"], s["expression_agreement_doubtful"],
                          s["expression_agreement_clear"], digits=0))  # fmt: skip
    print(f"  report: {files['html']}  summary: {files['summary']}")


def _doubt_line(frames: int, doubtful: float | None, clear: float | None, *, digits: int) -> str:
    """The face's doubt against its agreement, for the printed summary."""

    def pct(v: float | None) -> str:
        return "n/a" if v is None else f"{100 * v:.{digits}f} %"

    return f"  doubt shown in {frames} of those frames; face right there {pct(doubtful)}, elsewhere {pct(clear)}"
