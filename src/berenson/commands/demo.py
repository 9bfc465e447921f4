"""``berenson demo``: teach Berenson in the simulated museum, let it visit, write the report."""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Callable, Iterator
from pathlib import Path

from berenson.commands._common import finite_float, seed_int
from berenson.errors import BerensonError

HELP = "teach Berenson, let it visit the simulated museum alone, and write an HTML report"


#: What ``--without`` can switch off.
WITHOUT = (
    "appreciation", "route", "exploration", "far-teaching", "unblock", "stop-release", "stop-gate",
)  # fmt: skip


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--minutes",
        type=finite_float(),
        default=6.0,
        help="simulated minutes of visit (default 6: the robot tours the three rooms)",
    )
    p.add_argument("--seed", type=seed_int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--museum", metavar="FILE", default=None, help="museum file (default: the built-in museum)"
    )
    p.add_argument(
        "--out", metavar="DIR", default="out/demo", help="report folder (default out/demo)"
    )
    p.add_argument(
        "--habituation",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="stop in front of liked artworks for a while (default on; --no-habituation: off)",
    )
    p.add_argument(
        "--model",
        choices=("nm", "om"),
        default="nm",
        help="the brain's read-out: nm (normalisation + competition, default) or om (old model)",
    )
    p.add_argument(
        "--show-doubt", action="store_true",
        help="show on the face when the views are ambiguous (asymmetric brows; the seeds' future work)",
    )  # fmt: skip
    p.add_argument(
        "--vision-hz",
        type=finite_float(),
        default=15.0,
        help="camera frames per second (default 15, seeds)",
    )
    p.add_argument(
        "--head-port", metavar="PORT", default=None, help="SSC-32 serial port for the real head"
    )
    p.add_argument(
        "--without", action="append", choices=WITHOUT, default=[], metavar="PART",
        help="switch a part off, for ablations (repeatable): the behaviours appreciation, route, "
             "exploration; far-teaching (teach from 1.5-3 m only), unblock (no turning clear of "
             "a contact), stop-release (every stop lasts its full time), stop-gate (a stop needs no "
             "mostly liked view)",
    )  # fmt: skip
    p.add_argument(
        "--repeat", type=int, default=1, metavar="N",
        help="visit N times with seeds SEED..SEED+N-1 (reports in DIR/seed_K, pooled in DIR/seeds.html)",
    )  # fmt: skip
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty --out folder (replacing only the demo's files)")  # fmt: skip
    p.add_argument(
        "--workers", type=int, default=1, metavar="K",
        help="with --repeat: run the visits on K local processes (same results; a rerun resumes)",
    )  # fmt: skip
    p.add_argument(
        "--scheduler", metavar="tcp://HOST:PORT", default=None,
        help="with --repeat: run the visits on this Dask cluster",
    )  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--live", action="store_true",
        help="watch and steer the visit in a web page (needs the [live] extra; paced to real time)",
    )  # fmt: skip
    p.add_argument(
        "--host", default="127.0.0.1", help="--live: address to listen on (default 127.0.0.1)"
    )
    p.add_argument(
        "--port", type=int, default=8765, help="--live: port (default 8765; 0: any free one)"
    )
    p.add_argument("--no-video", action="store_true", help="no video of the visit in the report")
    from berenson.social.cli import add_teacher_options

    add_teacher_options(p)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from berenson.experiments.visit.report import write_report, write_seeds_report
    from berenson.experiments.visit.run import VisitParams, run_visit, summarise_visits
    from berenson.experiments.visit.text import pooled_lines, seed_line

    if not (math.isfinite(args.minutes) and 0 < args.minutes <= 600):
        raise BerensonError(f"must be in (0, 600], got {args.minutes:g}", path="--minutes")
    if not (math.isfinite(args.vision_hz) and 0 < args.vision_hz <= 60):
        raise BerensonError(f"must be in (0, 60], got {args.vision_hz:g}", path="--vision-hz")
    if not 1 <= args.repeat <= 1000:
        raise BerensonError(f"must be in [1, 1000], got {args.repeat}", path="--repeat")
    from berenson.io import check_output_dir

    check_output_dir(args.out, "--out", force=args.force, command="demo")
    if args.teacher == "face" and args.repeat > 1 and (args.workers != 1 or args.scheduler):
        raise BerensonError(
            "the face teacher's visits run in this process; drop --workers/--scheduler",
            path="--teacher",
        )
    if args.head_port is not None and args.repeat > 1 and (args.workers != 1 or args.scheduler):
        raise BerensonError(
            "parallel visits drive no real head; drop --workers/--scheduler", path="--head-port"
        )
    if args.head_port is not None:  # a port named but not there is an error, not a fallback
        from berenson.body.ssc32 import SSC32

        SSC32(args.head_port).close()
    museum = None
    if args.museum is not None:
        from berenson.world.museum import load_museum

        museum = load_museum(args.museum)
    console = Console(stderr=True)
    from berenson.body.head import HeadParams

    params = VisitParams(
        visit_s=args.minutes * 60.0, vision_hz=args.vision_hz, habituation=args.habituation,
        motor=_motor_params(args.without), head=HeadParams(show_doubt=args.show_doubt),
        brain_model=args.model,
        **({"far_teach_distances_m": ()} if "far-teaching" in args.without else {}),
    )  # fmt: skip

    def warn(msg: str) -> None:
        console.print(f"[yellow]berenson: warning: {msg}[/yellow]")

    seeds = [args.seed + k for k in range(args.repeat)]
    if args.live and args.repeat > 1:
        raise BerensonError("watches one visit; leave --repeat out", path="--live")
    if not 0 <= args.port <= 65535:
        raise BerensonError(f"must be in [0, 65535], got {args.port}", path="--port")
    from berenson.live.session import VisitSession

    quiet = args.quiet or not console.is_terminal
    from berenson.social.cli import teacher_factory

    make_teacher = teacher_factory(args)
    summaries = []
    parallel = len(seeds) > 1 and (args.workers != 1 or args.scheduler is not None)
    if parallel:
        summaries = _run_parallel(args, params, museum, seeds, quiet)
    with _progress(console, quiet or parallel, params.visit_s * len(seeds)) as update:
        for k, seed in enumerate([] if parallel else seeds):
            out = Path(args.out) if len(seeds) == 1 else Path(args.out) / f"seed_{seed}"
            with VisitSession(
                live=args.live, video=not args.no_video, host=args.host, port=args.port
            ) as session:
                result = run_visit(
                    params,
                    museum=museum,
                    rng=seed,
                    head_port=args.head_port,
                    warn=warn,
                    progress=lambda t, k=k: update(k * params.visit_s + t),
                    observer=session.observer,
                    teacher=make_teacher(seed),
                )
                video = session.write_video(out)
                if video is not None:
                    result.summary["video"] = video.name
                files = write_report(result, out)
                session.finished(files["html"])
            summaries.append(result.summary)
            if len(seeds) == 1:
                _print_visit(result, files)
            else:
                print(seed_line(seed, result.summary), flush=True)
    if len(seeds) > 1:
        agg = summarise_visits(summaries, seeds)
        files = write_seeds_report(agg, args.out)
        print("\n".join(pooled_lines(agg, summaries)))
        if params.head.show_doubt:
            print(_doubt_line(agg["doubt_frames"], agg["expression_agreement_doubtful_pooled"],
                              agg["expression_agreement_clear_pooled"], digits=1))  # fmt: skip
        print(f"  report: {files['html']}  summary: {files['json']}")
    return 0


