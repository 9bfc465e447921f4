"""Command-line options of the face teacher, shared by ``demo`` and ``population``."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from berenson.commands._common import finite_float


def add_teacher_options(p: argparse.ArgumentParser) -> None:
    """``--teacher``, ``--fer``, ``--faces``, ``--face-visitors``, ``--game-minutes``."""
    g = p.add_argument_group("teacher (social referencing)")
    g.add_argument("--teacher", choices=("mouse", "face"), default="mouse",
                   help="mouse: the two-button mouse (the seeds' museum simplification, default); "
                        "face: the visitor shows a facial expression that the robot reads")  # fmt: skip
    g.add_argument("--fer", metavar="FER.npz",
                   help="face reader from berenson imitation (default: play the game first)")  # fmt: skip
    g.add_argument("--faces", metavar="DIR", dest="teacher_faces",
                   help="visitors' faces folder (default: the built-in drawn faces)")  # fmt: skip
    g.add_argument("--face-visitors", choices=("partners", "strangers"), default="partners",
                   help="who teaches: those who played the game (kiosk case, default) or strangers")  # fmt: skip
    g.add_argument("--game-minutes", type=finite_float(), default=3.0,
                   help="minutes of the imitation game per partner, played without --fer (default 3: "
                        "the seeds' 2-3 minutes with one person; the partners take turns)")  # fmt: skip


def teacher_factory(args: argparse.Namespace) -> Callable[[int], Any]:
    """A ``seed -> teacher`` function: None for the mouse, a FaceTeacher for the face.

    The imitation game (or the fer file) is played/loaded once; each seed gets its own
    visitors' showings.
    """
    from berenson.errors import BerensonError

    if args.teacher == "mouse":
        if args.fer or args.teacher_faces:
            raise BerensonError("--fer and --faces need --teacher face")
        return lambda seed: None
    from berenson.social.game import GameParams
    from berenson.social.isp import ISP
    from berenson.social.teacher import (
        FaceTeacher,
        faces_from,
        game_persons,
        play_game,
        visitor_persons,
    )

    try:
        game = GameParams(minutes=args.game_minutes)
    except ValueError as exc:
        raise BerensonError(f"bad option: {exc}", path="--game-minutes") from None
    faces = faces_from(args.teacher_faces)
    isp = (
        ISP.load(args.fer)
        if args.fer
        else play_game(faces, game_persons(faces), game=game, rng=args.seed)
    )
    visitors = visitor_persons(faces, isp, args.face_visitors)
    return lambda seed: FaceTeacher(isp, faces, visitors, rng=seed)
