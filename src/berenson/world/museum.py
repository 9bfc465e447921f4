"""The museum floor plan: walls, rooms, doorways, artworks, standing objects, obstacles, route.

A museum is described in a plain YAML or JSON file (see ``docs/world.md`` for the schema) and
loaded with :func:`load_museum`; :func:`default_museum` builds the 40 m x 20 m museum of the
seeds from images bundled with scikit-image; :func:`hang_folder` hangs any folder of images
on the default floor plan. A :class:`Museum` is complete or not built at all: every check
runs before it is constructed.
"""

from __future__ import annotations

import csv
import json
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
# Loading from a file


class _Checker:
    """Reads fields of a parsed museum file, raising BerensonError naming file and field."""

    def __init__(self, path: Path | str) -> None:
        self.path = path

    def fail(self, fieldname: str, msg: str) -> BerensonError:
        return BerensonError(f"{fieldname}: {msg}", path=self.path)

    def number(
        self,
        d: dict,
        key: str,
        where: str,
        default: float | None = None,
        *,
        positive: bool = False,
        minimum: float | None = None,
    ) -> float:
        name = f"{where}.{key}" if where else key
        if key not in d:
            if default is None:
                raise self.fail(name, "missing")
            return default
        v = d[key]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise self.fail(name, f"must be a number, got {v!r}")
        if positive and v <= 0:
            raise self.fail(name, f"must be > 0, got {v!r}")
        if minimum is not None and v < minimum:
            raise self.fail(name, f"must be >= {minimum:g}, got {v!r}")
        return float(v)

    def point(self, v: Any, name: str) -> np.ndarray:
        if (
            not isinstance(v, list | tuple)
            or len(v) != 2
            or not all(
                isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c)
                for c in v
            )
        ):
            raise self.fail(name, f"must be a point [x, y] in metres, got {v!r}")
        return np.array(v, dtype=np.float64)

    def polygon(self, v: Any, name: str) -> np.ndarray:
        if not isinstance(v, list | tuple) or len(v) < 3:
            raise self.fail(name, "must be a list of at least 3 points [x, y]")
        return np.stack([self.point(p, f"{name}[{i}]") for i, p in enumerate(v)])

    def mapping(self, v: Any, name: str) -> dict:
        if not isinstance(v, dict):
            raise self.fail(name, f"must be a mapping, got {type(v).__name__}")
        return v

    def items(self, d: dict, key: str, *, required: bool = False) -> list:
        if key not in d:
            if required:
                raise self.fail(key, "missing")
            return []
        v = d[key]
        if not isinstance(v, list):
            raise self.fail(key, f"must be a list, got {type(v).__name__}")
        if len(v) > MAX_ITEMS:
            raise self.fail(key, f"{len(v)} items, more than the limit of {MAX_ITEMS}")
        return v

    def string(self, d: dict, key: str, where: str, default: str | None = None) -> str:
        name = f"{where}.{key}"
        if key not in d:
            if default is None:
                raise self.fail(name, "missing")
            return default
        v = d[key]
        if not isinstance(v, str | int) or isinstance(v, bool) or str(v) == "":
            raise self.fail(name, f"must be a non-empty string, got {v!r}")
        return str(v)


_TOP_KEYS = {
    "name", "size_m", "outline", "wall_height_m", "walls", "rooms", "doorways", "artworks",
    "standing_objects", "obstacles", "route", "start",
}  # fmt: skip


#: Limits on a museum file, checked before anything is allocated (docs/reliability.md).
MAX_SIDE_M = 200.0  # the map is drawn at 20 px/m: 200 m is a 4000-pixel-wide image
MAX_ITEMS = 10_000  # walls, artworks, rooms, ... each
MAX_MUSEUM_FILE_BYTES = 4 * 1024 * 1024
MAX_YAML_NODES = 200_000  # an alias bomb expands to billions
MAX_YAML_DEPTH = 50


