"""Museum visitors: people with preferences who walk about, stop at artworks and judge them.

Walking uses a grid distance field per artwork (Dijkstra on the free floor, computed once
per museum) plus repulsion from other people and the robot; a visitor never steps into a
wall, another visitor or the robot. During a teaching phase a visitor gives their judgement
of the artwork the robot faces, "positive" or "negative" (the mediators' two-button mouse).
:func:`teaching_days` draws whole days of judgements where the most cited artworks are
judged both ways, as in the seeds' Figure 12.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.world.museum import Museum

JUDGEMENTS = ("positive", "negative")


@dataclass(frozen=True)
class VisitorParams:
    """How visitors walk, look and crowd."""

    n_visitors: int = 6
    radius_m: float = 0.25
    speed_m_s: float = 0.8  # a slow museum walk
    view_distance_m: float = 2.0  # where they stand in front of an artwork
    dwell_min_s: float = 10.0
    dwell_max_s: float = 60.0
    grid_m: float = 0.25
    personal_space_m: float = 1.0  # repulsion from others within this distance

    def __post_init__(self) -> None:
        if (
            not isinstance(self.n_visitors, int)
            or isinstance(self.n_visitors, bool)
            or self.n_visitors < 0
        ):
            raise ValueError(
                f"VisitorParams.n_visitors must be an integer >= 0, got {self.n_visitors!r}"
            )
        for name in ("radius_m", "speed_m_s", "view_distance_m", "grid_m", "personal_space_m"):
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0:
                raise ValueError(f"VisitorParams.{name} must be > 0, got {v!r}")
        if not 0 <= self.dwell_min_s <= self.dwell_max_s:
            raise ValueError("VisitorParams.dwell_min_s must be in [0, dwell_max_s]")


@dataclass(frozen=True)
class Visitor:
    """One person: an id and an appreciation in [-1, 1] of each artwork."""

    id: str
    preferences: Mapping[str, float] = field(default_factory=dict)

    def judge(self, artwork_id: str) -> str:
        """ "positive" or "negative": the button this visitor would have the mediator press."""
        if artwork_id not in self.preferences:
            raise KeyError(f"visitor {self.id} has no opinion of artwork {artwork_id!r}")
        return "positive" if self.preferences[artwork_id] >= 0 else "negative"


@dataclass(frozen=True)
class Taste:
    """What a museum's public thinks: how often each artwork is cited and its mean appreciation."""

    artwork_ids: tuple[str, ...]
    popularity: np.ndarray  # sums to 1
    polarity: np.ndarray  # mean appreciation in [-1, 1]; popular artworks near 0 (divisive)
    visitor_sd: float = 0.5
    day_sd: float = 0.35


def draw_taste(museum: Museum, rng: RngLike = None) -> Taste:
    """A public taste where the most cited artworks divide opinion (seeds, Figure 12)."""
    g = as_generator(rng)
    n = len(museum.artworks)
    pop = g.lognormal(0.0, 0.9, size=n)
    pop /= pop.sum()
    rank = np.argsort(np.argsort(pop)) / max(n - 1, 1)  # 1 = most cited
    sign = np.where(g.random(n) < 0.5, -1.0, 1.0)
    polarity = sign * 0.8 * (1.0 - rank)
    return Taste(museum.artwork_ids, pop, polarity)


def make_visitors(
    museum: Museum,
    n: int,
    rng: RngLike = None,
    *,
    taste: Taste | None = None,
    day_shift: np.ndarray | None = None,
    prefix: str = "v",
) -> list[Visitor]:
    """``n`` visitors whose preferences scatter around the public taste (and the day's mood)."""
    g = as_generator(rng)
    taste = taste if taste is not None else draw_taste(museum, g)
    shift = np.zeros(len(taste.artwork_ids)) if day_shift is None else day_shift
    prefs = np.clip(
        taste.polarity + shift + taste.visitor_sd * g.standard_normal((n, len(shift))), -1, 1
    )
    return [
        Visitor(f"{prefix}{i}", dict(zip(taste.artwork_ids, map(float, prefs[i]), strict=True)))
        for i in range(n)
    ]


@dataclass(frozen=True)
class Judgement:
    """One citation: a visitor judged an artwork."""

    artwork_id: str
    visitor_id: str
    judgement: str


