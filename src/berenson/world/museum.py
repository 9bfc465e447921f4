"""The museum floor plan: walls, rooms, doorways, artworks, standing objects, obstacles, route.

A museum is described in a plain YAML or JSON file (see ``docs/world.md`` for the schema) and
loaded with :func:`load_museum`; :func:`default_museum` builds the 40 m x 20 m museum of the
seeds from images bundled with scikit-image; :func:`hang_folder` hangs any folder of images
on the default floor plan. A :class:`Museum` is complete or not built at all: every check
runs before it is constructed.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.body.robot import Pose
from berenson.errors import BerensonError
from berenson.io import is_image_path, read_image
from berenson.world.geometry import (
    SegmentTable,
    point_segment_distance,
    points_in_polygon,
    polygon_segments,
)

WALL_HEIGHT_M = 3.5
#: Clearance the robot body needs from walls (its radius, see ``body.base.BaseParams``).
ROBOT_RADIUS_M = 0.3
_ART_OFFSET_M = 0.01  # paintings hang this far in front of their wall (no z-fighting)


@dataclass(frozen=True)
class Room:
    """A named room: its floor polygon and its light level (1 = nominal)."""

    name: str
    polygon: np.ndarray
    light: float = 1.0


@dataclass(frozen=True)
class Doorway:
    """A named opening between rooms (documentation and route planning; walls leave the gap)."""

    name: str
    x_m: float
    y_m: float
    width_m: float


@dataclass(frozen=True)
class Obstacle:
    """A low obstacle (bench, barrier): a floor polygon and its height."""

    name: str
    polygon: np.ndarray
    height_m: float = 0.45


@dataclass(frozen=True, eq=False)
class Artwork:
    """A painting on a wall or a standing object on its pedestal.

    ``face`` is the segment ``[x1, y1, x2, y2]`` carrying the image; a viewer in front of it
    sees the first end on their left (the face normal is the right of first -> second end).
    The image spans heights ``bottom_m`` to ``top_m``. Standing objects also have a
    ``footprint`` (the pedestal box, an obstacle) whose front side is ``face``.
    """

    id: str
    name: str
    kind: str  # "painting" | "object"
    image: np.ndarray
    face: np.ndarray
    bottom_m: float
    top_m: float
    light: float = 1.0
    wall: int = -1
    footprint: np.ndarray | None = None
    source: str = ""

    @property
    def width_m(self) -> float:
        """Width of the image on its face."""
        return float(math.hypot(self.face[2] - self.face[0], self.face[3] - self.face[1]))

    @property
    def height_m(self) -> float:
        """Height of the image."""
        return self.top_m - self.bottom_m

    @property
    def centre_xy(self) -> np.ndarray:
        """Floor position of the image centre."""
        return np.array([(self.face[0] + self.face[2]) / 2, (self.face[1] + self.face[3]) / 2])

    @property
    def normal(self) -> np.ndarray:
        """Unit vector pointing from the face towards its viewers."""
        ex, ey = self.face[2] - self.face[0], self.face[3] - self.face[1]
        n = np.array([ey, -ex])
        return n / np.linalg.norm(n)

    def viewing_pose(self, distance_m: float) -> Pose:
        """The pose ``distance_m`` in front of the artwork, facing it."""
        p = self.centre_xy + distance_m * self.normal
        return Pose(float(p[0]), float(p[1]), float(math.atan2(-self.normal[1], -self.normal[0])))


@dataclass(frozen=True, eq=False)
class Museum:
    """A complete floor plan (build it with :func:`load_museum`, :func:`default_museum` ...)."""

    name: str
    size_m: tuple[float, float]
    outline: np.ndarray
    walls: np.ndarray
    rooms: tuple[Room, ...]
    doorways: tuple[Doorway, ...]
    artworks: tuple[Artwork, ...]
    obstacles: tuple[Obstacle, ...]
    route: np.ndarray
    start: Pose
    wall_height_m: float = WALL_HEIGHT_M
    source: str = ""
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def artwork(self, artwork_id: str) -> Artwork:
        """The artwork with this id (KeyError if none)."""
        for a in self.artworks:
            if a.id == artwork_id:
                return a
        raise KeyError(artwork_id)

    @property
    def artwork_ids(self) -> tuple[str, ...]:
        """Ids of every artwork, in order."""
        return tuple(a.id for a in self.artworks)

    def solid_segments(self) -> np.ndarray:
        """Every segment the bodies collide with: walls, outline, obstacles, pedestals ``(S, 4)``."""
        if "solid" not in self._cache:
            # The outline bounds the museum even where no wall was drawn along it.
            parts = [self.walls.reshape(-1, 4), polygon_segments(self.outline)]
            parts += [polygon_segments(o.polygon) for o in self.obstacles]
            parts += [
                polygon_segments(a.footprint) for a in self.artworks if a.footprint is not None
            ]
            self._cache["solid"] = np.ascontiguousarray(np.concatenate(parts, axis=0))
        return self._cache["solid"]

    def solid_table(self) -> SegmentTable:
        """:meth:`solid_segments` with their edges precomputed (repeated distance queries)."""
        if "solid_table" not in self._cache:
            self._cache["solid_table"] = SegmentTable(self.solid_segments())
        return self._cache["solid_table"]

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Distance from each point ``(P, 2)`` to the nearest solid segment."""
        d = point_segment_distance(points, self.solid_table())
        return d.min(axis=1) if d.shape[1] else np.full(len(d), np.inf)

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Which points lie inside the museum outline and outside every obstacle footprint."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        ok = points_in_polygon(pts, self.outline)
        for o in self.obstacles:
            ok &= ~points_in_polygon(pts, o.polygon)
        for a in self.artworks:
            if a.footprint is not None:
                ok &= ~points_in_polygon(pts, a.footprint)
        return ok

    def room_of(self, x_m: float, y_m: float) -> str | None:
        """Name of the room containing a point (None if in no room)."""
        for r in self.rooms:
            if points_in_polygon(np.array([[x_m, y_m]]), r.polygon)[0]:
                return r.name
        return None

    def pose_problem(
        self, pose: Pose, *, radius_m: float = ROBOT_RADIUS_M, what: str = "pose"
    ) -> str | None:
        """Why a body of ``radius_m`` cannot stand at ``pose`` (None if it can)."""
        p = np.array([[pose.x_m, pose.y_m]])
        if not self.inside(p)[0]:
            return (
                f"{what} ({pose.x_m:g}, {pose.y_m:g}) is outside the museum or inside an obstacle"
            )
        c = float(self.clearance(p)[0])
        if c < radius_m:
            return (
                f"{what} ({pose.x_m:g}, {pose.y_m:g}) is inside a wall or obstacle "
                f"(clearance {c:.2f} m < body radius {radius_m:g} m)"
            )
        return None

    def check_pose(
        self, pose: Pose, *, radius_m: float = ROBOT_RADIUS_M, what: str = "pose"
    ) -> None:
        """Raise BerensonError (naming the museum file) if a body cannot stand at ``pose``."""
        problem = self.pose_problem(pose, radius_m=radius_m, what=what)
        if problem is not None:
            raise BerensonError(problem, path=self.source or None)


