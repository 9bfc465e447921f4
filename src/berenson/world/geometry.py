"""Vectorised 2-D geometry for the world: rays against segments and circles, distances.

Segments are ``(S, 4)`` float arrays ``[x1, y1, x2, y2]``; rays are origins ``(R, 2)`` and
directions ``(R, 2)`` (not necessarily unit: the returned ``t`` is in units of the direction).
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-12


def ray_segments(
    origins: np.ndarray, dirs: np.ndarray, segs: np.ndarray, *, t_min: float = 1e-9
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest hit of each ray on any segment.

    Returns
    -------
    t : (R,) ray parameter of the nearest hit (``inf`` where none)
    index : (R,) index of the segment hit (-1 where none)
    u : (R,) position along the hit segment in [0, 1] (from its first end)
    """
    origins, dirs = _rays(origins, dirs)
    n = dirs.shape[0]
    if len(segs) == 0:
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64), np.zeros(n)
    t, u = _segment_hits(origins, dirs, segs, t_min)
    idx = np.argmin(t, axis=1)
    rows = np.arange(n)
    t_best = t[rows, idx]
    hit = np.isfinite(t_best)
    return t_best, np.where(hit, idx, -1), np.where(hit, u[rows, idx], 0.0)


def ray_segments_t(
    origins: np.ndarray, dirs: np.ndarray, segs: np.ndarray, *, t_min: float = 1e-9
) -> np.ndarray:
    """The ``t`` of :func:`ray_segments` alone (the same values, without index and ``u``)."""
    origins, dirs = _rays(origins, dirs)
    if len(segs) == 0:
        return np.full(dirs.shape[0], np.inf)
    return _segment_hits(origins, dirs, segs, t_min)[0].min(axis=1)


def _rays(origins: np.ndarray, dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Origins and directions as float ``(R, 2)`` arrays (one origin is shared by every ray)."""
    origins = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
    dirs = np.asarray(dirs, dtype=np.float64).reshape(-1, 2)
    n = dirs.shape[0]
    if origins.shape[0] == 1 and n > 1:
        origins = np.broadcast_to(origins, (n, 2))
    return origins, dirs


def _segment_hits(
    origins: np.ndarray, dirs: np.ndarray, segs: np.ndarray, t_min: float
) -> tuple[np.ndarray, np.ndarray]:
    """Every ray against every segment: ``t`` (``inf`` where it misses) and ``u``, ``(R, S)``."""
    ax, ay = segs[:, 0][None, :], segs[:, 1][None, :]
    ex, ey = (segs[:, 2] - segs[:, 0])[None, :], (segs[:, 3] - segs[:, 1])[None, :]
    dx, dy = dirs[:, 0:1], dirs[:, 1:2]
    wx, wy = ax - origins[:, 0:1], ay - origins[:, 1:2]
    denom = dx * ey - dy * ex
    # 1 / denom where the ray is not parallel to the segment, NaN (a miss) where it is; the
    # division runs only there (a near-parallel denom, even subnormal, would overflow)
    inv = np.divide(1.0, denom, out=np.full(denom.shape, np.nan), where=np.abs(denom) > _EPS)
    t = (wx * ey - wy * ex) * inv
    u = (wx * dy - wy * dx) * inv
    ok = (t > t_min) & (u >= 0.0) & (u <= 1.0)
    return np.where(ok, t, np.inf), u


def ray_hits(
    origin: np.ndarray, dirs: np.ndarray, segs: np.ndarray, *, t_min: float = 1e-9
) -> tuple[np.ndarray, np.ndarray]:
    """Every ray (one shared origin) against every segment: ``t`` and ``u``, both ``(R, S)``.

    ``t`` is ``inf`` where a ray misses a segment; take the nearest over any subset of
    segments with :func:`nearest`.
    """
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    ex, ey = (segs[:, 2] - segs[:, 0])[None, :], (segs[:, 3] - segs[:, 1])[None, :]
    wx, wy = (segs[:, 0] - o[0])[None, :], (segs[:, 1] - o[1])[None, :]
    dx, dy = dirs[:, 0:1], dirs[:, 1:2]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / denom
        t = (wx * ey - wy * ex) * inv
        u = (wx * dy - wy * dx) * inv
    ok = (t > t_min) & (u >= 0.0) & (u <= 1.0)
    return np.where(ok, t, np.inf), u


def nearest(
    t: np.ndarray, u: np.ndarray, lo: int, hi: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest hit among segments ``lo:hi`` of :func:`ray_hits` output: ``(t, index, u)``."""
    n = t.shape[0]
    if hi <= lo:
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64), np.zeros(n)
    sub = t[:, lo:hi]
    idx = np.argmin(sub, axis=1)
    rows = np.arange(n)
    tb = sub[rows, idx]
    hit = np.isfinite(tb)
    return tb, np.where(hit, idx, -1), np.where(hit, u[rows, lo + idx], 0.0)