def _safe_yaml(text: str, path: Path) -> Any:
    """``yaml.safe_load`` with limits on the node count (aliases counted each time they are
    used) and the nesting depth, checked on the parsed node graph before building objects."""
    import yaml

    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        raise BerensonError(f"YAML nested too deeply (limit {MAX_YAML_DEPTH})", path=path) from None
    if node is None:
        return None
    count = 0
    stack: list[tuple[Any, int]] = [(node, 1)]
    while stack:
        n, depth = stack.pop()
        count += 1
        if count > MAX_YAML_NODES:
            raise BerensonError(
                f"YAML expands to more than {MAX_YAML_NODES:,} values (aliases included)",
                path=path,
            )
        if depth > MAX_YAML_DEPTH:
            raise BerensonError(f"YAML nested too deeply (limit {MAX_YAML_DEPTH})", path=path)
        if isinstance(n, yaml.SequenceNode):
            stack.extend((c, depth + 1) for c in n.value)
        elif isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                stack.extend(((k, depth + 1), (v, depth + 1)))
    return yaml.safe_load(text)


def _json_depth_ok(text: str) -> bool:
    depth = best = 0
    in_str = esc = False
    for ch in text:
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth -= 1
    return best <= MAX_YAML_DEPTH


def load_museum(path: str | os.PathLike[str]) -> Museum:
    """Load a museum from a YAML or JSON file (images resolved relative to the file).

    Raises
    ------
    BerensonError
        Naming the file and the field for anything malformed or physically impossible.
    """
    from berenson.io import check_input_file

    p = Path(path)
    if not p.exists():
        raise BerensonError("no such museum file", path=p)
    check_input_file(p, what="museum file", max_bytes=MAX_MUSEUM_FILE_BYTES)
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise BerensonError("not a text museum file (not UTF-8)", path=p) from None
    except OSError as exc:
        raise BerensonError(f"cannot read museum file ({exc.strerror})", path=p) from None
    if p.suffix.lower() == ".json":
        if not _json_depth_ok(text):
            raise BerensonError(f"JSON nested too deeply (limit {MAX_YAML_DEPTH})", path=p)
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise BerensonError(f"not valid JSON (line {exc.lineno}: {exc.msg})", path=p) from None
    else:
        import yaml

        try:
            data = _safe_yaml(text, p)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f" (line {mark.line + 1})" if mark is not None else ""
            raise BerensonError(f"not valid YAML{where}", path=p) from None
    return museum_from_dict(data, path=p, base_dir=p.parent)


