"""Simulated observers: is the robot's taste readable? (RO-MAN 2017 section III-C, Table V).

In the seeds' third experiment visitors watched Berenson in the museum, got a map of the 28
learned objects, and marked those the robot seemed interested in, and whether it liked them.
Table V splits the objects by how often they were mentioned: of those mentioned fewer than 3
times (18 objects) 12 of 21 observations were right (0.57), of those mentioned more often
(11 objects) 46 of 60 (0.76).

Here a visitor is a small model whose every choice is a parameter of :class:`ObserverParams`:
it comes upon the robot, stands a few metres from it and watches for a limited time, seeing
it only within a limited range and in line of sight (walls block), and looks all the time (attentive) or in
glances (inattentive). It notes an object when it has watched the robot near that object and
facing it for a while, and reads "likes" or "dislikes" from the face shown then (joy versus
sadness) and from the movement (the robot heads for the object and stays versus turns away
soon). Its answer is right when it matches the value the robot was taught for that object.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.body.head import EXPRESSIONS
from berenson.world.geometry import ray_segments_t

#: The seeds' Table V (RO-MAN 2017): objects mentioned fewer / more than 3 times.
SEEDS_TABLE5 = {
    "few": {"objects": 18, "right": 12, "observations": 21, "rate": 0.57},
    "often": {"objects": 11, "right": 46, "observations": 60, "rate": 0.76},
}


@dataclass(frozen=True)
class ObserverParams:
    """The visitor model. The seeds give none of these numbers; each default is a guess at a
    museum visitor watching a robot, chosen before any measurement.

    Attributes
    ----------
    n_observers : visitors who watch during one visit.
    watch_s : how long each watches (a visitor passing by, not the whole visit).
    attentive_share : share of observers who keep their eyes on the robot; the others glance.
    glance_share : an inattentive observer looks at the robot this share of the time ...
    glance_s : ... in looks of this mean length (exponential spells of looking and not).
    view_range_m : the robot is seen up to this distance, in line of sight (walls block).
    stand_min_m, stand_max_m : a visitor comes upon the robot and stands this far from it (in
        line of sight, uniform between the two) when the watch begins, and stays there.
    min_distance_m : observers stand at least this far from walls and obstacles.
    near_m : the robot is "looking at" an object within this distance, facing it (its
        camera's view): a visitor can tell what it looks at from a few metres away.
    fov_deg : the robot "faces" an object whose centre is within this view angle.
    gap_s : two stretches at the same object closer than this are one stay.
    notice_s : an object is noted after watching the robot at it this long in one stay.
    stay_s : a stay this long or longer reads as "stays"; shorter as "turns away".
    approach_m : the robot "heads for" the object when it got this much closer during the stay
        or in the ``lead_s`` before it.
    lead_s : how far back before a stay its approach is judged.
    face_weight, motion_weight : weights of the face (joy minus sadness share, in [-1, 1]) and
        of the movement (+1 heads for it and stays, -1 turns away, 0 neither) in the reading.
    often_at : Table V's split: objects mentioned at least this often are "often" (the seeds
        write "< 3" and "> 3"; 18 + 11 = 29 of their 28 objects, so one side included 3).
    """

    n_observers: int = 20
    watch_s: float = 120.0
    attentive_share: float = 0.5
    glance_share: float = 0.4
    glance_s: float = 3.0
    view_range_m: float = 10.0
    stand_min_m: float = 3.0
    stand_max_m: float = 6.0
    min_distance_m: float = 0.5
    near_m: float = 4.0
    fov_deg: float = 60.0
    gap_s: float = 1.0
    notice_s: float = 2.0
    stay_s: float = 5.0
    approach_m: float = 0.5
    lead_s: float = 5.0
    face_weight: float = 1.0
    motion_weight: float = 0.5
    often_at: int = 3

    def __post_init__(self) -> None:
        if self.n_observers < 1:
            raise ValueError("n_observers must be >= 1")
        if self.often_at < 2:
            raise ValueError("often_at must be >= 2")
        for name in ("watch_s", "glance_s", "view_range_m", "near_m", "notice_s", "stay_s",
                     "approach_m", "lead_s", "fov_deg"):  # fmt: skip
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0")
        for name in ("attentive_share", "glance_share"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"{name} must be in [0, 1]")
        for name in ("min_distance_m", "gap_s", "face_weight", "motion_weight"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be >= 0")
        if not 0 < self.stand_min_m <= self.stand_max_m:
            raise ValueError("need 0 < stand_min_m <= stand_max_m")
        if self.face_weight + self.motion_weight == 0:
            raise ValueError("face_weight and motion_weight cannot both be 0")


@dataclass(frozen=True)
class Observation:
    """One observer's mark on the map: an object, the value read, and the truth."""

    observer: int
    attentive: bool
    artwork_id: str
    read: str  # "positive" (likes) | "negative" (dislikes)
    truth: str
    watched_s: float

    @property
    def right(self) -> bool:
        """The reading matches the value the robot was taught."""
        return self.read == self.truth