def _run_parallel(args: argparse.Namespace, params, museum, seeds: list[int], quiet: bool) -> list:
    """The visits on local processes or Dask (experiments.visit.parallel): summaries in seed order."""
    from berenson.experiments.visit.parallel import run_visits

    if args.workers < 1:
        raise BerensonError(f"must be >= 1, got {args.workers}", path="--workers")
    if args.head_port is not None:
        raise BerensonError(
            "parallel visits drive no real head; drop --workers/--scheduler", path="--head-port"
        )
    summaries = run_visits(params, seeds, args.out, museum=museum, workers=args.workers,
                           scheduler=args.scheduler, progress=not quiet)  # fmt: skip
    from berenson.experiments.visit.text import seed_line

    for seed, s in zip(seeds, summaries, strict=True):
        print(seed_line(seed, s), flush=True)
    return summaries


def _motor_params(without: list[str]):
    """Motor parameters with the named behaviours switched off (``--without``)."""
    from dataclasses import replace

    from berenson.motor.controller import MotorParams

    mp = MotorParams()
    if "unblock" in without:
        mp = replace(mp, unblock_s=0.0)
    if "stop-release" in without:
        mp = replace(mp, habituation=replace(mp.habituation, release_attraction=0.0))
    if "stop-gate" in without:
        mp = replace(mp, habituation=replace(mp.habituation, liked_share_min=0.0))
    if "appreciation" in without:
        mp = replace(mp, behaviours=replace(mp.behaviours, appreciation_gain=0.0))
    if "route" in without:
        mp = replace(mp, use_route=False)
    if "exploration" in without:
        mp = replace(mp, use_exploration=False)
    return mp


@contextlib.contextmanager
def _progress(console, quiet: bool, total_s: float) -> Iterator[Callable[[float], None]]:
    from berenson.progress import progress_bar

    with progress_bar(total_s, "visiting", enabled=not quiet, unit="s") as bar:
        yield bar.update


def _print_visit(result, files: dict) -> None:
    from berenson.experiments.visit.text import visit_lines

    s = result.summary
    print("\n".join(visit_lines(result)))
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