def museum_from_dict(
    data: Any, *, path: str | os.PathLike[str] = "<museum>", base_dir: str | os.PathLike[str] = "."
) -> Museum:
    """Build a museum from the parsed content of a museum file (see :func:`load_museum`)."""
    ck = _Checker(path)
    if not isinstance(data, dict):
        raise BerensonError(
            "a museum file must hold a mapping (name, size_m, walls, ...)", path=path
        )
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ck.fail(unknown[0], f"unknown field (expected one of {', '.join(sorted(_TOP_KEYS))})")
    name = str(data.get("name", Path(str(path)).stem))
    if "size_m" not in data:
        raise ck.fail("size_m", "missing ([width, depth] in metres)")
    size = ck.point(data["size_m"], "size_m")
    if np.any(size <= 0):
        raise ck.fail("size_m", "must be positive")
    if np.any(size > MAX_SIDE_M):
        raise ck.fail("size_m", f"sides must be at most {MAX_SIDE_M:g} m, got {size.tolist()}")
    wall_h = ck.number(data, "wall_height_m", "", WALL_HEIGHT_M, positive=True)
    if "outline" in data:
        outline = ck.polygon(data["outline"], "outline")
    else:
        outline = np.array([[0, 0], [size[0], 0], [size[0], size[1]], [0, size[1]]], dtype=float)
    if np.any(np.ptp(outline, axis=0) > MAX_SIDE_M):
        raise ck.fail("outline", f"spans more than {MAX_SIDE_M:g} m")
    lo, hi = outline.min(axis=0) - 1e-6, outline.max(axis=0) + 1e-6

    walls = []
    for i, w in enumerate(ck.items(data, "walls", required=True)):
        nm = f"walls[{i}]"
        if isinstance(w, dict):
            a, b = ck.point(w.get("from"), f"{nm}.from"), ck.point(w.get("to"), f"{nm}.to")
        elif isinstance(w, list | tuple) and len(w) == 4:
            a, b = ck.point(list(w[:2]), nm), ck.point(list(w[2:]), nm)
        else:
            raise ck.fail(nm, "must be [x1, y1, x2, y2] or {from: [x, y], to: [x, y]}")
        if np.hypot(*(b - a)) < 1e-6:
            raise ck.fail(nm, "has zero length")
        if np.any(np.concatenate([a, b]) < np.tile(lo, 2)) or np.any(
            np.concatenate([a, b]) > np.tile(hi, 2)
        ):
            raise ck.fail(nm, "lies outside the museum outline")
        walls.append(np.concatenate([a, b]))
    if not walls:
        raise ck.fail("walls", "must list at least one wall")
    walls_arr = np.stack(walls)

    rooms = []
    for i, r in enumerate(ck.items(data, "rooms")):
        nm = f"rooms[{i}]"
        r = ck.mapping(r, nm)
        rooms.append(
            Room(
                ck.string(r, "name", nm, f"room{i}"),
                ck.polygon(r.get("polygon"), f"{nm}.polygon"),
                ck.number(r, "light", nm, 1.0, positive=True),
            )
        )
    doorways = []
    for i, d in enumerate(ck.items(data, "doorways")):
        nm = f"doorways[{i}]"
        d = ck.mapping(d, nm)
        at = ck.point(d.get("at"), f"{nm}.at")
        doorways.append(
            Doorway(
                ck.string(d, "name", nm, f"door{i}"),
                float(at[0]),
                float(at[1]),
                ck.number(d, "width_m", nm, 1.0, positive=True),
            )
        )
    obstacles = []
    for i, o in enumerate(ck.items(data, "obstacles")):
        nm = f"obstacles[{i}]"
        o = ck.mapping(o, nm)
        obstacles.append(
            Obstacle(
                ck.string(o, "name", nm, f"obstacle{i}"),
                ck.polygon(o.get("polygon"), f"{nm}.polygon"),
                ck.number(o, "height_m", nm, 0.45, positive=True),
            )
        )

    base = Path(base_dir)
    artworks: list[Artwork] = []
    for i, a in enumerate(ck.items(data, "artworks")):
        nm = f"artworks[{i}]"
        a = ck.mapping(a, nm)
        aid = ck.string(a, "id", nm)
        img, src = _load_art_image(a, nm, ck, base)
        wi = a.get("wall")
        if isinstance(wi, bool) or not isinstance(wi, int) or not 0 <= wi < len(walls_arr):
            raise ck.fail(f"{nm}.wall", f"must be a wall index 0..{len(walls_arr) - 1}, got {wi!r}")
        side = a.get("side", "left")
        if side not in ("left", "right"):
            raise ck.fail(f"{nm}.side", f"must be 'left' or 'right', got {side!r}")
        width = ck.number(a, "width_m", nm, 1.0, positive=True)
        height = ck.number(a, "height_m", nm, width * img.shape[0] / img.shape[1], positive=True)
        centre_h = ck.number(a, "centre_height_m", nm, 1.6, positive=True)
        wall_len = float(np.hypot(*(walls_arr[wi, 2:] - walls_arr[wi, :2])))
        at = ck.number(a, "at_m", nm, wall_len / 2)
        if at - width / 2 < -1e-9 or at + width / 2 > wall_len + 1e-9:
            raise ck.fail(
                f"{nm}.at_m",
                f"artwork {aid!r} hangs off its wall: it spans {at - width / 2:.2f}..{at + width / 2:.2f} m "
                f"but wall {wi} is {wall_len:.2f} m long",
            )
        if centre_h - height / 2 < 0 or centre_h + height / 2 > wall_h:
            raise ck.fail(
                f"{nm}.centre_height_m",
                f"artwork {aid!r} hangs off its wall: it spans {centre_h - height / 2:.2f}..{centre_h + height / 2:.2f} m "
                f"in height, the wall is 0..{wall_h:g} m",
            )
        artworks.append(
            _painting(
                aid,
                ck.string(a, "name", nm, aid),
                img,
                walls_arr,
                wi,
                side,
                at,
                width,
                centre_h - height / 2,
                centre_h + height / 2,
                ck.number(a, "light", nm, 1.0, positive=True),
                src,
            )
        )
    for i, a in enumerate(ck.items(data, "standing_objects")):
        nm = f"standing_objects[{i}]"
        a = ck.mapping(a, nm)
        aid = ck.string(a, "id", nm)
        img, src = _load_art_image(a, nm, ck, base)
        at = ck.point(a.get("at"), f"{nm}.at")
        width = ck.number(a, "width_m", nm, 0.8, positive=True)
        height = ck.number(a, "height_m", nm, width * img.shape[0] / img.shape[1], positive=True)
        ped = ck.number(a, "pedestal_height_m", nm, 0.8, minimum=0.0)
        depth = ck.number(a, "depth_m", nm, 0.4, positive=True)
        facing = math.radians(ck.number(a, "facing_deg", nm, 0.0))
        if ped + height > wall_h:
            raise ck.fail(
                f"{nm}.height_m",
                f"object {aid!r} is taller than the walls ({ped + height:.2f} > {wall_h:g} m)",
            )
        artworks.append(
            _standing(
                aid,
                ck.string(a, "name", nm, aid),
                img,
                at,
                facing,
                width,
                depth,
                ped,
                height,
                ck.number(a, "light", nm, 1.0, positive=True),
                src,
            )
        )

    ids = [a.id for a in artworks]
    dup = sorted({x for x in ids if ids.count(x) > 1})
    if dup:
        raise ck.fail("artworks", f"duplicate id {dup[0]!r}")
    _check_overlaps(artworks, ck)

    route_pts = [ck.point(w, f"route[{i}]") for i, w in enumerate(ck.items(data, "route"))]
    route = np.stack(route_pts) if route_pts else np.zeros((0, 2))
    if "start" in data:
        s = ck.mapping(data["start"], "start")
        start = Pose(
            ck.number(s, "x_m", "start"),
            ck.number(s, "y_m", "start"),
            math.radians(ck.number(s, "theta_deg", "start", 0.0)),
        )
    elif len(route):
        start = Pose(float(route[0, 0]), float(route[0, 1]), 0.0)
    else:
        raise ck.fail("start", "missing (and no route to start on)")

    museum = Museum(
        name=name, size_m=(float(size[0]), float(size[1])), outline=outline, walls=walls_arr,
        rooms=tuple(rooms), doorways=tuple(doorways), artworks=tuple(artworks),
        obstacles=tuple(obstacles), route=route, start=start, wall_height_m=wall_h, source=str(path),
    )  # fmt: skip
    # Physical checks that need the whole plan.
    for a in museum.artworks:
        if a.footprint is not None:
            idx = next(
                i
                for i, x in enumerate(data.get("standing_objects", []))
                if str(x.get("id")) == a.id
            )
            nm = f"standing_objects[{idx}].at"
            if not np.all(points_in_polygon(a.footprint, outline)):
                raise ck.fail(nm, f"object {a.id!r} stands partly outside the museum")
            if point_segment_distance(a.footprint, walls_arr).min() < 0.05 or _box_cuts_walls(
                a.footprint, walls_arr
            ):
                raise ck.fail(nm, f"object {a.id!r} stands in or against a wall")
    for i, w in enumerate(route):
        problem = museum.pose_problem(Pose(float(w[0]), float(w[1]), 0.0), what="waypoint")
        if problem:
            raise ck.fail(f"route[{i}]", problem)
    problem = museum.pose_problem(start, what="start pose")
    if problem:
        raise ck.fail("start", problem)
    return museum