# --------------------------------------------------------------------------------------------
# The default museum (40 m x 20 m, as in the seeds)

# Walls: outer walls split per room, two interior walls with 2 m doorways, a partition in the hall.
_DEFAULT_WALLS = np.array(
    [
        [0, 0, 0, 20],  # 0 west
        [0, 0, 14, 0],  # 1 south (west room)
        [14, 0, 27, 0],  # 2 south (hall)
        [27, 0, 40, 0],  # 3 south (east room)
        [40, 0, 40, 20],  # 4 east
        [0, 20, 14, 20],  # 5 north (west room)
        [14, 20, 27, 20],  # 6 north (hall)
        [27, 20, 40, 20],  # 7 north (east room)
        [14, 0, 14, 9],  # 8 west/hall wall, south part
        [14, 11, 14, 20],  # 9 west/hall wall, north part
        [27, 0, 27, 13],  # 10 hall/east wall, south part
        [27, 15, 27, 20],  # 11 hall/east wall, north part
        [18, 10, 23, 10],  # 12 partition in the hall (both faces)
    ],
    dtype=np.float64,
)
# Painting slots: (wall, side, at_m).  Sides chosen so that each face looks into its room.
_PAINTING_SLOTS = [
    (0, "right", 5.0), (0, "right", 10.0), (0, "right", 15.0),
    (1, "left", 4.5), (1, "left", 9.5), (5, "right", 4.5), (5, "right", 9.5),
    (12, "left", 2.5), (12, "right", 2.5), (2, "left", 6.5), (6, "right", 6.5),
    (4, "left", 5.0), (4, "left", 10.0), (4, "left", 15.0),
]  # fmt: skip
# Standing-object slots: (x, y, facing_deg).
_OBJECT_SLOTS = [(7.0, 12.0, -90.0), (20.5, 4.0, 90.0), (33.5, 10.0, 180.0)]
_DEFAULT_IMAGES = [
    ("astronaut", "The Astronaut"), ("camera", "The Cameraman"), ("chelsea", "Chelsea, Cat"),
    ("coins", "Greek Coins"), ("hubble_deep_field", "Deep Field"), ("moon", "Moon Surface"),
    ("rocket", "Launch"), ("retina", "Retina"), ("brick", "Brick Study"),
    ("text", "Street Signs"), ("motorcycle_left", "Motorcycle"), ("clock_motion", "Clock in Motion"),
    ("ihc", "Stained Tissue"), ("cell", "Cell"),
]  # fmt: skip
_DEFAULT_OBJECTS = [("coffee", "Coffee Cup"), ("horse", "Horse"), ("phantom", "Phantom Head")]
_ROOMS = [
    ("west", [[0, 0], [14, 0], [14, 20], [0, 20]], 1.0),
    ("hall", [[14, 0], [27, 0], [27, 20], [14, 20]], 0.85),
    ("east", [[27, 0], [40, 0], [40, 20], [27, 20]], 1.15),
]
_DOORWAYS = [("west-hall", 14.0, 10.0, 2.0), ("hall-east", 27.0, 14.0, 2.0)]
# The tour: every room, through each doorway by a waypoint on either side of it (a robot
# that other behaviours took off the route comes back to the doorway, not into its wall).
# Every leg keeps world.route.ROUTE_CLEARANCE_M from the walls (issue 13: the leg
# (20.5, 7) -> (25, 12) passed 0.15 m from the partition's east end and the robot stuck
# against its south face; the waypoint is now (25, 8.5)).
_ROUTE = [
    [3, 4], [11, 4], [11, 9], [12.6, 10], [15.4, 10], [20.5, 7], [25, 8.5], [25.6, 14],
    [28.4, 14], [37, 15], [37, 5], [30, 5], [29.5, 12], [28.4, 14], [25.6, 14], [20.5, 13],
    [15.4, 10], [12.6, 10], [11, 11], [11, 16], [3, 16],
]  # fmt: skip


