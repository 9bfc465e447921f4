"""Face images by person and expression: a folder of images, or built-in drawn faces.

A folder names each image's expression either by its file name, ``PERSON_EXPRESSION.ext``
(the Yale naming: ``subject01_happy.png``), or by a sub-folder, ``EXPRESSION/PERSON.ext``.
The Yale conditions that are not one of the four expressions (sleepy, wink, glasses,
lighting) are skipped; any other unknown name, a file that is not an image, or an expression
with no image at all is a one-line :class:`~berenson.errors.BerensonError`.

The built-in faces need no data: each person is a drawn face with its own geometry (face
shape, skin and hair, eye spacing, brows, mouth width, nose) and its own expression intensity,
on a plain room-like background, so that a fresh clone can play the imitation game.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.io import is_image_path, read_image
from berenson.social.expressions import NAMES, VALUES, YALE_OTHER, value_of

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FaceImage:
    """One face image: who, which expression (a value of IS), the grey image, where from."""

    person: str
    value: str
    image: np.ndarray
    source: str = ""


@dataclass(frozen=True)
class FaceSet:
    """Face images of some persons, each with one or more images per expression."""

    faces: tuple[FaceImage, ...]
    source: str = ""

    def __post_init__(self) -> None:
        if not self.faces:
            raise BerensonError("no face images", path=self.source or None)

    @property
    def persons(self) -> tuple[str, ...]:
        """The persons, sorted."""
        return tuple(sorted({f.person for f in self.faces}))

    def of(self, person: str, value: str) -> list[FaceImage]:
        """The images of ``person`` showing ``value`` (may be empty)."""
        return [f for f in self.faces if f.person == person and f.value == value]

    def subset(self, persons: Iterable[str]) -> FaceSet:
        """Only the images of ``persons``."""
        keep = set(persons)
        return FaceSet(tuple(f for f in self.faces if f.person in keep), self.source)

    def missing(self) -> list[str]:
        """Values with no image at all."""
        have = {f.value for f in self.faces}
        return [v for v in VALUES if v not in have]

    def complete_persons(self) -> tuple[str, ...]:
        """Persons with at least one image of every expression."""
        return tuple(p for p in self.persons if all(self.of(p, v) for v in VALUES))


# ---------------------------------------------------------------------------- a folder


def _name_parts(path: Path, root: Path) -> tuple[str, str]:
    """(person, expression name) of an image in a faces folder."""
    rel = path.relative_to(root)
    if len(rel.parts) > 1:
        return path.stem, rel.parts[-2]
    person, sep, expr = path.stem.rpartition("_")
    if not sep:
        raise BerensonError(
            "cannot tell the expression: name images PERSON_EXPRESSION.png "
            "(e.g. subject01_happy.png) or put them in a folder named by expression",
            path=path,
        )
    return person, expr


def load_faces(folder: str | Path) -> FaceSet:
    """Read a faces folder (see the module doc); every expression must have an image."""
    root = Path(folder)
    if not root.exists():
        raise BerensonError("no such faces folder", path=root)
    if not root.is_dir():
        raise BerensonError("not a folder (give a folder of face images)", path=root)
    faces: list[FaceImage] = []
    files = sorted(p for p in root.rglob("*") if p.is_file() and not p.name.startswith("."))
    for p in files:
        if len(p.relative_to(root).parts) > 2:
            raise BerensonError("too deep: use FOLDER/EXPRESSION/PERSON.png at most", path=p)
        if not is_image_path(p):
            raise BerensonError("not an image file (a faces folder holds images only)", path=p)
        person, expr = _name_parts(p, root)
        if expr.lower() in YALE_OTHER:
            log.debug("%s: skipped (%s is not one of the four expressions)", p, expr)
            continue
        value = value_of(expr)
        if value is None:
            known = ", ".join(sorted(NAMES))
            raise BerensonError(f"unknown expression {expr!r} (known: {known})", path=p)
        faces.append(FaceImage(person, value, read_image(p), str(p)))
    if not faces:
        raise BerensonError("holds no face image of the four expressions", path=root)
    fs = FaceSet(tuple(faces), str(root))
    missing = fs.missing()
    if missing:
        raise BerensonError(f"no image of expression {', '.join(missing)}", path=root)
    return fs


def load_faces_csv(path: str | Path) -> FaceSet:
    """Faces listed in a CSV with columns ``image,expression[,person]`` (paths relative to
    the CSV; person defaults to the file name's part before the last ``_``)."""
    from berenson.io import read_csv_rows

    p = Path(path)
    _, rows = read_csv_rows(p, ("image", "expression"), lower=True)
    faces = []
    for i, row in rows:
        value = value_of(row["expression"])
        if value is None:
            raise BerensonError(
                f"line {i}: unknown expression {row['expression']!r} "
                f"(known: {', '.join(sorted(NAMES))})",
                path=p,
            )
        img_path = (p.parent / row["image"]).resolve()
        person = (row.get("person") or "").strip() or img_path.stem.rpartition("_")[0] or "?"
        faces.append(FaceImage(person, value, read_image(img_path), str(img_path)))
    if not faces:
        raise BerensonError("lists no face image", path=p)
    return FaceSet(tuple(faces), str(p))


# ---------------------------------------------------------------------------- built in


@dataclass(frozen=True)
class Person:
    """What makes one drawn face this person's (lengths as shares of the frame height)."""

    name: str
    face_w: float
    face_h: float
    skin: int
    hair: int
    hair_h: float
    eye_dx: float
    eye_r: float
    brow_w: float
    brow_thick: int
    mouth_w: float
    nose_len: float
    intensity: float
    background: int
    stripe: float


def draw_person(rng: RngLike = None, name: str = "person") -> Person:
    """A random person (each face differs in geometry, shades and expressiveness)."""
    g = as_generator(rng)
    u = g.uniform
    person = Person(
        name=name,
        face_w=u(0.27, 0.34), face_h=u(0.36, 0.42), skin=int(skin := g.integers(140, 215)),
        hair=int(g.integers(20, 110)), hair_h=u(0.05, 0.13), eye_dx=u(0.10, 0.14),
        eye_r=u(0.025, 0.035), brow_w=u(0.06, 0.09), brow_thick=int(g.integers(3, 7)),
        mouth_w=u(0.09, 0.14), nose_len=u(0.07, 0.11), intensity=u(0.7, 1.0),
        background=0, stripe=u(0.15, 0.85),
    )  # fmt: skip
    # the background keeps a contrast with the skin
    bg = int(g.integers(40, 220))
    while abs(bg - skin) < 45:
        bg = int(g.integers(40, 220))
    return dataclasses.replace(person, background=bg)


def render_face(
    person: Person, value: str, *, width_px: int = 320, height_px: int = 240
) -> np.ndarray:
    """A grey ``(height, width)`` uint8 frame of ``person`` showing ``value``.

    neutral: flat brows, closed straight mouth; positive: smile, raised cheeks, narrowed
    eyes; negative: inner brows up, corners down, lowered lids; surprise: brows high, eyes
    wide, mouth open.
    """
    if value not in VALUES:
        raise ValueError(f"unknown value {value!r}")
    ss = 2  # draw at twice the size, then reduce (smooth edges)
    w, h = width_px * ss, height_px * ss
    u = h  # unit length
    p = person
    k = p.intensity
    img = np.full((h, w), p.background, np.uint8)
    x_stripe = int(p.stripe * w)
    cv2.rectangle(img, (x_stripe, 0), (x_stripe + w // 12, h), int(p.background * 0.7), -1)
    cx, cy = w / 2, h * 0.52
    pt = lambda x, y: (int(round(x)), int(round(y)))  # noqa: E731
    # hair behind, face, neck
    hair_axes = pt((p.face_w * 0.65 + 0.02) * u, (p.face_h * 0.5 + p.hair_h) * u)
    cv2.ellipse(img, pt(cx, cy - 0.02 * u), hair_axes, 0, 180, 360, p.hair, -1, cv2.LINE_AA)
    cv2.rectangle(img, pt(cx - 0.1 * u, cy + 0.3 * u), pt(cx + 0.1 * u, h), int(p.skin * 0.85), -1)
    cv2.ellipse(img, pt(cx, cy), pt(p.face_w * u * 0.5 * 1.3, p.face_h * u * 0.5 * 1.15), 0, 0, 360, p.skin, -1, cv2.LINE_AA)  # fmt: skip
    eye_y = cy - 0.05 * u
    dark = max(p.skin - 120, 10)
    for side in (-1, 1):
        ex = cx + side * p.eye_dx * u
        open_ = {"neutral": 1.0, "positive": 0.6, "negative": 0.7, "surprise": 1.6}[value]
        open_ = 1.0 + (open_ - 1.0) * k
        cv2.ellipse(img, pt(ex, eye_y), pt(p.eye_r * u * 1.6, p.eye_r * u * open_), 0, 0, 360, 235, -1, cv2.LINE_AA)  # fmt: skip
        cv2.circle(img, pt(ex, eye_y), int(p.eye_r * u * 0.7), 30, -1, cv2.LINE_AA)
        # brows: inner and outer end heights above the eye
        lift = {"neutral": (0.0, 0.0), "positive": (0.01, 0.01), "negative": (0.04, -0.015), "surprise": (0.05, 0.05)}[value]  # fmt: skip
        base = eye_y - (p.eye_r * 1.6 + 0.03) * u
        inner = (ex - side * p.brow_w * u * 0.5, base - lift[0] * k * u)
        outer = (ex + side * p.brow_w * u * 0.6, base - lift[1] * k * u)
        mid = ((inner[0] + outer[0]) / 2, min(inner[1], outer[1]) - (0.012 if value == "surprise" else 0.004) * u)  # fmt: skip
        cv2.polylines(img, [np.array([pt(*inner), pt(*mid), pt(*outer)], np.int32)], False, p.hair, p.brow_thick * ss, cv2.LINE_AA)  # fmt: skip
        if value == "positive":  # cheeks up
            cv2.ellipse(img, pt(ex, eye_y + 0.09 * u), pt(0.05 * u, 0.02 * u), 0, 0, 360, min(p.skin + 15, 255), -1, cv2.LINE_AA)  # fmt: skip
    cv2.line(img, pt(cx, eye_y + 0.02 * u), pt(cx + 0.01 * u, eye_y + p.nose_len * u), dark, 2 * ss, cv2.LINE_AA)  # fmt: skip
    my = cy + 0.13 * u
    mw = p.mouth_w * u * (1.15 if value == "positive" else 0.8 if value == "surprise" else 1.0)
    if value == "surprise":
        cv2.ellipse(img, pt(cx, my + 0.01 * u), pt(mw * 0.45, 0.045 * k * u + 0.01 * u), 0, 0, 360, 25, -1, cv2.LINE_AA)  # fmt: skip
    else:
        bend = {"neutral": 0.0, "positive": -0.045, "negative": 0.035}[value] * k * u
        t = np.linspace(-1, 1, 15)
        xs = cx + t * mw
        ys = my + bend * t**2  # corners move (up: smile), centre stays
        upper = np.stack([xs, ys], axis=1)
        if value == "positive":
            lower = np.stack([xs[::-1], ys[::-1] + 0.03 * k * u * (1 - t[::-1] ** 2)], axis=1)
            cv2.fillPoly(img, [np.vstack([upper, lower]).astype(np.int32)], 40, cv2.LINE_AA)
            cv2.polylines(img, [upper.astype(np.int32)], False, 240, 3 * ss, cv2.LINE_AA)
        else:
            cv2.polylines(img, [upper.astype(np.int32)], False, 40, 3 * ss, cv2.LINE_AA)
    return cv2.resize(img, (width_px, height_px), interpolation=cv2.INTER_AREA)


def builtin_faces(
    n_persons: int = 8, rng: RngLike = 0, *, width_px: int = 320, height_px: int = 240
) -> FaceSet:
    """``n_persons`` drawn persons (``builtin01`` ...), one image of each expression each."""
    if n_persons < 1:
        raise ValueError(f"n_persons must be >= 1, got {n_persons}")
    g = as_generator(rng)
    faces = []
    for i in range(n_persons):
        person = draw_person(g, f"builtin{i + 1:02d}")
        for v in VALUES:
            img = render_face(person, v, width_px=width_px, height_px=height_px)
            faces.append(FaceImage(person.name, v, img, f"builtin:{person.name}_{v}"))
    return FaceSet(tuple(faces), "builtin")


def split_persons(
    persons: Sequence[str], n_folds: int
) -> list[tuple[tuple[str, ...], tuple[str, ...]]]:
    """Rotating leave-subjects-out folds: ``(game persons, new persons)`` per fold."""
    ps = list(persons)
    if not 2 <= n_folds <= len(ps):
        raise ValueError(f"n_folds must be in [2, {len(ps)}], got {n_folds}")
    size = math.ceil(len(ps) / n_folds)
    folds = []
    for k in range(n_folds):
        test = tuple(ps[k * size : (k + 1) * size])
        if test:
            folds.append((tuple(p for p in ps if p not in test), test))
    return folds