def _box_cuts_walls(box: np.ndarray, walls: np.ndarray) -> bool:
    from berenson.world.geometry import ray_segments

    segs = polygon_segments(box)
    t, _, _ = ray_segments(segs[:, :2], segs[:, 2:] - segs[:, :2], walls)
    return bool(np.any(t <= 1.0))


def _load_art_image(a: dict, nm: str, ck: _Checker, base: Path) -> tuple[np.ndarray, str]:
    src = ck.string(a, "image", nm)
    if src.startswith("skimage:"):
        return _skimage_image(src[len("skimage:") :], ck, f"{nm}.image"), src
    p = Path(src)
    if not p.is_absolute():
        p = base / p
    try:
        return read_image(p), str(p)
    except BerensonError as exc:
        raise ck.fail(f"{nm}.image", f"{exc}") from None


def _skimage_image(name: str, ck: _Checker | None = None, field_name: str = "image") -> np.ndarray:
    from skimage import data as skdata

    folder = Path(skdata.__file__).parent
    matches = sorted(folder.glob(f"{name}.*"))
    matches = [m for m in matches if is_image_path(m)]
    if not matches:
        msg = f"no scikit-image bundled image named {name!r}"
        if ck is not None:
            raise ck.fail(field_name, msg)
        raise BerensonError(msg)
    return read_image(matches[0])


