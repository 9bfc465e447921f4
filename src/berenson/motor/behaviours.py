"""Behaviours feeding the heading field (MODEL section 5, RO-MAN Fig. 5).

Each behaviour turns what it senses into an input over world headings (one value per field
neuron): artwork appreciation (toward a positive winner, away from a negative one), route
following (compass heading to the next waypoint), random exploration, obstacle repulsion
(infrared, ultrasonic and laser at their angles), the joystick, and the switch that
alternately inhibits route following and appreciation.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from berenson._rng import RngLike, as_generator
from berenson.body.robot import RangeScan
from berenson.neural.field import gaussian_bump, wrap_rad

#: Horizontal field of view of the eye camera (degrees) and the frame width (pixels).
CAMERA_FOV_DEG = 60.0
FRAME_WIDTH_PX = 320


def camera_angle_rad(
    x_px: float, *, width_px: int = FRAME_WIDTH_PX, fov_deg: float = CAMERA_FOV_DEG
) -> float:
    """Heading offset of image column ``x_px``: right of centre = clockwise = negative."""
    return -math.radians((x_px / width_px - 0.5) * fov_deg)


@dataclass(frozen=True)
class BehaviourParams:
    """Strengths and widths of the behaviour inputs (field input units; peak 1 = a full target).

    Attributes
    ----------
    input_sigma_deg : width of every attractive input bump.
    appreciation_gain : input amplitude per unit of the winner's feeling share (negative winners
        repel with it too); appreciation_max caps it.
    appreciation_trace_tau_s : leaky memory of the last vision answers (vision 15 Hz, motor 10 Hz).
    repulsion_sigma_deg : width of the negative bump put at a disliked artwork's direction.
    route_gain : amplitude at the compass heading of the next waypoint.
    waypoint_radius_m : a waypoint counts as reached within this distance.
    route_stall_s, route_stall_progress_m, route_detour_m : a waypoint the route phase has
        not brought the robot ``route_stall_progress_m`` nearer to for ``route_stall_s``
        seconds of route following (stops in front of an artwork do not count) is not
        reachable straight (a wall between, a local minimum against the obstacles'
        repulsion): the follower backs off along the leg to the waypoint, to the point
        ``route_detour_m`` before the robot's place on it (at most to the leg's start), then
        tries again from there; stalled on the way back, or stalled again on that waypoint
        after coming back, it gives the waypoint up and goes on to the next (issue 13).
        ``route_stall_s=0`` turns this off (before issue 13).
    exploration_gain, exploration_tau_s, exploration_sd_deg : strength of the wandering heading,
        and the time constant and spread (deg/s) of its random turning speed.
    obstacle_gain, obstacle_sigma_deg : repulsion at an obstacle's heading, times its activity.
    obstacle_range_m, obstacle_stop_m : activity is 0 beyond range, 1 at the stop distance.
    joystick_gain : amplitude at the joystick heading.
    other_object_gain : after a negative winner, attraction toward the best other object in
        view (a positive one, else a neutral one; the seeds: "heads in the direction of any
        other object"), times the winner's strength; 0 turns it off (before issue 13).
    """

    input_sigma_deg: float = 15.0
    appreciation_gain: float = 2.0
    appreciation_max: float = 1.4
    appreciation_trace_tau_s: float = 0.5
    repulsion_sigma_deg: float = 30.0
    route_gain: float = 0.9
    waypoint_radius_m: float = 1.2
    route_stall_s: float = 10.0
    route_stall_progress_m: float = 0.5
    route_detour_m: float = 2.5
    exploration_gain: float = 0.8
    exploration_tau_s: float = 3.0
    exploration_sd_deg: float = 15.0
    obstacle_gain: float = 1.5
    obstacle_sigma_deg: float = 15.0
    obstacle_range_m: float = 1.0
    obstacle_stop_m: float = 0.15
    joystick_gain: float = 1.0
    other_object_gain: float = 1.0

    def __post_init__(self) -> None:
        for name in (
            "input_sigma_deg", "appreciation_trace_tau_s", "repulsion_sigma_deg",
            "waypoint_radius_m", "exploration_tau_s", "obstacle_sigma_deg", "obstacle_range_m",
            "route_stall_progress_m", "route_detour_m",
        ):  # fmt: skip
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        for name in ("appreciation_gain", "appreciation_max", "route_gain", "route_stall_s", "exploration_gain", "obstacle_gain", "joystick_gain", "exploration_sd_deg", "obstacle_stop_m", "other_object_gain"):  # fmt: skip
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0")
        if self.obstacle_stop_m >= self.obstacle_range_m:
            raise ValueError("obstacle_stop_m must be < obstacle_range_m")


def bump(heading_rad: float, amplitude: float, sigma_deg: float, n_neurons: int) -> np.ndarray:
    """A Gaussian input of ``amplitude`` at world heading ``heading_rad``."""
    return gaussian_bump(
        heading_rad, sigma_rad=math.radians(sigma_deg), amplitude=amplitude, n_neurons=n_neurons
    )


# ----------------------------------------------------------------------------- appreciation


class Appreciation:
    """Artwork appreciation: the where channel's winner direction, signed by its value.

    A positive winner attracts (a bump at its world heading); a negative one repels (a wider
    negative bump); neutral and surprise give nothing. Vision answers arrive faster than the
    motor loop, so they are kept in a leaky trace (``appreciation_trace_tau_s``).
    """

    def __init__(self, params: BehaviourParams, n_neurons: int) -> None:
        self.params = params
        self.n = n_neurons
        self.trace = np.zeros(n_neurons)

    def observe(
        self,
        heading_rad: float,
        x_px: float,
        label: str,
        strength: float,
        dt_s: float,
        *,
        other_px: float | None = None,
    ) -> None:
        """Add one vision answer: winner column ``x_px`` seen at compass ``heading_rad``.

        ``other_px``: with a negative winner, the column of the best other object in view
        (positive, else neutral), which then attracts with ``other_object_gain``.
        """
        p = self.params
        target = wrap_rad(heading_rad + camera_angle_rad(x_px))
        s = min(min(max(float(strength), 0.0), 1.0) * p.appreciation_gain, p.appreciation_max)
        if label == "positive":
            new = bump(target, s, p.input_sigma_deg, self.n)
        elif label == "negative":
            new = -bump(target, s, p.repulsion_sigma_deg, self.n)
            if other_px is not None and p.other_object_gain > 0:
                other = wrap_rad(heading_rad + camera_angle_rad(other_px))
                gain = min(s * p.other_object_gain, p.appreciation_max)
                new += bump(other, gain, p.input_sigma_deg, self.n)
        else:
            new = np.zeros(self.n)
        k = 1.0 - math.exp(-dt_s / p.appreciation_trace_tau_s)
        self.trace += k * (new - self.trace)

    def decay(self, dt_s: float) -> None:
        """Let the trace fade (no vision answer this tick)."""
        self.trace *= math.exp(-dt_s / self.params.appreciation_trace_tau_s)

    def input(self) -> np.ndarray:
        """The current appreciation input."""
        return self.trace.copy()

    @property
    def attraction(self) -> float:
        """How strongly a liked artwork is pulling now (max of the positive part)."""
        return float(max(self.trace.max(), 0.0))


# ----------------------------------------------------------------------------- route


class RouteFollower:
    """Route following: the compass heading from the odometry position to the next waypoint.

    With ``route_stall_s > 0`` it also notices a waypoint it cannot reach straight (see
    :class:`BehaviourParams`): ``detours`` counts the times it backed off along the leg,
    ``skips`` the waypoints it gave up.
    """

    def __init__(self, waypoints: np.ndarray, params: BehaviourParams, n_neurons: int) -> None:
        w = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        self.waypoints = w
        self.params = params
        self.n = n_neurons
        self.index = 0
        self._started = False
        self.detour: tuple[float, float] | None = None  # the point backed off to, if any
        self.detours = 0
        self.skips = 0
        self._retried = -1  # the waypoint a completed detour came back to try again
        self._best_m = math.inf
        self._stalled_s = 0.0
        self._aim: tuple[int, tuple[float, float] | None] = (-1, None)

    def target_heading(self, x_m: float, y_m: float) -> float | None:
        """World heading to the current waypoint (advancing, cyclically, when it is reached).

        The first call starts at the nearest waypoint; a waypoint is also passed when the
        robot stands on the leg after it, within ``waypoint_radius_m`` of that segment (other
        behaviours took it along the way, so going back would undo the tour). During a
        detour the heading is to the waypoint headed back to, until it is reached.
        """
        if len(self.waypoints) == 0:
            return None
        w = self.waypoints
        r = self.params.waypoint_radius_m
        if not self._started:
            self._started = True
            self.index = int(np.argmin(np.hypot(w[:, 0] - x_m, w[:, 1] - y_m)))
        if self.detour is not None:
            dx, dy = self.detour
            if math.hypot(dx - x_m, dy - y_m) > r:
                return math.atan2(dy - y_m, dx - x_m)
            self.detour = None  # back at the leg's start: try the waypoint again
            self._retried = self.index
        if len(w) > 1:
            a, b = w[self.index], w[(self.index + 1) % len(w)]
            ab = b - a
            t = float(np.dot([x_m - a[0], y_m - a[1]], ab) / max(float(np.dot(ab, ab)), 1e-12))
            if 0.0 < t <= 1.0:
                off = math.hypot(a[0] + t * ab[0] - x_m, a[1] + t * ab[1] - y_m)
                if off <= r:
                    self.index = (self.index + 1) % len(w)
        for _ in range(len(self.waypoints)):
            wx, wy = self.waypoints[self.index]
            if math.hypot(wx - x_m, wy - y_m) > r:
                return math.atan2(wy - y_m, wx - x_m)
            self.index = (self.index + 1) % len(self.waypoints)
        wx, wy = self.waypoints[self.index]
        return math.atan2(wy - y_m, wx - x_m)

    def reset_progress(self) -> None:
        """Forget the progress clock (the route phase is off: time away from the route does
        not count as a stall)."""
        self._best_m = math.inf
        self._stalled_s = 0.0

    def _watch_progress(self, x_m: float, y_m: float, dt_s: float) -> None:
        """Advance the stall clock by ``dt_s`` of route following; detour or skip on a stall."""
        p = self.params
        aim = (self.index, self.detour)
        tx, ty = self.waypoints[self.index] if self.detour is None else self.detour
        d = math.hypot(tx - x_m, ty - y_m)
        if aim != self._aim or d < self._best_m - p.route_stall_progress_m:
            self._aim, self._best_m, self._stalled_s = aim, d, 0.0
            return
        self._stalled_s += dt_s
        if self._stalled_s < p.route_stall_s:
            return
        n = len(self.waypoints)
        if self.detour is None and self._retried != self.index:
            a, b = self.waypoints[(self.index - 1) % n], self.waypoints[self.index]
            ab = b - a
            length = math.hypot(*ab)
            along = float(np.dot([x_m - a[0], y_m - a[1]], ab)) / max(length, 1e-12)
            back = min(max(along - p.route_detour_m, 0.0), length) / max(length, 1e-12)
            self.detour = (float(a[0] + back * ab[0]), float(a[1] + back * ab[1]))
            self.detours += 1
        else:
            self.detour = None
            self.index = (self.index + 1) % n
            self.skips += 1
        self._aim, self._best_m, self._stalled_s = (self.index, self.detour), math.inf, 0.0

    def input(self, x_m: float, y_m: float, dt_s: float = 0.0) -> np.ndarray:
        """The route input at the odometry position (``dt_s``: the route-following time this
        tick adds to the stall clock; 0 leaves it)."""
        h = self.target_heading(x_m, y_m)
        if h is None:
            return np.zeros(self.n)
        if dt_s > 0 and self.params.route_stall_s > 0 and len(self.waypoints) > 1:
            self._watch_progress(x_m, y_m, dt_s)
            h = self.target_heading(x_m, y_m)
        return bump(h, self.params.route_gain, self.params.input_sigma_deg, self.n)


# ----------------------------------------------------------------------------- exploration


class Exploration:
    """Random exploration: a wandering preferred world heading.

    The heading turns at a random angular speed (an Ornstein-Uhlenbeck process with time
    constant ``exploration_tau_s`` and spread ``exploration_sd_deg`` per second), so it wanders
    smoothly; when it points at a near obstacle it is re-drawn among the free directions.
    """

    def __init__(self, params: BehaviourParams, n_neurons: int, rng: RngLike = None) -> None:
        self.params = params
        self.n = n_neurons
        self.rng = as_generator(rng)
        self.heading_rad: float | None = None
        self.turn_rad_s = 0.0

    def input(
        self,
        heading_rad: float,
        dt_s: float,
        *,
        angles_rel_rad: np.ndarray | None = None,
        activity: np.ndarray | None = None,
    ) -> np.ndarray:
        """The exploration input; ``angles_rel_rad``/``activity``: the range sensors now."""
        p = self.params
        if self.heading_rad is None:
            self.heading_rad = heading_rad
        a = math.exp(-dt_s / p.exploration_tau_s)
        sd = math.radians(p.exploration_sd_deg) * math.sqrt(1 - a * a)
        self.turn_rad_s = a * self.turn_rad_s + sd * float(self.rng.standard_normal())
        self.heading_rad = wrap_rad(self.heading_rad + self.turn_rad_s * dt_s)
        if angles_rel_rad is not None and activity is not None and len(activity):
            rel = np.asarray(angles_rel_rad, dtype=float)
            act = np.asarray(activity, dtype=float)
            # Only a sensor above 0.5 can trigger the re-draw: skip the angles when none is.
            if (act > 0.5).any():
                off = np.abs(wrap_rad(rel - wrap_rad(self.heading_rad - heading_rad)))
                near = off < math.radians(20)
            else:
                near = np.zeros(0, dtype=bool)
            if near.any() and act[near].max() > 0.5:
                free = rel[act == 0]
                if len(free):
                    self.heading_rad = wrap_rad(heading_rad + float(self.rng.choice(free)))
                    self.turn_rad_s = 0.0
        return bump(self.heading_rad, p.exploration_gain, p.input_sigma_deg, self.n)


# ----------------------------------------------------------------------------- obstacles


def obstacle_activity(ranges_m: np.ndarray, params: BehaviourParams) -> np.ndarray:
    """Range -> activity in [0, 1]: 0 beyond ``obstacle_range_m``, 1 at ``obstacle_stop_m``."""
    r = np.asarray(ranges_m, dtype=float)
    a = (params.obstacle_range_m - r) / (params.obstacle_range_m - params.obstacle_stop_m)
    return np.minimum(1.0, np.maximum(0.0, a))  # np.clip(a, 0, 1), the same values


_KINDS = ("infrared", "ultrasonic", "laser")


def nothing_seen(scan: RangeScan) -> np.ndarray:
    """Which readings of a ``RangeScan`` (infrared, ultrasonic, laser, in that order) are at
    their sensor's maximum range, i.e. "nothing seen"."""
    return np.concatenate([
        np.asarray(getattr(scan, f"{kind}_m"), dtype=float)
        >= float(getattr(scan, f"{kind}_max_m")) - 1e-9
        for kind in _KINDS
    ])  # fmt: skip


def scan_readings(
    scan: RangeScan, params: BehaviourParams
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every range sensor of a ``RangeScan`` as (angles from the front, ranges, activity).

    A reading at a sensor's maximum range means "nothing seen" and gives no activity.
    """
    r = np.concatenate([np.asarray(getattr(scan, f"{kind}_m"), dtype=float) for kind in _KINDS])
    act = obstacle_activity(r, params)
    act[nothing_seen(scan)] = 0.0
    angles = np.concatenate(
        [np.asarray(getattr(scan, f"{kind}_angles_rad"), dtype=float) for kind in _KINDS]
    )
    return angles, r, act


def scan_activity(scan: RangeScan, params: BehaviourParams) -> tuple[np.ndarray, np.ndarray]:
    """Every range sensor of a ``RangeScan`` as (angles from the front, activity).

    A reading at a sensor's maximum range means "nothing seen" and gives no activity.
    """
    angles, _, act = scan_readings(scan, params)
    return angles, act


def _offset_table(n_neurons: int, sigma_deg: float) -> np.ndarray:
    z = np.minimum(np.arange(n_neurons), n_neurons - np.arange(n_neurons)) * (360.0 / n_neurons)
    return np.exp(-(z**2) / (2 * sigma_deg**2))


@functools.lru_cache(maxsize=16)
def _offset_rows(n_neurons: int, sigma_deg: float) -> np.ndarray:
    """Row ``n - i`` is the offset table shifted to neuron ``i``: ``table[(x - i) % n]``.

    A read-only ``(n + 1, n)`` window view of the table written twice, computed once.
    """
    table = _offset_table(n_neurons, sigma_deg)
    rows = sliding_window_view(np.concatenate([table, table]), n_neurons)
    rows.flags.writeable = False
    return rows


def obstacle_input(
    heading_rad: float,
    angles_rel_rad: np.ndarray,
    activity: np.ndarray,
    params: BehaviourParams,
    n_neurons: int,
) -> np.ndarray:
    """Repulsion: minus the strongest activity-weighted Gaussian over sensors, at world headings."""
    act = np.asarray(activity, dtype=float)
    keep = act > 0
    if not keep.any():
        return np.zeros(n_neurons)
    where = heading_rad + np.asarray(angles_rel_rad, dtype=float)[keep] + math.pi
    idx = np.round(where / (2 * math.pi) * n_neurons).astype(np.intp) % n_neurons
    shifted = _offset_rows(n_neurons, params.obstacle_sigma_deg)[n_neurons - idx]
    g = act[keep, None] * shifted
    return -params.obstacle_gain * g.max(axis=0)


# ----------------------------------------------------------------------------- joystick


@dataclass(frozen=True)
class JoystickCommand:
    """Manual control: a wished world heading (rad) and a speed scale in [0, 1]."""

    heading_rad: float
    speed: float = 1.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.heading_rad):
            raise ValueError("heading_rad must be finite")
        if not 0.0 <= self.speed <= 1.0:
            raise ValueError("speed must be in [0, 1]")


def joystick_input(
    cmd: JoystickCommand | None, params: BehaviourParams, n_neurons: int
) -> np.ndarray:
    """The joystick's input: a strong bump at the wished heading (none when released)."""
    if cmd is None:
        return np.zeros(n_neurons)
    return bump(cmd.heading_rad, params.joystick_gain, params.input_sigma_deg, n_neurons)


# ----------------------------------------------------------------------------- switching


@dataclass(frozen=True)
class SwitchParams:
    """Behaviour switching: how long each main behaviour holds before the other takes over.

    Option: an appreciation phase is prolonged (up to ``appreciation_hold_max_s``; default
    equal to ``appreciation_s``, i.e. off) while a liked artwork is pulling. Measured: it
    also prolongs the pull of misrecognised views and lowered the face agreement.

    ``route_s`` was 15 s before issue 13 (with it, of two 6-minute visits of the default
    museum one never left the first room), then 30 s; 40 s since issue 13's fifth pass (with
    far teaching, 30 of 32 visits meet every aim against 28 of 32 with 30 s; docs/visit.md).

    ``appreciation_idle_s``: an appreciation phase in which no liked artwork has pulled for
    this long ends early and the route takes over (the robot moves on when nothing in view
    pleases it; issue 13). At ``appreciation_s`` or more it is off (before issue 13).
    """

    appreciation_s: float = 25.0
    route_s: float = 40.0
    appreciation_hold_max_s: float = 25.0
    appreciation_idle_s: float = 8.0

    def __post_init__(self) -> None:
        if self.appreciation_hold_max_s < self.appreciation_s:
            raise ValueError("appreciation_hold_max_s must be >= appreciation_s")
        if not self.appreciation_idle_s > 0:
            raise ValueError("appreciation_idle_s must be > 0")
        for name in ("appreciation_s", "route_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")


class BehaviourSwitch:
    """Alternately inhibits route following and artwork appreciation (RO-MAN Fig. 5).

    ``weights()`` gives (appreciation, route) gains in {0, 1}: during an appreciation phase
    route following is inhibited, during a route phase appreciation is.
    """

    def __init__(self, params: SwitchParams = SwitchParams()) -> None:
        self.params = params
        self.phase = "appreciation"
        self.elapsed_s = 0.0
        self.idle_s = 0.0

    def step(self, dt_s: float, *, hold: bool = False, seen: bool = True) -> str:
        """Advance the timer; return the current phase (``hold``: a liked artwork is pulling;
        ``seen``: a liked artwork is in the appreciation input now)."""
        self.elapsed_s += dt_s
        p = self.params
        self.idle_s = 0.0 if seen else self.idle_s + dt_s
        if self.phase == "appreciation":
            limit = p.appreciation_hold_max_s if hold else p.appreciation_s
            done = self.elapsed_s >= limit or self.idle_s >= p.appreciation_idle_s
        else:
            done = self.elapsed_s >= p.route_s
        if done:
            self.phase = "route" if self.phase == "appreciation" else "appreciation"
            self.elapsed_s = 0.0
            self.idle_s = 0.0
        return self.phase

    def weights(self) -> tuple[float, float]:
        """(appreciation gain, route gain) for the current phase."""
        return (1.0, 0.0) if self.phase == "appreciation" else (0.0, 1.0)
