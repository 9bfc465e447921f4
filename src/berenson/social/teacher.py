"""The face as the teaching signal (Cond.2): visitors show what they think of an artwork.

Each visitor shows the facial expression of its judgement; the robot reads it with its ISP
group (:class:`~berenson.social.isp.FaceReader`, integrating ``frames`` frames) and that
reading, not the visitor's meaning, is the value the artwork's views are conditioned with.

How the robot sees the face: through a second camera, the face camera of the imitation game
(the partner at arm's length, as a kiosk webcam or the head's camera turned to the visitor).
Rendering the face beside the artwork in the museum camera was not chosen: the face's views
would be learned as part of the artwork (the distractor that the seeds say only dissociates
when seen with several values), the face would be seen at another scale than in the game, and
the comparison with the mouse would then change the artwork's views as well as the teacher.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.social.faces import FaceSet, builtin_faces, load_faces
from berenson.social.game import GameParams, ImitationGame, play
from berenson.social.isp import ISP, FaceReader, ISPParams
from berenson.social.partner import Partner, PartnerParams


@dataclass(frozen=True)
class FaceTeacherParams:
    """How long the robot looks at a visitor's face, and how the visitors show it."""

    frames: int = 10
    frame_hz: float = 10.0
    partner: PartnerParams = field(default_factory=PartnerParams)

    def __post_init__(self) -> None:
        if self.frames < 1:
            raise ValueError(f"frames must be >= 1, got {self.frames}")
        if not self.frame_hz > 0:
            raise ValueError("frame_hz must be > 0")


class FaceTeacher:
    """Visitors who teach with their faces, read by the robot's ISP.

    Parameters
    ----------
    isp : ISP
        The robot's face-expression group (from the imitation game).
    faces : FaceSet
    persons : sequence of str
        Who the visitors are (cycled over the artworks).
    params : FaceTeacherParams
    rng : seed or Generator.
    """

    def __init__(
        self,
        isp: ISP,
        faces: FaceSet,
        persons: Sequence[str],
        params: FaceTeacherParams | None = None,
        rng: RngLike = None,
    ) -> None:
        if not persons:
            raise BerensonError("no visitor faces to teach with", path=faces.source or None)
        self.isp = isp
        self.params = params or FaceTeacherParams()
        g = as_generator(rng)
        self.visitors = [
            Partner(faces, p, self.params.partner, rng=child)
            for p, child in zip(persons, g.spawn(len(persons)), strict=True)
        ]
        self.log: list[dict[str, Any]] = []

    def read(self, meant: str, visitor: int = 0) -> str:
        """Visitor ``visitor`` shows ``meant``; the value the robot reads."""
        who = self.visitors[visitor % len(self.visitors)]
        frames = who.show(meant, frames=self.params.frames, frame_hz=self.params.frame_hz)
        reader = FaceReader(self.isp)
        for f in frames:
            reader.observe(f)
        self.log.append({"person": who.person, "meant": meant, "read": reader.value})
        return reader.value

    def readings(self, judgements: Mapping[str, str]) -> dict[str, str]:
        """The value read for each judged artwork (one visitor per artwork, in turn)."""
        return {a: self.read(v, k) for k, (a, v) in enumerate(judgements.items())}

    def summary(self) -> dict[str, Any]:
        """How often the reading matched what the visitors meant."""
        n = len(self.log)
        right = sum(r["meant"] == r["read"] for r in self.log)
        return {
            "teacher": "face",
            "face_readings": n,
            "face_readings_right": right / n if n else None,
            "face_visitors": sorted({r["person"] for r in self.log}),
        }


# --------------------------------------------------------------------------- set-up


def faces_from(folder: str | Path | None) -> FaceSet:
    """A faces folder, or the built-in drawn persons (8) when None."""
    return builtin_faces() if folder is None else load_faces(folder)


def game_persons(faces: FaceSet) -> tuple[str, ...]:
    """Who plays the game by default: the first half of the complete persons (the others stay
    strangers to the robot)."""
    persons = faces.complete_persons()
    if not persons:
        raise BerensonError("no person has an image of every expression", path=faces.source or None)
    return persons[: max(1, len(persons) // 2)]


def play_game(
    faces: FaceSet,
    persons: Sequence[str],
    *,
    game: GameParams | None = None,
    partner: PartnerParams | None = None,
    isp_params: ISPParams | None = None,
    rng: RngLike = None,
    progress: Any = None,
) -> ISP:
    """A fresh ISP that played the imitation game with ``persons`` (taking turns)."""
    missing = [p for p in persons if p not in faces.complete_persons()]
    if missing:
        raise BerensonError(
            f"no image of every expression for {', '.join(missing)}", path=faces.source or None
        )
    g_sched, g_part = as_generator(rng).spawn(2)
    isp = ISP(isp_params)
    gm = ImitationGame(isp, game, rng=g_sched)
    partners = [
        Partner(faces, p, partner, rng=c)
        for p, c in zip(persons, g_part.spawn(len(persons)), strict=True)
    ]
    play(gm, partners, progress=progress)
    isp.info = {
        "persons": list(persons),
        "faces": faces.source,
        "minutes": gm.params.minutes,
        "frames": gm.frames,
        "game": dataclasses.asdict(gm.params),
        "partner": dataclasses.asdict(partners[0].params),
    }
    return isp


def visitor_persons(faces: FaceSet, isp: ISP, who: str) -> tuple[str, ...]:
    """The visitors: ``partners`` (who played the game with this robot, the kiosk case) or
    ``strangers`` (the other complete persons of ``faces``)."""
    played = [p for p in isp.info.get("persons", []) if p in faces.complete_persons()]
    if who == "partners":
        if not played:
            raise BerensonError(
                "none of the fer file's game partners is in this faces set; use strangers",
                path=faces.source or None,
            )
        return tuple(played)
    if who == "strangers":
        others = tuple(p for p in faces.complete_persons() if p not in played)
        if not others:
            raise BerensonError(
                "every person of this faces set played the game: no strangers",
                path=faces.source or None,
            )
        return others
    raise ValueError(f"who must be partners or strangers, got {who!r}")


def population_teacher(teacher: FaceTeacher) -> Any:
    """The population study's museum days taught by faces: for each P2 robot, a visitor shows
    the value of each artwork of its day once and the robot's reading teaches all of that
    artwork's images (``run_population(t2_teacher=...)``)."""

    def relabel(study: Any, plans: Sequence[Any]) -> dict[int, tuple[str, ...]]:
        museum = study.data.museum.samples
        out = {}
        for plan in plans:
            if plan.role != "P2":
                continue
            read: dict[tuple[str, str], str] = {}
            labels = []
            for i in plan.t2:
                s = museum[i]
                key = (s.object or s.image, s.label)
                if key not in read:
                    read[key] = teacher.read(s.label, visitor=len(read) + plan.index)
                labels.append(read[key])
            out[plan.index] = tuple(labels)
        return out

    return relabel