@dataclass(frozen=True)
class TeachingDay:
    """One day of teaching: its visitors and their judgements, in order."""

    day: int
    visitors: tuple[Visitor, ...]
    judgements: tuple[Judgement, ...]

    @property
    def values(self) -> dict[str, str]:
        """The day's value per cited artwork: the majority; a tie (judged both ways) is "surprise"."""
        pos: dict[str, int] = {}
        neg: dict[str, int] = {}
        for j in self.judgements:
            (pos if j.judgement == "positive" else neg)[j.artwork_id] = (
                pos if j.judgement == "positive" else neg
            ).get(j.artwork_id, 0) + 1
        out = {}
        for aid in dict.fromkeys(j.artwork_id for j in self.judgements):
            p, q = pos.get(aid, 0), neg.get(aid, 0)
            out[aid] = "positive" if p > q else "negative" if q > p else "surprise"
        return out


def teaching_days(
    museum: Museum,
    n_days: int,
    rng: RngLike = None,
    *,
    citations_per_day: tuple[int, int] = (6, 36),
    taste: Taste | None = None,
) -> list[TeachingDay]:
    """Draw ``n_days`` days of visitor judgements (6 to 36 a day, as the seeds' museum days).

    Each day brings new visitors and a mood shift, so the same artwork is judged differently
    on different days, and the most cited artworks get both many positive and many negative
    judgements (seeds, Figure 12).
    """
    if not isinstance(n_days, int) or n_days < 0:
        raise ValueError(f"n_days must be an integer >= 0, got {n_days!r}")
    lo, hi = citations_per_day
    if not 1 <= lo <= hi:
        raise ValueError(f"citations_per_day must be 1 <= low <= high, got {citations_per_day!r}")
    g = as_generator(rng)
    taste = taste if taste is not None else draw_taste(museum, g)
    days = []
    for d in range(n_days):
        n = int(g.integers(lo, hi + 1))
        shift = taste.day_sd * g.standard_normal(len(taste.artwork_ids))
        visitors = make_visitors(museum, n, g, taste=taste, day_shift=shift, prefix=f"d{d}v")
        cited = g.choice(len(taste.artwork_ids), size=n, p=taste.popularity)
        judg = tuple(
            Judgement(taste.artwork_ids[k], v.id, v.judge(taste.artwork_ids[k]))
            for v, k in zip(visitors, cited, strict=True)
        )
        days.append(TeachingDay(d, tuple(visitors), judg))
    return days


def citation_counts(days: Sequence[TeachingDay]) -> dict[str, tuple[int, int]]:
    """Per artwork: (positive, negative) citations over the days (the seeds' Figure 12)."""
    out: dict[str, list[int]] = {}
    for day in days:
        for j in day.judgements:
            c = out.setdefault(j.artwork_id, [0, 0])
            c[0 if j.judgement == "positive" else 1] += 1
    return {k: (v[0], v[1]) for k, v in out.items()}


# --------------------------------------------------------------------------------------------
# Walking