@dataclass
class Observers:
    """What the observers of one visit marked (``observations``) and where they stood."""

    params: ObserverParams
    observations: list[Observation]
    positions_m: np.ndarray  # (n_observers, 2)
    windows_s: np.ndarray  # (n_observers, 2) start, end of each watch
    attentive: np.ndarray  # (n_observers,) bool

    def per_object(self, artwork_ids: Sequence[str] | None = None) -> dict[str, dict[str, int]]:
        """Artwork id -> times mentioned and times right (every id listed, 0 if never)."""
        ids = list(artwork_ids) if artwork_ids is not None else []
        out = {a: {"mentioned": 0, "right": 0} for a in ids}
        for o in self.observations:
            d = out.setdefault(o.artwork_id, {"mentioned": 0, "right": 0})
            d["mentioned"] += 1
            d["right"] += int(o.right)
        return out

    def table5(self) -> dict[str, dict[str, Any]]:
        """The seeds' Table V from these observations (see :func:`table5`)."""
        return table5(self.per_object(), often_at=self.params.often_at)

    def summary(self, artwork_ids: Sequence[str] | None = None) -> dict[str, Any]:
        """JSON-ready: parameters, Table V, per-object counts, overall rate."""
        n = len(self.observations)
        right = sum(o.right for o in self.observations)
        return {
            "params": asdict(self.params),
            "table5": self.table5(),
            "per_object": self.per_object(artwork_ids),
            "observations": n,
            "right": right,
            "rate": right / n if n else None,
            "observers_who_marked": len({o.observer for o in self.observations}),
            "positions_m": np.round(self.positions_m, 3).tolist(),
        }


def table5(
    per_object: dict[str, dict[str, int]], *, often_at: int = 3
) -> dict[str, dict[str, Any]]:
    """Table V: objects mentioned ``1 .. often_at - 1`` times (``few``) and ``>= often_at``
    (``often``): number of objects, right, observations and rate (right / observations)."""
    out: dict[str, dict[str, Any]] = {}
    for key, keep in (("few", lambda m: 0 < m < often_at), ("often", lambda m: m >= often_at)):
        rows = [d for d in per_object.values() if keep(d["mentioned"])]
        obs = sum(d["mentioned"] for d in rows)
        right = sum(d["right"] for d in rows)
        out[key] = {"objects": len(rows), "right": right, "observations": obs,
                    "rate": right / obs if obs else None}  # fmt: skip
    return out


