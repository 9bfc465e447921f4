"""Museum files: reading a YAML/JSON floor plan into a :class:`~berenson.world.museum.Museum`
(every field checked, with size limits, before anything is built) and writing one back.

:func:`load_museum` and :func:`museum_from_dict` read; :func:`museum_to_dict` and
:func:`museum_file_dict` write (the latter in the schema :func:`load_museum` reads). Their
public names are also importable from :mod:`berenson.world.museum`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from berenson.body.robot import Pose
from berenson.errors import BerensonError
from berenson.io import is_image_path, read_image
from berenson.world.geometry import (
    point_segment_distance,
    points_in_polygon,
    polygon_segments,
)
from berenson.world.museum import (
    _ART_OFFSET_M,
    WALL_HEIGHT_M,
    Artwork,
    Doorway,
    Museum,
    Obstacle,
    Room,
)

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