def _painting(
    aid: str,
    name: str,
    img: np.ndarray,
    walls: np.ndarray,
    wi: int,
    side: str,
    at: float,
    width: float,
    bottom: float,
    top: float,
    light: float,
    src: str,
) -> Artwork:
    a, b = walls[wi, :2], walls[wi, 2:]
    e = (b - a) / np.linalg.norm(b - a)
    left_n = np.array([-e[1], e[0]])
    c = a + at * e
    if side == "left":
        # Face normal must be the right of (p1 -> p2): run against the wall direction.
        p1, p2 = c + e * width / 2, c - e * width / 2
        off = left_n
    else:
        p1, p2 = c - e * width / 2, c + e * width / 2
        off = -left_n
    face = np.concatenate([p1 + _ART_OFFSET_M * off, p2 + _ART_OFFSET_M * off])
    return Artwork(aid, name, "painting", _as_u8(img), face, bottom, top, light, wi, None, src)


def _standing(
    aid: str,
    name: str,
    img: np.ndarray,
    at: np.ndarray,
    facing: float,
    width: float,
    depth: float,
    ped: float,
    height: float,
    light: float,
    src: str,
) -> Artwork:
    n = np.array([math.cos(facing), math.sin(facing)])
    t = np.array([-n[1], n[0]])  # left of the facing direction
    front = at + n * depth / 2
    p1, p2 = front - t * width / 2, front + t * width / 2
    # The right of (p1 -> p2) is n, so the face looks out along the facing direction.
    back = at - n * depth / 2
    footprint = np.stack([p1, back - t * width / 2, back + t * width / 2, p2])
    face = np.concatenate([p1 + 1e-3 * n, p2 + 1e-3 * n])
    return Artwork(
        aid, name, "object", _as_u8(img), face, ped, ped + height, light, -1, footprint, src
    )


def _as_u8(img: np.ndarray) -> np.ndarray:
    img = np.asarray(img)
    if img.ndim == 3:
        import cv2

        img = cv2.cvtColor(img[..., :3].astype(np.uint8), cv2.COLOR_RGB2GRAY)
    if img.dtype != np.uint8:
        f = img.astype(np.float64)
        f = (f - f.min()) / max(float(np.ptp(f)), 1e-12) * 255.0
        img = f.astype(np.uint8)
    if img.ndim != 2 or img.shape[0] < 2 or img.shape[1] < 2:
        raise BerensonError(f"artwork image must be a 2-D picture, got shape {img.shape}")
    img = np.ascontiguousarray(img)
    img.setflags(write=False)
    return img


