"""``berenson imitation``: play the imitation game and save the robot's ISP brain (fer file)."""

from __future__ import annotations

import argparse

from berenson.commands._common import finite_float, seed_int

HELP = "play the imitation game (the robot shows expressions, a partner imitates) and save the face reader"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--faces", metavar="DIR",
                   help="faces folder (PERSON_EXPRESSION.png, Yale naming; default: built-in drawn faces)")  # fmt: skip
    p.add_argument("--persons", metavar="A,B,...",
                   help="who plays, taking turns (default: the first half of the persons; the rest stay strangers)")  # fmt: skip
    p.add_argument(
        "--minutes",
        type=finite_float(),
        default=3.0,
        help="length of the game (default 3; seeds 2-3)",
    )
    p.add_argument(
        "--frame-hz",
        type=finite_float(),
        default=10.0,
        help="frames learned per second (default 10)",
    )
    p.add_argument(
        "--wrong", type=finite_float(), default=0.0, help="share of wrong imitations (default 0)"
    )
    p.add_argument(
        "--absent", type=finite_float(), default=0.0, help="share of absent imitations (default 0)"
    )
    p.add_argument(
        "--delay",
        type=finite_float(),
        default=0.5,
        help="partner's reaction delay, s (default 0.5)",
    )
    p.add_argument("--neurons", type=int, default=500, help="SAW neurons (default the seeds' 500)")
    p.add_argument("--saliency", choices=("off-centre", "on-centre"), default=None,
                   help="the ISP front end's saliency filter (default on-centre, chosen on "
                        "the kiosk case; off-centre: the museum's, the seeds' for artworks)")  # fmt: skip
    p.add_argument("--region", choices=("whole", "central"), default="whole",
                   help="where the ISP takes focus points: the whole frame (the seeds', default) "
                        "or a central box (a face kept in the middle of the camera)")  # fmt: skip
    p.add_argument("--box", metavar="HALF_W,HALF_H",
                   help="--region central: the box's half width and height in px of the 320 x 240 "
                        "frame (default the front end's 80,60; 50,60 holds eyes, nose and mouth "
                        "of a face at arm's length)")  # fmt: skip
    p.add_argument("--seed", type=seed_int, default=0, help="random seed (default 0)")
    p.add_argument("-o", "--output", required=True, metavar="FER.npz", help="fer file to write")
    p.add_argument("--json", metavar="PATH", help="also write a summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from berenson.commands._common import check_output_path
    from berenson.errors import BerensonError
    from berenson.io import write_json
    from berenson.progress import track
    from berenson.social.game import GameParams
    from berenson.social.isp import ISPParams
    from berenson.social.partner import PartnerParams
    from berenson.social.teacher import faces_from, game_persons, play_game

    check_output_path(args.output, "--output")
    check_output_path(args.json, "--json")
    try:
        game = GameParams(minutes=args.minutes, frame_hz=args.frame_hz)
        partner = PartnerParams(
            wrong_share=args.wrong, absent_share=args.absent, delay_s=args.delay
        )
        base = ISPParams()
        isp_params = replace(base, saw=replace(base.saw, n_max=args.neurons))
        fe = {}
        if args.saliency is not None:
            fe["saliency_filter"] = args.saliency
        if args.box is not None:
            if args.region != "central":
                raise BerensonError("--box needs --region central", path="--box")
            fe["central_half_width_px"], fe["central_half_height_px"] = _box(args.box)
        isp_params = replace(isp_params, region=args.region, frontend=replace(base.frontend, **fe))
    except ValueError as exc:
        raise BerensonError(f"bad option: {exc}") from None
    faces = faces_from(args.faces)
    if args.persons:
        persons = tuple(p.strip() for p in args.persons.split(",") if p.strip())
        unknown = [p for p in persons if p not in faces.persons]
        if unknown:
            raise BerensonError(f"no such person {', '.join(unknown)} (known: {', '.join(faces.persons)})",
                                path="--persons")  # fmt: skip
    else:
        persons = game_persons(faces)
    n = int(game.duration_s * game.frame_hz)
    bar = iter(track(range(n), "imitation game", total=n, enabled=not args.quiet))
    isp = play_game(faces, persons, game=game, partner=partner, isp_params=isp_params,
                    rng=args.seed, progress=lambda t: next(bar, None))  # fmt: skip
    for _ in bar:
        pass
    isp.info["seed"] = args.seed
    isp.save(args.output)
    info = {"fer": str(args.output), "persons": list(persons), "faces": faces.source,
            "minutes": args.minutes, "frames": isp.n_frames_, "neurons": isp.n_neurons, "seed": args.seed}  # fmt: skip
    print(f"played {args.minutes:g} min ({isp.n_frames_} frames) with {', '.join(persons)}: "
          f"{isp.n_neurons} neurons -> {args.output}")  # fmt: skip
    if args.json:
        write_json(args.json, info)
    return 0


def _box(text: str) -> tuple[float, float]:
    """``HALF_W,HALF_H`` -> two positive floats (ValueError otherwise)."""
    parts = text.split(",")
    try:
        w, h = (float(x) for x in parts)
    except ValueError:
        raise ValueError(f"--box wants HALF_W,HALF_H in px, got {text!r}") from None
    return w, h