class _Floor:
    """Free-floor grid and a distance field to each artwork's viewing spot."""

    def __init__(self, museum: Museum, params: VisitorParams) -> None:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        g = params.grid_m
        lo = museum.outline.min(axis=0)
        nx, ny = (
            int(math.ceil((museum.outline[:, 0].max() - lo[0]) / g)),
            int(math.ceil((museum.outline[:, 1].max() - lo[1]) / g)),
        )
        self.origin, self.g, self.nx, self.ny = lo, g, nx, ny
        self.hi = np.array([nx - 1, ny - 1], dtype=np.int64)  # the last cell
        xs = lo[0] + (np.arange(nx) + 0.5) * g
        ys = lo[1] + (np.arange(ny) + 0.5) * g
        cx, cy = np.meshgrid(xs, ys, indexing="ij")
        pts = np.stack([cx.ravel(), cy.ravel()], axis=1)
        self.centres = pts
        clear = museum.clearance(pts) if len(museum.solid_segments()) else np.full(len(pts), np.inf)
        self.free = (museum.inside(pts) & (clear > params.radius_m + 0.1)).reshape(nx, ny)
        idx = np.arange(nx * ny).reshape(nx, ny)
        rows, cols, wts = [], [], []
        for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
            ra = (slice(max(0, -dx), nx - max(0, dx)), slice(max(0, -dy), ny - max(0, dy)))
            rb = (slice(max(0, dx), nx + min(0, dx)), slice(max(0, dy), ny + min(0, dy)))
            a, ib = idx[ra], idx[rb]
            sa, sb = self.free[ra], self.free[rb]
            ok = sa & sb
            rows.append(a[ok])
            cols.append(ib[ok])
            wts.append(np.full(int(ok.sum()), g * math.hypot(dx, dy)))
        r, c, wt = np.concatenate(rows), np.concatenate(cols), np.concatenate(wts)
        graph = coo_matrix(
            (np.concatenate([wt, wt]), (np.concatenate([r, c]), np.concatenate([c, r]))),
            shape=(nx * ny, nx * ny),
        ).tocsr()
        spots = np.array(
            [a.centre_xy + params.view_distance_m * a.normal for a in museum.artworks]
        ).reshape(-1, 2)
        self.spots = spots
        self.spot_cell = np.array([self.nearest_free(s) for s in spots], dtype=np.int64)
        self.dist = (
            dijkstra(graph, directed=False, indices=self.spot_cell)
            if len(spots)
            else np.zeros((0, nx * ny))
        )
        self.free_flat = self.free.ravel()
        # Per artwork and cell: the neighbour cell a walker steps to (the first of the eight
        # neighbours, clamped to the grid, with the least distance to the spot) and its
        # distance; a step looks them up instead of comparing the eight again.
        ij = np.stack(np.unravel_index(np.arange(nx * ny), (nx, ny)), axis=1)
        nb = self.clamp(ij[:, None, :] + _NB[None, :, :])
        nb_flat = nb[..., 0] * ny + nb[..., 1]  # (cells, 8)
        self.next_cell = np.empty(self.dist.shape, dtype=np.int64)
        self.next_dist = np.empty(self.dist.shape)
        cells = np.arange(nx * ny)
        for k, dist in enumerate(self.dist):  # one artwork at a time: (cells, 8) at most
            d_nb = dist[nb_flat]
            best = np.argmin(d_nb, axis=1)
            self.next_cell[k] = nb_flat[cells, best]
            self.next_dist[k] = d_nb[cells, best]

    def cells(self, pts: np.ndarray) -> np.ndarray:
        """Grid cell ``(P, 2)`` ``[i, j]`` of each point, clamped to the grid."""
        ij = np.floor((pts - self.origin) / self.g).astype(np.int64)
        return self.clamp(ij)

    def clamp(self, ij: np.ndarray) -> np.ndarray:
        """Integer cells ``(..., 2)`` clamped to the grid (a plain min/max: cheaper than clip)."""
        return np.minimum(np.maximum(ij, 0), self.hi)

    def cell(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grid cell indices ``(i, j)`` of each point, clamped to the grid."""
        ij = self.cells(pts)
        return ij[:, 0], ij[:, 1]

    def nearest_free(self, p: np.ndarray) -> int:
        free = np.nonzero(self.free.ravel())[0]
        if len(free) == 0:
            raise BerensonError("no free floor for visitors in this museum")
        d = np.hypot(*(self.centres[free] - p).T)
        return int(free[np.argmin(d)])


def _floor(museum: Museum, params: VisitorParams) -> _Floor:
    key = ("floor", params.grid_m, params.radius_m, params.view_distance_m)
    if key not in museum._cache:
        museum._cache[key] = _Floor(museum, params)
    return museum._cache[key]


_NB = np.array([(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy], dtype=np.int64)


class Crowd:
    """The visitors walking in a museum (a sequence of :class:`Visitor`, with their state)."""

    def __init__(
        self,
        museum: Museum,
        visitors: Sequence[Visitor] | None = None,
        *,
        params: VisitorParams = VisitorParams(),
        avoid: np.ndarray | None = None,
        rng: RngLike = None,
    ) -> None:
        self.museum = museum
        self.params = params
        self._rng = as_generator(rng)
        if visitors is None:
            visitors = make_visitors(museum, params.n_visitors, self._rng)
        self._visitors = list(visitors)
        n = len(self._visitors)
        self.floor = _floor(museum, params) if n else None
        self.positions = np.zeros((n, 2))
        self.headings = np.zeros(n)
        self.target = np.zeros(n, dtype=np.int64)
        self.dwell_s = np.zeros(n)  # > 0 while viewing
        self.stuck_s = np.zeros(n)
        self.blocked = 0
        if n:
            self._place(avoid)

    def __len__(self) -> int:
        return len(self._visitors)

    def __getitem__(self, i: int) -> Visitor:
        return self._visitors[i]

    def __iter__(self) -> Iterator[Visitor]:
        return iter(self._visitors)

    def _place(self, avoid: np.ndarray | None) -> None:
        g, fl, p = self._rng, self.floor, self.params
        free = np.nonzero(fl.free_flat)[0]
        if len(free) == 0:
            raise BerensonError(
                "no free floor for visitors in this museum", path=self.museum.source or None
            )
        chosen: list[np.ndarray] = []
        for _ in range(len(self)):
            for _try in range(500):
                c = fl.centres[free[int(g.integers(len(free)))]]
                if all(np.hypot(*(c - q)) > 2.5 * p.radius_m for q in chosen) and (
                    avoid is None or np.hypot(*(c - avoid[:2])) > avoid[2] + p.radius_m + 0.5
                ):
                    break
            else:
                raise BerensonError(
                    f"no room for {len(self)} visitors in this museum",
                    path=self.museum.source or None,
                )
            chosen.append(c)
        self.positions = np.array(chosen, dtype=np.float64)
        self.headings = g.uniform(-math.pi, math.pi, len(self))
        if len(self.museum.artworks):
            self.target = self._pick_targets(np.arange(len(self)), np.full(len(self), -1))

    def _pick_targets(self, who: np.ndarray, current: np.ndarray) -> np.ndarray:
        ids = self.museum.artwork_ids
        fl = self.floor
        ci, cj = fl.cell(self.positions[who])
        out = []
        for i, cur, cell in zip(who, current, ci * fl.ny + cj, strict=True):
            w = np.array([abs(self._visitors[i].preferences.get(a, 0.0)) + 0.2 for a in ids])
            if 0 <= cur < len(ids) and len(ids) > 1:
                w[cur] = 0.0
            reachable = np.isfinite(fl.dist[:, cell])
            w = np.where(reachable, w, 0.0)
            if w.sum() <= 0:
                w = np.ones(len(ids))
            out.append(int(self._rng.choice(len(ids), p=w / w.sum())))
        return np.array(out, dtype=np.int64)

    def circles(self) -> np.ndarray:
        """``(V, 3)`` ``[x, y, radius]`` for rendering and range sensing."""
        return np.concatenate(
            [self.positions, np.full((len(self), 1), self.params.radius_m)], axis=1
        )

    def step(self, dt_s: float, robot: np.ndarray | None = None) -> None:
        """Advance everyone by ``dt_s``; ``robot`` is ``[x, y, radius]`` to keep clear of."""
        n = len(self)
        if n == 0 or self.floor is None or not len(self.museum.artworks):
            return  # nothing to look at: people stand still
        p, fl = self.params, self.floor
        viewing = self.dwell_s > 0
        self.dwell_s = np.maximum(self.dwell_s - dt_s, 0.0)
        done = viewing & (self.dwell_s == 0)
        if done.any():
            idx = np.nonzero(done)[0]
            self.target[idx] = self._pick_targets(idx, self.target[idx])
        walking = self.dwell_s == 0
        # Desired direction: down the distance field of the target spot.
        ij = fl.cells(self.positions)
        here = ij[:, 0] * fl.ny + ij[:, 1]
        goal = fl.spots[self.target]
        to_goal = goal - self.positions
        dist_goal = np.hypot(to_goal[:, 0], to_goal[:, 1])
        step_to = fl.centres[fl.next_cell[self.target, here]]
        direct = dist_goal < 1.5 * fl.g * 2
        desired = np.where(
            (direct | ~np.isfinite(fl.next_dist[self.target, here]))[:, None],
            to_goal,
            step_to - self.positions,
        )
        desired /= np.maximum(np.hypot(desired[:, 0], desired[:, 1]), 1e-9)[:, None]
        # Repulsion from other people and the robot.
        others = self.positions
        if robot is not None:
            others = np.concatenate([others, robot[None, :2]])
        diff = self.positions[:, None, :] - others[None, :, :]
        dd = np.hypot(diff[..., 0], diff[..., 1])
        rows = np.arange(n)
        dd[rows, rows] = np.inf
        push = np.where(
            (dd < p.personal_space_m)[..., None], diff / np.maximum(dd, 1e-6)[..., None] ** 2, 0.0
        ).sum(axis=1)
        v = desired + 0.3 * push
        v /= np.maximum(np.hypot(v[:, 0], v[:, 1]), 1e-9)[:, None]
        stride = np.minimum(p.speed_m_s * dt_s, dist_goal)
        arrive = walking & (dist_goal < 0.3)
        move = walking & ~arrive
        if arrive.any():
            idx = np.nonzero(arrive)[0]
            self.dwell_s[idx] = self._rng.uniform(p.dwell_min_s, p.dwell_max_s, len(idx))
            nrm = np.array([self.museum.artworks[k].normal for k in self.target[idx]])
            self.headings[idx] = np.arctan2(-nrm[:, 1], -nrm[:, 0])
        # Try the wished step, then side-steps turning more and more (random side first).
        final = self.positions.copy()
        pending = move.copy()
        side = np.where(self._rng.random(n) < 0.5, 1.0, -1.0)
        vx, vy = v[:, 0], v[:, 1]
        vr = np.empty_like(v)
        clear = _Clearance(self, robot)
        for ang in (0.0, 0.6, -0.6, 1.2, -1.2, 1.8, -1.8):
            if not pending.any():
                break
            a = ang * side
            ca, sa = np.cos(a), np.sin(a)
            vr[:, 0] = ca * vx - sa * vy
            vr[:, 1] = sa * vx + ca * vy
            cand = np.where(pending[:, None], final + vr * stride[:, None], final)
            ok = pending & clear(cand, final)
            final = np.where(ok[:, None], cand, final)
            self.headings = np.where(ok, np.arctan2(vr[:, 1], vr[:, 0]), self.headings)
            pending &= ~ok
        self.blocked += int(np.count_nonzero(pending))
        self.stuck_s = np.where(pending, self.stuck_s + dt_s, 0.0)
        self.positions = final
        lost = self.stuck_s > 3.0
        if lost.any():
            idx = np.nonzero(lost)[0]
            self.target[idx] = self._pick_targets(idx, self.target[idx])
            self.stuck_s[idx] = 0.0


class _Clearance:
    """The clearance test of one crowd step (the robot and the thresholds are fixed for it).

    A candidate position is clear when it keeps the radius from every solid segment, twice
    the radius from everyone else's current and candidate spot, and the robot's radius plus
    one from the robot. The people and the robot are tested in one ``(V, 2V + 1)`` distance
    table: the same distances and comparisons as one table per kind.
    """

    def __init__(self, crowd: Crowd, robot: np.ndarray | None) -> None:
        r = crowd.params.radius_m
        n = len(crowd)
        self.r = r
        self.segs = crowd.museum.solid_table()
        self.robot = None if robot is None else robot[None, :2]
        thr = np.full(2 * n + (robot is not None), 2 * r)
        if robot is not None:
            thr[-1] = robot[2] + r
        self.thr = thr
        self.me = _oneself(n, len(thr))

    def __call__(self, cand: np.ndarray, current: np.ndarray) -> np.ndarray:
        """Which rows of ``cand`` ``(V, 2)`` are clear (``current``: where everyone stands)."""
        segs = self.segs
        ok = segs.distance(cand).min(axis=1) >= self.r if len(segs) else np.ones(len(cand), bool)
        # No "inside the outline" test: steps are shorter than the radius, so keeping clear of
        # every solid segment (the outline included) already keeps people inside.
        parts = [current, cand] if self.robot is None else [current, cand, self.robot]
        ref = np.concatenate(parts)
        d = np.hypot(cand[:, None, 0] - ref[None, :, 0], cand[:, None, 1] - ref[None, :, 1])
        ok &= ((d >= self.thr) | self.me).all(axis=1)
        return ok


@functools.lru_cache(maxsize=8)
def _oneself(n: int, width: int) -> np.ndarray:
    """Read-only ``(n, width)`` mask of one's own current and candidate spot in the table."""
    me = np.zeros((n, width), dtype=bool)
    me[np.arange(n), np.arange(n)] = True
    me[np.arange(n), n + np.arange(n)] = True
    me.flags.writeable = False
    return me