def _check_overlaps(artworks: Sequence[Artwork], ck: _Checker) -> None:
    paintings = [(i, a) for i, a in enumerate(artworks) if a.kind == "painting"]
    for j, (i, a) in enumerate(paintings):
        for _, b in paintings[j + 1 :]:
            if a.wall != b.wall or np.dot(a.normal, b.normal) < 0.99:
                continue
            ca, cb = a.centre_xy, b.centre_xy
            gap = float(np.hypot(*(ca - cb)))
            if gap < (a.width_m + b.width_m) / 2 and not (
                a.top_m <= b.bottom_m or b.top_m <= a.bottom_m
            ):
                raise ck.fail(
                    f"artworks[{i}]", f"artwork {a.id!r} overlaps artwork {b.id!r} on wall {a.wall}"
                )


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
_ROUTE = [
    [3, 4], [11, 4], [11, 9], [12.6, 10], [15.4, 10], [20.5, 7], [25, 12], [25.6, 14],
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


def museum_to_dict(museum: Museum) -> dict[str, Any]:
    """A JSON-ready summary of the plan (image sources, not pixels): for indexes and maps."""
    return {
        "name": museum.name,
        "size_m": list(museum.size_m),
        "wall_height_m": museum.wall_height_m,
        "walls": museum.walls.tolist(),
        "rooms": [
            {"name": r.name, "polygon": r.polygon.tolist(), "light": r.light} for r in museum.rooms
        ],
        "doorways": [
            {"name": d.name, "at": [d.x_m, d.y_m], "width_m": d.width_m} for d in museum.doorways
        ],
        "artworks": [
            {
                "id": a.id,
                "name": a.name,
                "kind": a.kind,
                "source": a.source,
                "centre_xy_m": a.centre_xy.tolist(),
                "width_m": round(a.width_m, 4),
                "bottom_m": round(a.bottom_m, 4),
                "top_m": round(a.top_m, 4),
                "light": round(a.light, 4),
            }  # fmt: skip
            for a in museum.artworks
        ],
        "obstacles": [
            {"name": o.name, "polygon": o.polygon.tolist(), "height_m": o.height_m}
            for o in museum.obstacles
        ],
        "route": museum.route.tolist(),
        "start": {
            "x_m": museum.start.x_m,
            "y_m": museum.start.y_m,
            "theta_deg": math.degrees(museum.start.theta_rad),
        },
    }


def museum_file_dict(museum: Museum) -> dict[str, Any]:
    """The museum in the museum-file schema, so :func:`load_museum` reads it back (images by
    their source: ``skimage:NAME`` or a file path)."""
    paintings, standing = [], []
    for a in museum.artworks:
        p1, p2 = a.face[:2], a.face[2:]
        width = float(np.hypot(*(p2 - p1)))
        common = {"id": a.id, "name": a.name, "image": a.source, "width_m": round(width, 6),
                  "height_m": round(a.top_m - a.bottom_m, 6), "light": round(a.light, 6)}  # fmt: skip
        if a.footprint is None:
            w0, w1 = museum.walls[a.wall, :2], museum.walls[a.wall, 2:]
            e = (w1 - w0) / np.linalg.norm(w1 - w0)
            centre = (p1 + p2) / 2
            side = "left" if float(np.dot(p1 - p2, e)) > 0 else "right"
            at = float(np.dot(centre - w0, e))
            paintings.append({**common, "wall": int(a.wall), "side": side, "at_m": round(at, 6),
                              "centre_height_m": round((a.top_m + a.bottom_m) / 2, 6)})  # fmt: skip
        else:
            t = (p2 - p1) / width
            n = np.array([t[1], -t[0]])
            standing.append({**common, "at": np.round(a.footprint.mean(axis=0), 6).tolist(),
                             "facing_deg": round(math.degrees(math.atan2(n[1], n[0])), 6),
                             "depth_m": round(float(np.hypot(*(a.footprint[1] - a.footprint[0]))), 6),
                             "pedestal_height_m": round(a.bottom_m, 6)})  # fmt: skip
    out: dict[str, Any] = {
        "name": museum.name,
        "size_m": list(museum.size_m),
        "outline": museum.outline.tolist(),
        "wall_height_m": museum.wall_height_m,
        "walls": museum.walls.tolist(),
        "rooms": [
            {"name": r.name, "polygon": r.polygon.tolist(), "light": r.light} for r in museum.rooms
        ],  # fmt: skip
        "doorways": [
            {"name": d.name, "at": [d.x_m, d.y_m], "width_m": d.width_m} for d in museum.doorways
        ],  # fmt: skip
        "artworks": paintings,
        "standing_objects": standing,
        "obstacles": [
            {"name": o.name, "polygon": o.polygon.tolist(), "height_m": o.height_m}
            for o in museum.obstacles
        ],  # fmt: skip
        "route": museum.route.tolist(),
        "start": {
            "x_m": museum.start.x_m,
            "y_m": museum.start.y_m,
            "theta_deg": math.degrees(museum.start.theta_rad),
        },  # fmt: skip
    }
    return out