def ray_circles(
    origins: np.ndarray, dirs: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nearest entry of each ray into any circle: ``(t, index)`` (``inf`` / -1 where none)."""
    origins, dirs, centres, radii = _circle_args(origins, dirs, centres, radii)
    n = dirs.shape[0]
    if len(centres) == 0:
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64)
    t = _circle_entries(origins, dirs, centres, radii)
    idx = np.argmin(t, axis=1)
    t_best = t[np.arange(n), idx]
    return t_best, np.where(np.isfinite(t_best), idx, -1)


def ray_circles_t(
    origins: np.ndarray, dirs: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """The ``t`` of :func:`ray_circles` alone (the same values, without the index)."""
    origins, dirs, centres, radii = _circle_args(origins, dirs, centres, radii)
    if len(centres) == 0:
        return np.full(dirs.shape[0], np.inf)
    return _circle_entries(origins, dirs, centres, radii).min(axis=1)


def _circle_args(
    origins: np.ndarray, dirs: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    origins = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
    dirs = np.asarray(dirs, dtype=np.float64).reshape(-1, 2)
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64)
    if radii.ndim > 1 or radii.size not in (1, len(centres)):
        raise ValueError(f"radii must be one value or one per circle, got shape {radii.shape}")
    return origins, dirs, centres, radii


def _circle_entries(
    origins: np.ndarray, dirs: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Entry ``t`` of every ray into every circle, ``(R, C)`` (``inf`` where it misses)."""
    ox = origins[:, 0:1] - centres[None, :, 0]
    oy = origins[:, 1:2] - centres[None, :, 1]
    dx, dy = dirs[:, 0:1], dirs[:, 1:2]
    a = dx * dx + dy * dy
    b = 2.0 * (ox * dx + oy * dy)
    c = ox * ox + oy * oy - radii**2
    disc = b * b - 4.0 * a * c
    with np.errstate(invalid="ignore"):
        sq = np.sqrt(disc, out=np.full_like(disc, np.nan), where=disc >= 0)  # NaN: no crossing
        t = (-b - sq) / (2.0 * a)
    # A ray starting inside a circle hits it at once (t = 0).
    t = np.where(c <= 0, 0.0, t)
    # NaN (no crossing) and negative t (circle behind) are misses; +inf stays a miss.
    return np.where(t >= 0, t, np.inf)


def point_segment_distance(points: np.ndarray, segs: np.ndarray | SegmentTable) -> np.ndarray:
    """Euclidean distance from each point ``(P, 2)`` to each segment: ``(P, S)``.

    ``segs`` may be a :class:`SegmentTable` (its edges are then not recomputed).
    """
    table = segs if isinstance(segs, SegmentTable) else SegmentTable(segs)
    return table.distance(points)


class SegmentTable:
    """Segments ``(S, 4)`` with their edge vectors precomputed, for repeated distance queries.

    :meth:`distance` gives the same values as :func:`point_segment_distance` on ``segs``.
    """

    def __init__(self, segs: np.ndarray) -> None:
        segs = np.asarray(segs, dtype=np.float64).reshape(-1, 4)
        self.segs = segs
        self.ax, self.ay = segs[:, 0], segs[:, 1]
        self.ex, self.ey = segs[:, 2] - self.ax, segs[:, 3] - self.ay
        self.ee = self.ex * self.ex + self.ey * self.ey
        self.proper = bool((self.ee > 0).all())  # no zero-length segment

    def __len__(self) -> int:
        return len(self.segs)

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Euclidean distance from each point ``(P, 2)`` to each segment: ``(P, S)``."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if len(self.segs) == 0:
            return np.full((len(points), 0), np.inf)
        ex, ey, ee = self.ex, self.ey, self.ee
        px, py = points[:, 0:1] - self.ax, points[:, 1:2] - self.ay
        proj = px * ex + py * ey
        if self.proper:
            s = proj / ee
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                s = np.where(ee > 0, proj / ee, 0.0)
        s = np.minimum(1.0, np.maximum(0.0, s))  # clip to [0, 1]
        qx, qy = px - s * ex, py - s * ey
        return np.sqrt(qx * qx + qy * qy)


def points_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd rule: which points ``(P, 2)`` lie inside ``polygon`` ``(V, 2)``."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    poly = np.asarray(polygon, dtype=np.float64)
    x, y = points[:, 0:1], points[:, 1:2]
    x1, y1 = poly[None, :, 0], poly[None, :, 1]
    x2, y2 = np.roll(poly[:, 0], -1)[None, :], np.roll(poly[:, 1], -1)[None, :]
    crosses = (y1 > y) != (y2 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xin = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
    inside = crosses & (x < xin)
    return (np.count_nonzero(inside, axis=1) % 2) == 1


def polygon_segments(polygon: np.ndarray) -> np.ndarray:
    """The closed outline of ``polygon`` ``(V, 2)`` as ``(V, 4)`` segments."""
    poly = np.asarray(polygon, dtype=np.float64)
    return np.concatenate([poly, np.roll(poly, -1, axis=0)], axis=1)