def pool_table5(tables: Sequence[dict[str, dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Several visits' Table V added up (objects counted once per visit), with each group's rate
    over visits: ``rate_mean``, ``rate_sd``, ``rate_min``, ``rate_max`` (visits with no such
    object left out) and ``visits`` (how many had one)."""
    out: dict[str, dict[str, Any]] = {}
    for key in ("few", "often"):
        rows = [t[key] for t in tables]
        obs = sum(r["observations"] for r in rows)
        right = sum(r["right"] for r in rows)
        rates = np.array([r["rate"] for r in rows if r["rate"] is not None], dtype=float)
        out[key] = {
            "objects": sum(r["objects"] for r in rows),
            "right": right,
            "observations": obs,
            "rate": right / obs if obs else None,
            "visits": int(rates.size),
            "rate_mean": float(rates.mean()) if rates.size else None,
            "rate_sd": float(rates.std(ddof=1)) if rates.size > 1 else None,
            "rate_min": float(rates.min()) if rates.size else None,
            "rate_max": float(rates.max()) if rates.size else None,
        }
    return out


# ------------------------------------------------------------------------------- geometry


def facing_matrix(
    museum: Any, xy_m: np.ndarray, theta_rad: np.ndarray, *, near_m: float, fov_deg: float
) -> np.ndarray:
    """``(T, A)`` bool: at each pose the robot is within ``near_m`` of artwork A, in front of its
    face, with its centre inside the ``fov_deg`` view (the visit's "facing near", vectorised)."""
    xy = np.asarray(xy_m, dtype=float).reshape(-1, 2)
    th = np.asarray(theta_rad, dtype=float).reshape(-1)
    if not museum.artworks:
        return np.zeros((len(xy), 0), dtype=bool)
    centres = np.array([a.centre_xy for a in museum.artworks])
    normals = np.array([a.normal for a in museum.artworks])
    d = centres[None, :, :] - xy[:, None, :]
    dist = np.hypot(d[..., 0], d[..., 1])
    front = -(d * normals[None]).sum(axis=2) > 0
    bearing = np.arctan2(d[..., 1], d[..., 0]) - th[:, None]
    bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
    return (dist <= near_m) & front & (np.abs(bearing) <= math.radians(fov_deg / 2))


def _distances(museum: Any, xy_m: np.ndarray) -> np.ndarray:
    centres = np.array([a.centre_xy for a in museum.artworks]).reshape(-1, 2)
    d = centres[None, :, :] - np.asarray(xy_m, dtype=float).reshape(-1, 2)[:, None, :]
    return np.hypot(d[..., 0], d[..., 1])


def _stand_point(
    museum: Any, robot_xy: np.ndarray, p: ObserverParams, g: np.random.Generator, tries: int = 200
) -> np.ndarray:
    """A free place ``stand_min_m .. stand_max_m`` from the robot, in its line of sight
    (the nearest acceptable distance is relaxed to the robot's own place after ``tries``)."""
    walls = np.asarray(museum.walls, dtype=float).reshape(-1, 4)
    for _ in range(tries):
        ang = g.uniform(-math.pi, math.pi)
        r = g.uniform(p.stand_min_m, p.stand_max_m)
        q = robot_xy + r * np.array([math.cos(ang), math.sin(ang)])
        if not museum.inside(q[None])[0] or float(museum.clearance(q[None])[0]) < p.min_distance_m:
            continue
        if len(walls) and ray_segments_t(q[None], (robot_xy - q)[None], walls)[0] < 1.0 - 1e-9:
            continue
        return q
    return np.asarray(robot_xy, dtype=float).copy()


def _glances(
    n: int, dt_s: float, share: float, mean_s: float, g: np.random.Generator
) -> np.ndarray:
    """``n`` samples alternating looking / not looking in exponential spells (``share`` looking)."""
    out = np.zeros(n, dtype=bool)
    if share <= 0:
        return out
    if share >= 1:
        out[:] = True
        return out
    look = bool(g.random() < share)
    i = 0
    while i < n:
        mean = mean_s if look else mean_s * (1 - share) / share
        k = max(1, round(g.exponential(mean) / dt_s))
        out[i : i + k] = look
        i += k
        look = not look
    return out


def _runs(mask: np.ndarray, gap: int) -> list[tuple[int, int]]:
    """Index ranges ``[start, stop)`` of True runs, runs closer than ``gap`` samples merged."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(idx) > gap + 1)
    starts = np.concatenate([[idx[0]], idx[breaks + 1]])
    stops = np.concatenate([idx[breaks], [idx[-1]]]) + 1
    return list(zip(starts.tolist(), stops.tolist(), strict=True))


# ------------------------------------------------------------------------------- observing


def observe(
    museum: Any,
    truth: dict[str, str],
    *,
    t_s: np.ndarray,
    xy_m: np.ndarray,
    theta_rad: np.ndarray,
    expression: Sequence[str] | np.ndarray,
    params: ObserverParams = ObserverParams(),
    rng: RngLike = None,
    positions_m: np.ndarray | None = None,
    attentive: np.ndarray | None = None,
    windows_s: np.ndarray | None = None,
) -> Observers:
    """Let ``params.n_observers`` visitors watch the robot's recorded visit.

    ``t_s``, ``xy_m`` ``(T, 2)``, ``theta_rad`` and ``expression`` (names of
    ``body.head.EXPRESSIONS`` or their indices) are the robot's true pose and face at regular
    instants; ``truth`` maps artwork id to the value taught (objects not in it are never marked).
    ``positions_m``, ``attentive`` and ``windows_s`` place the observers by hand (tests);
    otherwise they are drawn from ``rng``.
    """
    p = params
    g = as_generator(rng)
    t = np.asarray(t_s, dtype=float).reshape(-1)
    xy = np.asarray(xy_m, dtype=float).reshape(-1, 2)
    th = np.asarray(theta_rad, dtype=float).reshape(-1)
    ex = np.asarray(expression)
    if ex.dtype.kind in "iu":
        ex = np.asarray(EXPRESSIONS)[ex]
    if not (len(t) == len(xy) == len(th) == len(ex)):
        raise ValueError("t_s, xy_m, theta_rad and expression must have the same length")
    n = p.n_observers
    if len(t) < 2:
        return Observers(p, [], np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n, dtype=bool))
    dt = float(np.median(np.diff(t)))
    if attentive is None:
        attentive = g.random(n) < p.attentive_share
    if windows_s is None:
        t0 = g.uniform(t[0], max(t[0], t[-1] - p.watch_s), n)
        windows_s = np.stack([t0, t0 + p.watch_s], axis=1)
    windows_s = np.asarray(windows_s, dtype=float).reshape(n, 2)
    if positions_m is None:
        at = np.searchsorted(t, windows_s[:, 0]).clip(0, len(t) - 1)
        positions_m = np.array([_stand_point(museum, xy[i], p, g) for i in at])
    positions_m = np.asarray(positions_m, dtype=float).reshape(n, 2)
    attentive = np.asarray(attentive, dtype=bool).reshape(n)

    ids = [a.id for a in museum.artworks]
    facing = facing_matrix(museum, xy, th, near_m=p.near_m, fov_deg=p.fov_deg)
    dist = _distances(museum, xy)
    joy = ex == "joy"
    sad = ex == "sadness"
    walls = np.asarray(museum.walls, dtype=float).reshape(-1, 4)
    gap = round(p.gap_s / dt)
    lead = round(p.lead_s / dt)
    observations: list[Observation] = []
    for k in range(n):
        watching = (t >= windows_s[k, 0]) & (t < windows_s[k, 1])
        if not attentive[k]:
            watching &= _glances(len(t), dt, p.glance_share, p.glance_s, g)
        rel = xy - positions_m[k]
        in_range = np.hypot(rel[:, 0], rel[:, 1]) <= p.view_range_m
        sees = watching & in_range
        if sees.any() and len(walls):
            idx = np.flatnonzero(sees)
            # t in units of the observer -> robot vector: a wall before 1 hides the robot
            tt = ray_segments_t(positions_m[k][None], rel[idx], walls)
            sees[idx[tt < 1.0 - 1e-9]] = False
        scores: dict[str, tuple[float, float]] = {}
        for a, aid in enumerate(ids):
            if aid not in truth or truth[aid] not in ("positive", "negative"):
                continue
            for i0, i1 in _runs(facing[:, a], gap):
                seen = sees[i0:i1] & facing[i0:i1, a]
                watched_s = float(seen.sum()) * dt
                if watched_s < p.notice_s:
                    continue
                face = float(joy[i0:i1][seen].mean() - sad[i0:i1][seen].mean())
                stayed = (i1 - i0) * dt >= p.stay_s
                before = dist[max(0, i0 - lead) : i0 + 1, a].max()
                closer = before - dist[i0:i1, a].min() >= p.approach_m
                motion = (1.0 if closer else 0.0) if stayed else -1.0
                s = p.face_weight * face + p.motion_weight * motion
                old = scores.get(aid, (0.0, 0.0))
                scores[aid] = (old[0] + s * watched_s, old[1] + watched_s)
        for aid, (s, w) in scores.items():
            if s > 0:
                read = "positive"
            elif s < 0:
                read = "negative"
            else:  # nothing to go by: the visitor still marks something, a coin decides
                read = "positive" if g.random() < 0.5 else "negative"
            observations.append(Observation(k, bool(attentive[k]), aid, read, truth[aid], w))
    return Observers(p, observations, positions_m, windows_s, attentive)


def observe_visit(
    result: Any, params: ObserverParams = ObserverParams(), rng: RngLike = None
) -> Observers:
    """:func:`observe` on a :class:`~berenson.experiments.visit.VisitResult` (its timeline's
    true poses and expressions, the taught values as the truth)."""
    tl = result.timeline
    return observe(
        result.museum,
        result.taught,
        t_s=tl["t_s"],
        xy_m=np.stack([tl["x_m"], tl["y_m"]], axis=1),
        theta_rad=tl["heading_rad"],
        expression=tl["expression"],
        params=params,
        rng=rng,
    )