def _fit_size(img: np.ndarray, max_w: float, max_h: float) -> tuple[float, float]:
    aspect = img.shape[0] / img.shape[1]
    w = max_w
    if w * aspect > max_h:
        w = max_h / aspect
    return w, w * aspect


def _build_default(
    images: Sequence[tuple[np.ndarray, str, str, str]],
    *,
    lights: np.ndarray,
    name: str,
    source: str,
) -> Museum:
    """Hang ``images`` (array, id, name, source) on the painting then object slots."""
    from berenson.world.museum_file import _as_u8, _painting, _standing

    walls = _DEFAULT_WALLS.copy()
    arts: list[Artwork] = []
    slots = [("p", s) for s in _PAINTING_SLOTS] + [("o", s) for s in _OBJECT_SLOTS]
    for k, ((img, aid, title, src), (kind, slot)) in enumerate(zip(images, slots, strict=False)):
        img = _as_u8(img)
        if kind == "p":
            wi, side, at = slot
            w, h = _fit_size(img, 1.4, 1.3)
            arts.append(
                _painting(
                    aid,
                    title,
                    img,
                    walls,
                    wi,
                    side,
                    at,
                    w,
                    1.6 - h / 2,
                    1.6 + h / 2,
                    float(lights[k]),
                    src,
                )
            )
        else:
            x, y, facing = slot
            w, h = _fit_size(img, 0.9, 1.0)
            arts.append(
                _standing(
                    aid,
                    title,
                    img,
                    np.array([x, y]),
                    math.radians(facing),
                    w,
                    0.4,
                    0.8,
                    h,
                    float(lights[k]),
                    src,
                )
            )
    rooms = tuple(Room(n, np.array(p, dtype=float), light) for n, p, light in _ROOMS)
    return Museum(
        name=name, size_m=(40.0, 20.0),
        outline=np.array([[0, 0], [40, 0], [40, 20], [0, 20]], dtype=float), walls=walls,
        rooms=rooms, doorways=tuple(Doorway(*d) for d in _DOORWAYS), artworks=tuple(arts),
        obstacles=(Obstacle("bench", np.array([[19.5, 15.5], [21.5, 15.5], [21.5, 16.0], [19.5, 16.0]])),),
        route=np.array(_ROUTE, dtype=float), start=Pose(3.0, 10.0, math.pi), source=source,
    )  # fmt: skip


