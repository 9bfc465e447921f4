"""``berenson scenes``: build a recognition benchmark (images + learn.csv/test.csv)."""

from __future__ import annotations

import argparse

from berenson.commands._common import seed_int
from berenson.errors import BerensonError

DEFAULT_LABELS = "positive,negative,neutral,surprise"
HELP = "build recognition scenes (COIL objects, paintings on walls, built-in or your images)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("out_dir", metavar="OUT_DIR", help="folder to write (must be empty or new)")
    p.add_argument(
        "--kind",
        choices=("coil", "paintings", "builtin", "folder", "multi", "multi-paintings", "museum"),
        required=True,
        help="coil: COIL-100 objects in clutter; paintings: paintings on museum walls; "
        "builtin: scikit-image's images on walls (no data needed); folder: your images "
        "as artworks; multi: two or three learned objects of different values per view in "
        "textured clutter, with neutral and two-valued objects (scikit-image's images, or "
        "--source DIR); multi-paintings: the same with the shared dev paintings; museum: the "
        "simulated camera's views of the built-in museum, two or more artworks in each test "
        "view (--test-per-object x 13 test views)",
    )
    p.add_argument(
        "--source",
        metavar="DIR",
        help="image folder (default: the shared dev data for coil/paintings; needed for folder)",
    )
    p.add_argument("--objects", type=int, default=None,
                   help="objects (default 13; with --kind folder, 13 or all images if fewer; "
                        "multi: 6 targets)")  # fmt: skip
    p.add_argument("--learn-per-object", type=int, default=10, help="learning images (default 10)")
    p.add_argument(
        "--test-per-object", type=int, help="test images (default 100; multi: 20 per target)"
    )
    p.add_argument("--seed", type=seed_int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--labels",
        default=DEFAULT_LABELS,
        help="comma-separated values to learn (default positive,negative,neutral,surprise)",
    )
    p.add_argument(
        "--param",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="override a scene parameter, e.g. test_yaw_deg=45 or test_scale=0.8,1.2 "
        "(repeatable; see docs/scenes.md for the names)",
    )
    p.add_argument(
        "--force", action="store_true", help="rebuild over an earlier scenes folder at OUT_DIR"
    )
    p.add_argument("--no-preview", action="store_true", help="do not write preview.png")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def parse_params(items: list[str], cls: type | None = None) -> object:
    """``SceneParams`` (or ``cls``, e.g. ``MultiParams``) with ``NAME=VALUE`` overrides
    (ranges as ``LOW,HIGH``)."""
    import dataclasses

    from berenson.experiments.scenes import SceneParams

    cls = cls or SceneParams
    fields = {f.name: f for f in dataclasses.fields(cls)}
    defaults = cls()
    changes: dict[str, object] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or name not in fields:
            raise BerensonError(
                f"expected NAME=VALUE with NAME one of {', '.join(fields)}; got {item!r}",
                path="--param",
            )
        default = getattr(defaults, name)
        try:
            if isinstance(default, bool):
                if text.strip().lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(text)
                value: object = text.strip().lower() in ("true", "1", "yes")
            elif isinstance(default, tuple):
                parts = [t.strip() for t in text.split(",")]
                kind = type(default[0])
                value = tuple(kind(float(t)) if kind is int else kind(t) for t in parts)
            elif isinstance(default, int):
                value = int(text)
            else:
                value = float(text)
        except ValueError:
            raise BerensonError(f"{name}: cannot read {text!r}", path="--param") from None
        changes[name] = value
    try:
        return cls(**changes)
    except ValueError as exc:
        raise BerensonError(str(exc), path="--param") from None


def _or(value: int | None, default: int) -> int:
    return default if value is None else value


def run(args: argparse.Namespace) -> int:
    from berenson.experiments.scenes import build_scenes

    labels = [s.strip() for s in str(args.labels).split(",")]
    if any(not s for s in labels):
        raise BerensonError(f"empty label in {args.labels!r}", path="--labels")
    if args.kind == "museum":
        from berenson.experiments.scenes.museum import build_museum_scenes

        if args.labels != DEFAULT_LABELS or args.source or args.param:
            raise BerensonError("--kind museum takes no --labels, --source or --param")
        scenes = build_museum_scenes(
            args.out_dir, test_views=13 * _or(args.test_per_object, 20), rng=args.seed,
            progress=not args.quiet, overwrite=args.force,
        )  # fmt: skip
        return _done(scenes, args)
    if args.kind.startswith("multi"):
        from berenson.experiments.scenes.multi import MultiParams, build_multi_scenes

        if args.labels != DEFAULT_LABELS:
            raise BerensonError("the multi kinds use the four emotional values", path="--labels")
        scenes = build_multi_scenes(
            args.out_dir, kind=args.kind, source=args.source, n_objects=_or(args.objects, 6),
            learn_per_object=args.learn_per_object, test_per_object=_or(args.test_per_object, 20),
            params=parse_params(args.param, MultiParams), rng=args.seed,
            progress=not args.quiet, overwrite=args.force,
        )  # fmt: skip
        return _done(scenes, args)
    params = parse_params(args.param)
    scenes = build_scenes(
        args.out_dir,
        kind=args.kind,
        source=args.source,
        n_objects=args.objects,  # None: 13, or every image of a smaller folder
        learn_per_object=args.learn_per_object,
        test_per_object=_or(args.test_per_object, 100),
        labels=labels,
        params=params,
        rng=args.seed,
        progress=not args.quiet,
        overwrite=args.force,
    )
    return _done(scenes, args)


def _done(scenes, args: argparse.Namespace) -> int:
    from rich.console import Console

    from berenson.experiments.scenes import preview

    if not args.no_preview:
        preview(scenes, scenes.out_dir / "preview.png")
    con = Console(highlight=False)
    counts: dict[str, int] = {}
    for o in scenes.objects:
        counts[o.label] = counts.get(o.label, 0) + 1
    con.print(
        f"{scenes.n_learn} learning and {scenes.n_test} test images of "
        f"{len(scenes.objects)} objects ({', '.join(f'{k} {v}' for k, v in counts.items())})"
    )
    con.print(f"  {scenes.learn_csv}\n  {scenes.test_csv}\n  {scenes.json_path}")
    return 0
