"""The motor loop (10 Hz): behaviours -> heading field -> rotation and linear speeds.

Also the habituation extension the seeds name as future work: stop in front of a liked
artwork for a while, then look away from it for a refractory time (switchable).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field as dc_field

import numpy as np

from berenson._rng import RngLike, child_generators
from berenson.body.robot import RangeScan
from berenson.motor.behaviours import (
    Appreciation,
    BehaviourParams,
    BehaviourSwitch,
    Exploration,
    JoystickCommand,
    RouteFollower,
    SwitchParams,
    bump,
    camera_angle_rad,
    joystick_input,
    nothing_seen,
    obstacle_input,
    scan_readings,
)
from berenson.motor.readout import (
    ReadoutParams,
    guard_speed,
    laser_from_centre,
    rotation_speed,
    sensor_linear_speed,
)
from berenson.neural import field as nf


@dataclass(frozen=True)
class HabituationParams:
    """Stop in front of a liked artwork (the seeds' future work; the visit switches it on by
    default, ``VisitParams.habituation``).

    Attributes
    ----------
    enabled : switch the behaviour on.
    stop_s : how long the robot stands still in front of the artwork.
    refractory_s : afterwards appreciation stays inhibited this long (the robot moves on).
    attraction : minimum appreciation pull that counts as "a liked artwork in front".
    front_range_m : the laser straight ahead must read less than this (close to it).
    aligned_deg : the liked direction must be within this angle of the heading.
    memory_s : after a stop, the spot stopped at stays habituated this long: a liked view
        whose direction passes within ``memory_radius_m`` of it counts with ``memory_gain``
        times its vision strength (before the appreciation cap), so appreciation does not draw the robot back to the same artwork
        phase after phase (issue 13; 0 = off, the seeds' future work as first built).
    memory_gain : the strength left to a view of a habituated artwork, in [0, 1].
    memory_radius_m : how close to a habituated spot a liked direction must pass.
    release_attraction : a stop ends early when the pull of what is in front falls below
        this (the view the robot stopped at is no longer recognised as liked: there is no
        reason left to stand there; issue 13's fifth pass); 0 = every stop lasts ``stop_s``
        (before).
    liked_share_min : a stop starts, and goes on, only while the liked share (a leaky average,
        time constant ``liked_share_tau_s``, of the vision answers that were "positive") is
        at least this. The pull can stay up on a few liked answers among many disliked
        ones; then the robot stood sad-faced in front of what it "liked" (issue 13's sixth
        pass: over seeds 32-95, 47 of 64 visits meet every aim with 0.5 against 44 of 64
        with 0, docs/visit.md). 0 = off (before).
    """

    enabled: bool = False
    stop_s: float = 8.0
    refractory_s: float = 20.0
    attraction: float = 0.4
    front_range_m: float = 1.2
    aligned_deg: float = 15.0
    memory_s: float = 90.0
    memory_gain: float = 0.2
    memory_radius_m: float = 1.0
    release_attraction: float = 0.2
    liked_share_min: float = 0.5
    liked_share_tau_s: float = 1.0

    def __post_init__(self) -> None:
        for name in ("stop_s", "refractory_s", "front_range_m", "aligned_deg", "memory_radius_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if not 0 <= self.attraction <= 1:
            raise ValueError("attraction must be in [0, 1]")
        if not self.memory_s >= 0:
            raise ValueError("memory_s must be >= 0")
        if not 0 <= self.memory_gain <= 1:
            raise ValueError("memory_gain must be in [0, 1]")
        if not 0 <= self.liked_share_min <= 1:
            raise ValueError("liked_share_min must be in [0, 1]")
        if not self.liked_share_tau_s > 0:
            raise ValueError("liked_share_tau_s must be > 0")
        if not 0 <= self.release_attraction <= self.attraction:
            raise ValueError("release_attraction must be in [0, attraction]")


@dataclass(frozen=True)
class MotorParams:
    """Everything the motor loop needs; ``dt_s`` = 0.1 s is the seeds' 10 Hz motor rate.

    ``unblock_s``: the robot has stood still this long (something touching it ahead, often a
    visitor at its shoulder who waits for it to go first, while the field's target stays
    straight ahead) -> for ``unblock_hold_s`` an input of ``unblock_gain`` pulls the field to
    the nearest turn of the heading (in 10 degree steps) after which the robot could go
    ``unblock_free_m`` straight on without touching what it sees (none: the turn with the
    longest free run), so it turns clear (issue 13's fifth pass; 0 = off, as before).
    Not during a habituation stop or under the joystick.

    ``explore_in_route_phase``: random exploration also during the route phase (before issue
    13 it was; then its bump competed with the route's and the field's hysteresis often kept
    the robot on the random heading, so it never left the first room). By default the route
    phase follows the route alone, and exploration is the appreciation phase's default.
    """

    field: nf.FieldParams = dc_field(default_factory=nf.FieldParams)
    readout: ReadoutParams = dc_field(default_factory=ReadoutParams)
    behaviours: BehaviourParams = dc_field(default_factory=BehaviourParams)
    switching: SwitchParams = dc_field(default_factory=SwitchParams)
    habituation: HabituationParams = dc_field(default_factory=HabituationParams)
    dt_s: float = 0.1
    use_exploration: bool = True
    use_route: bool = True
    explore_off_attraction: float = 0.8
    explore_in_route_phase: bool = False
    unblock_s: float = 2.0
    unblock_hold_s: float = 3.0
    unblock_gain: float = 1.5
    unblock_free_m: float = 1.0

    def __post_init__(self) -> None:
        if not self.dt_s > 0:
            raise ValueError("dt_s must be > 0")
        if not self.unblock_s >= 0:
            raise ValueError("unblock_s must be >= 0")
        for name in ("unblock_hold_s", "unblock_gain", "unblock_free_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if not self.explore_off_attraction > 0:
            raise ValueError("explore_off_attraction must be > 0")


@dataclass
class MotorOutput:
    """One motor tick: the speeds sent and what produced them (for the report)."""

    linear_m_s: float
    angular_rad_s: float
    phase: str
    habituating: bool
    activity: np.ndarray


class MotorController:
    """Behaviours merged in the Amari field; read-outs give the base speeds."""

    def __init__(
        self,
        params: MotorParams = MotorParams(),
        *,
        route: np.ndarray | None = None,
        rng: RngLike = None,
    ) -> None:
        self.params = params
        n = params.field.n_neurons
        self.n = n
        (explore_rng,) = child_generators(rng, 1)
        self.field = nf.new_state(params.field)
        self.appreciation = Appreciation(params.behaviours, n)
        self.route = RouteFollower(
            np.zeros((0, 2)) if route is None else route, params.behaviours, n
        )
        self.exploration = Exploration(params.behaviours, n, explore_rng)
        self.switch = BehaviourSwitch(params.switching)
        self._stop_left_s = 0.0
        self.liked_share = 0.0  # leaky share of recent vision answers that were "positive"
        self._refractory_left_s = 0.0
        self.stops = 0
        self.releases = 0  # stops ended early (release_attraction)
        self.unblocks = 0  # times the robot turned clear of something touching it ahead
        self._still_s = 0.0
        self._unblock: tuple[float, float] | None = None  # (world heading, seconds left)
        self._xy_m: tuple[float, float] | None = None
        # habituated spots: [x_m, y_m, seconds left]
        self.habituated: list[list[float]] = []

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
        """Feed one vision answer (winner column, value, strength) to appreciation
        (``other_px``: the best other object in view after a negative winner).
        A liked view pointing at a habituated spot counts ``memory_gain`` times its strength."""
        k = 1.0 - math.exp(-dt_s / self.params.habituation.liked_share_tau_s)
        self.liked_share += k * (float(label == "positive") - self.liked_share)
        if label == "positive" and self.habituated and self._xy_m is not None:
            target = heading_rad + camera_angle_rad(x_px)
            if self._points_at_habituated(target):
                strength *= self.params.habituation.memory_gain
        self.appreciation.observe(heading_rad, x_px, label, strength, dt_s, other_px=other_px)

    def step(
        self,
        *,
        heading_rad: float,
        x_m: float,
        y_m: float,
        scan: RangeScan,
        joystick: JoystickCommand | None = None,
    ) -> MotorOutput:
        """One 10 Hz tick from the compass, odometry position and range scan."""
        p = self.params
        dt = p.dt_s
        self._xy_m = (x_m, y_m)
        for spot in self.habituated:
            spot[2] -= dt
        self.habituated = [spot for spot in self.habituated if spot[2] > 0]
        phase = self.switch.step(
            dt,
            hold=self.appreciation.attraction > 0.5 * p.explore_off_attraction,
            seen=self.appreciation.attraction > 0.1,
        )
        w_app, w_route = self.switch.weights()
        hab = p.habituation
        if self._refractory_left_s > 0:
            self._refractory_left_s -= dt
            w_app, w_route = 0.0, 1.0
        angles, ranges, act = scan_readings(scan, p.behaviours)
        inputs = obstacle_input(heading_rad, angles, act, p.behaviours, self.n)
        if joystick is not None:
            inputs += joystick_input(joystick, p.behaviours, self.n)
        else:
            inputs += w_app * self.appreciation.input()
            if p.use_route and w_route > 0:
                # a stop in front of an artwork is no stall
                stalls = dt if self._stop_left_s <= 0 else 0.0
                inputs += w_route * self.route.input(x_m, y_m, dt_s=stalls)
            else:
                self.route.reset_progress()
            if p.use_exploration and (w_route == 0 or p.explore_in_route_phase or not p.use_route):
                self._steer_exploration(heading_rad)
                explore = self.exploration.input(
                    heading_rad, dt, angles_rel_rad=angles, activity=act
                )
                # Exploration is the default behaviour: a liked artwork in sight switches it off,
                # so the field's hysteresis does not keep the robot on a random heading.
                # The gate closes from half to all of explore_off_attraction, above the field's
                # threshold, so there is no dead zone where neither behaviour makes a peak.
                pull = w_app * self.appreciation.attraction / p.explore_off_attraction
                gate = 1.0 - min(1.0, max(0.0, 2.0 * pull - 1.0))
                inputs += gate * explore
            elif p.use_exploration:
                # resume from the heading the route left the robot on, not an old random one
                self.exploration.heading_rad = None
        if self._unblock is not None:
            inputs += bump(self._unblock[0], p.unblock_gain, p.behaviours.input_sigma_deg, self.n)
        nf.step(self.field, inputs, dt, p.field)
        activity = nf.output(self.field.u, p.field)
        w = rotation_speed(activity, heading_rad, p.readout)
        v = sensor_linear_speed(angles, act, self.n, p.readout)  # eq. 17
        n_laser = len(scan.laser_m)
        la, lr = laser_from_centre(angles[-n_laser:], ranges[-n_laser:], p.readout)
        g_angles = np.concatenate([angles[:-n_laser], la]) if n_laser else angles
        g_ranges = np.concatenate([ranges[:-n_laser], lr]) if n_laser else ranges
        v = min(v, guard_speed(g_angles, g_ranges, p.readout))
        if joystick is not None:
            v *= joystick.speed
        habituating = False
        if hab.enabled and joystick is None:
            if self._stop_left_s > 0:
                self._stop_left_s -= dt
                if (
                    self.appreciation.attraction < hab.release_attraction
                    or self.liked_share < hab.liked_share_min
                ):
                    self._stop_left_s = 0.0
                    self.releases += 1
                habituating = True
                if self._stop_left_s <= 0:
                    self._refractory_left_s = hab.refractory_s
            elif self._refractory_left_s <= 0 and self._liked_in_front(heading_rad, scan):
                self._stop_left_s = hab.stop_s
                self.stops += 1
                if hab.memory_s > 0:
                    d = self._front_range_m(scan)
                    self.habituated.append([
                        x_m + d * math.cos(heading_rad), y_m + d * math.sin(heading_rad),
                        hab.memory_s,
                    ])  # fmt: skip
                habituating = True
            if habituating:
                v, w = 0.0, 0.0
        self._watch_still(
            v, habituating or joystick is not None, heading_rad, scan, g_angles, g_ranges
        )
        return MotorOutput(v, w, phase, habituating, activity)

    def _watch_still(
        self,
        v: float,
        exempt: bool,
        heading_rad: float,
        scan: RangeScan,
        angles: np.ndarray,
        ranges: np.ndarray,
    ) -> None:
        """The unblock rule's clock (see :class:`MotorParams`); ``angles``, ``ranges``: the
        readings as the guard sees them, from the body centre."""
        p = self.params
        dt = p.dt_s
        if self._unblock is not None:
            left = self._unblock[1] - dt
            self._unblock = (self._unblock[0], left) if left > 0 and not exempt else None
        if p.unblock_s <= 0 or exempt or v > 0.02:
            self._still_s = 0.0
            return
        self._still_s += dt
        if self._still_s < p.unblock_s or self._unblock is not None:
            return
        turn = self._clear_turn(angles, np.where(nothing_seen(scan), np.inf, ranges))
        if turn is not None:
            self._unblock = (float(nf.wrap_rad(heading_rad + turn)), p.unblock_hold_s)
            self.unblocks += 1
        self._still_s = 0.0

    def _clear_turn(self, angles: np.ndarray, ranges: np.ndarray) -> float | None:
        """The turn nearest the heading (10 degree steps) after which going straight on is
        free for ``unblock_free_m``; else the one with the longest free run (None: none)."""
        p = self.params
        turns = np.radians(np.arange(-180, 180, 10.0))
        turns = turns[np.argsort(np.abs(turns), kind="stable")][1:]
        g = p.readout.guard_time_s
        runs = np.array([guard_speed(angles - turn, ranges, p.readout) * g for turn in turns])
        ok = np.nonzero(runs >= p.unblock_free_m)[0]
        k = int(ok[0]) if len(ok) else int(np.argmax(runs))
        return float(turns[k]) if runs[k] > 0 else None

    def _steer_exploration(self, heading_rad: float) -> None:
        """Turn the wandering heading away from a disliked artwork it points at."""
        tr = self.appreciation.trace
        if tr.min() > -0.2 or self.exploration.heading_rad is None:
            return
        bad = float(nf.angles_rad(self.n)[int(np.argmin(tr))])
        off = float(nf.circular_distance_rad(self.exploration.heading_rad, bad))
        if abs(off) < math.radians(60):
            side = 1.0 if off >= 0 else -1.0
            self.exploration.heading_rad = float(nf.wrap_rad(bad + side * math.radians(100)))

    def _liked_in_front(self, heading_rad: float, scan: RangeScan) -> bool:
        hab = self.params.habituation
        if self.switch.weights()[0] == 0:
            return False
        tr = self.appreciation.trace
        if tr.max() < hab.attraction or self.liked_share < hab.liked_share_min:
            return False
        target = float(nf.angles_rad(self.n)[int(np.argmax(tr))])
        if abs(float(nf.circular_distance_rad(target, heading_rad))) > math.radians(
            hab.aligned_deg
        ):
            return False
        return self._front_range_m(scan) < hab.front_range_m

    @staticmethod
    def _front_range_m(scan: RangeScan) -> float:
        """The laser's shortest reading within 10 degrees of straight ahead (inf if none)."""
        la = np.asarray(scan.laser_angles_rad)
        lr = np.asarray(scan.laser_m)
        front = np.abs(la) <= math.radians(10.0)
        return float(lr[front].min()) if front.any() else math.inf

    def _points_at_habituated(self, direction_rad: float) -> bool:
        """Whether the ray from the robot along ``direction_rad`` passes a habituated spot."""
        if self._xy_m is None:
            return False
        x, y = self._xy_m
        ux, uy = math.cos(direction_rad), math.sin(direction_rad)
        radius = self.params.habituation.memory_radius_m
        for sx, sy, _ in self.habituated:
            dx, dy = sx - x, sy - y
            along = dx * ux + dy * uy
            if along > -radius and abs(dx * uy - dy * ux) < radius:
                return True
        return False