def default_museum(rng: RngLike = None) -> Museum:
    """The built-in museum: 40 m x 20 m, three rooms, 14 paintings and 3 standing objects.

    The artworks are scikit-image's bundled (public-domain) photographs, so it runs on a
    fresh machine. ``rng=None`` gives the canonical hanging; a seed or Generator shuffles
    which image hangs where and varies the spotlights.
    """
    from berenson.world.museum_file import _skimage_image

    pics = [(_skimage_image(n), n, t, f"skimage:{n}") for n, t in _DEFAULT_IMAGES]
    objs = [(_skimage_image(n), n, t, f"skimage:{n}") for n, t in _DEFAULT_OBJECTS]
    n = len(pics) + len(objs)
    if rng is None:
        lights = 1.0 + 0.12 * np.sin(np.arange(n) * 2.1)
    else:
        g = as_generator(rng)
        order = g.permutation(len(pics))
        pics = [pics[i] for i in order]
        lights = g.uniform(0.8, 1.2, size=n)
    return _build_default(pics + objs, lights=lights, name="default museum", source="")


def hang_folder(
    folder: str | os.PathLike[str], *, max_artworks: int | None = None, rng: RngLike = None
) -> Museum:
    """Hang the images of ``folder`` (sorted by name, or shuffled with ``rng``) on the default plan.

    Up to 17 images fill the 14 painting slots then the 3 standing-object slots. Titles come
    from a ``paintings.csv`` (columns ``file`` and ``title``) in the folder if there is one.
    """
    d = Path(folder)
    if not d.is_dir():
        raise BerensonError("not a folder of images", path=d)
    files = sorted(f for f in d.iterdir() if f.is_file() and is_image_path(f))
    if not files:
        raise BerensonError("no images (png, jpg, ...) in this folder", path=d)
    g = as_generator(rng) if rng is not None else None
    if g is not None:
        files = [files[i] for i in g.permutation(len(files))]
    cap = len(_PAINTING_SLOTS) + len(_OBJECT_SLOTS)
    files = files[: min(cap, max_artworks or cap)]
    titles: dict[str, str] = {}
    csv_path = d / "paintings.csv"
    if csv_path.exists():
        from berenson.io import check_input_file
        from berenson.world.museum_file import MAX_MUSEUM_FILE_BYTES

        check_input_file(csv_path, what="titles CSV", max_bytes=MAX_MUSEUM_FILE_BYTES)
        try:
            with csv_path.open(newline="", encoding="utf-8") as fh:
                for row in csv.DictReader(fh):
                    if row.get("file") and row.get("title"):
                        titles[row["file"]] = row["title"]
        except (OSError, csv.Error, UnicodeDecodeError) as exc:
            raise BerensonError(f"cannot read titles ({exc})", path=csv_path) from None
    images = [(read_image(f), f.stem, titles.get(f.name, f.stem), str(f)) for f in files]
    lights = (
        1.0 + 0.12 * np.sin(np.arange(len(images)) * 2.1)
        if g is None
        else g.uniform(0.8, 1.2, len(images))
    )
    return _build_default(images, lights=lights, name=f"museum of {d.name}", source=str(d))


# The file reader and writer live in museum_file, which builds on the classes above; their
# public names are served from here too, imported when first asked for (no import cycle).
_FILE_NAMES = ("load_museum", "museum_file_dict", "museum_from_dict", "museum_to_dict")


def __getattr__(name: str) -> Any:
    if name in _FILE_NAMES:
        from berenson.world import museum_file

        return getattr(museum_file, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
