"""The simulated Berenson: a body in a museum, implementing :class:`RobotInterface`.

``step(dt_s)`` advances the visitors, then the base along the held command in small
sub-steps; a sub-step that would bring the body within its radius of a wall, obstacle,
pedestal or person is refused (the body never passes through anything) and counted in
``collisions``. Everything random comes from child generators of the one ``rng``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from berenson._rng import RngLike, child_generators
from berenson.body.base import BaseParams, DifferentialDrive
from berenson.body.robot import Pose, RangeScan, RobotInterface
from berenson.errors import BerensonError
from berenson.world.camera import CameraParams, Frame, VisibleArtwork, get_camera
from berenson.world.museum import Museum
from berenson.world.sensors import RangeSensors, SensorParams
from berenson.world.visitors import Crowd, Visitor, VisitorParams


@dataclass(frozen=True)
class SimParams:
    """Everything about the simulated body and its world."""

    base: BaseParams = field(default_factory=BaseParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    camera: CameraParams = field(default_factory=CameraParams)
    visitors: VisitorParams = field(default_factory=VisitorParams)
    max_substep_m: float = 0.05

    def __post_init__(self) -> None:
        if not math.isfinite(self.max_substep_m) or self.max_substep_m <= 0:
            raise ValueError(f"SimParams.max_substep_m must be > 0, got {self.max_substep_m!r}")
        if self.max_substep_m >= self.base.body_radius_m:
            raise ValueError("SimParams.max_substep_m must be smaller than base.body_radius_m")
        if self.sensors.body_radius_m != self.base.body_radius_m:
            raise ValueError("SimParams.sensors.body_radius_m must equal base.body_radius_m")

    @property
    def noiseless(self) -> SimParams:
        """Perfect sensors, odometry and camera (known-answer tests)."""
        from dataclasses import replace

        return replace(
            self,
            base=self.base.noiseless,
            sensors=self.sensors.noiseless,
            camera=self.camera.noiseless,
        )


class SimRobot(RobotInterface):
    """Berenson in a simulated museum (a :class:`~berenson.body.robot.RobotInterface`)."""

    def __init__(
        self,
        museum: Museum,
        start: Pose | None = None,
        rng: RngLike = None,
        *,
        params: SimParams = SimParams(),
        visitors: Sequence[Visitor] | None = None,
    ) -> None:
        start = museum.start if start is None else start
        if not isinstance(start, Pose):
            raise BerensonError(f"start must be a Pose, got {type(start).__name__}")
        museum.check_pose(start, radius_m=params.base.body_radius_m, what="start pose")
        self.museum = museum
        self.params = params
        g_base, g_sens, g_cam, g_vis = child_generators(rng, 4)
        self._base = DifferentialDrive(params.base, start=start, rng=g_base)
        self._sensors = RangeSensors(params.sensors)
        self._sens_rng, self._cam_rng = g_sens, g_cam
        self._camera = get_camera(museum, params.camera)
        me = np.array([start.x_m, start.y_m, params.base.body_radius_m])
        self.visitors = Crowd(museum, visitors, params=params.visitors, avoid=me, rng=g_vis)
        self._pose = start
        self._time_s = 0.0
        self.collisions = 0
        self.expressions: list[tuple[float, str]] = []
        self.servo_log: list[tuple[float, dict[int, int]]] = []
        self._traj: list[tuple[float, float, float]] = [(start.x_m, start.y_m, start.theta_rad)]

    # -- RobotInterface ------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        """Simulated time since the start."""
        return self._time_s

    @property
    def pose(self) -> Pose:
        """The true pose (the robot itself only knows odometry and compass)."""
        return self._pose

    @property
    def trajectory(self) -> np.ndarray:
        """True poses ``(T, 3)`` ``[x_m, y_m, theta_rad]``, one per step plus the start."""
        return np.array(self._traj, dtype=np.float64)

    def read_camera(self) -> np.ndarray:
        """The right-eye image (240, 320) uint8, with the visitors in it."""
        return self._camera.render(self._pose, people=self.visitors.circles(), rng=self._cam_rng)

    def read_camera_frame(self) -> Frame:
        """The camera image together with its ground truth (one render)."""
        return self._camera.frame(self._pose, people=self.visitors.circles(), rng=self._cam_rng)

    def read_ranges(self) -> RangeScan:
        """Infrared, ultrasonic and laser ranges (walls, obstacles, pedestals and people)."""
        return self._sensors.scan(
            self._pose, self.museum.solid_table(), self.visitors.circles(), rng=self._sens_rng
        )

    def read_compass(self) -> float:
        """Noisy magnetic heading."""
        return self._base.compass(self._pose.theta_rad)

    def read_odometry(self) -> Pose:
        """Noisy integrated odometry."""
        return self._base.odometry

    def command(self, linear_m_s: float, angular_rad_s: float) -> None:
        """Set the held base speeds (clipped to the Robulab limits)."""
        self._base.command(linear_m_s, angular_rad_s)

    def set_expression(self, expression: str, servo_us: Mapping[int, int] | None = None) -> None:
        """Record the facial expression (and the raw servo pulses, if given)."""
        if not isinstance(expression, str) or not expression:
            raise ValueError(f"expression must be a non-empty string, got {expression!r}")
        self.expressions.append((self._time_s, expression))
        if servo_us is not None:
            self.servo_log.append((self._time_s, {int(k): int(v) for k, v in servo_us.items()}))

    # -- simulation ------------------------------------------------------------------------------

    def step(self, dt_s: float = 0.1) -> None:
        """Advance visitors, base and clock by ``dt_s`` (one 10 Hz command period by default)."""
        if not math.isfinite(dt_s) or dt_s <= 0:
            raise ValueError(f"dt_s must be > 0, got {dt_s!r}")
        r = self.params.base.body_radius_m
        me = np.array([self._pose.x_m, self._pose.y_m, r])
        self.visitors.step(dt_s, me)
        base = self._base
        travel = abs(base.linear_m_s) * dt_s
        n_sub = max(1, int(math.ceil(travel / self.params.max_substep_m)))
        sub = dt_s / n_sub
        people = self.visitors.circles()
        blocked = False
        before = self._pose
        pose = before
        for _ in range(n_sub):
            nxt = base.propose(pose, sub)
            if blocked or not self._free(nxt, people):
                blocked = True
                nxt = Pose(pose.x_m, pose.y_m, nxt.theta_rad)  # turning on the spot is always free
            pose = nxt
        if blocked:
            self.collisions += 1
        base.record_motion(before, pose)
        self._pose = pose
        self._time_s += dt_s
        self._traj.append((pose.x_m, pose.y_m, pose.theta_rad))

    def _free(self, pose: Pose, people: np.ndarray) -> bool:
        r = self.params.base.body_radius_m
        pt = np.array([[pose.x_m, pose.y_m]])
        # Sub-steps are shorter than the radius: staying clear of every solid segment (the
        # outline included) is enough to never pass through one.
        if float(self.museum.solid_table().distance(pt).min(initial=np.inf)) < r:
            return False
        if len(people):
            d = np.hypot(people[:, 0] - pose.x_m, people[:, 1] - pose.y_m) - people[:, 2]
            if float(d.min()) < r:
                return False
        return True

    def ground_truth(self) -> list[VisibleArtwork]:
        """The artworks visible in the camera now: id, centre (px), size (px), distance, share."""
        cam = get_camera(self.museum, self.params.camera.noiseless)
        return cam.frame(self._pose, people=self.visitors.circles()).truth

    def teaching_signal(self, *, min_fraction: float = 0.01) -> tuple[str, str, str] | None:
        """The judgement the nearest visitor gives of the artwork the robot faces.

        Returns ``(artwork_id, visitor_id, "positive" | "negative")``, or None when no artwork
        covers at least ``min_fraction`` of the view or no visitor is present. The faced
        artwork is the visible one nearest the image centre.
        """
        truth = [t for t in self.ground_truth() if t.fraction_of_view >= min_fraction]
        if not truth or len(self.visitors) == 0:
            return None
        w = self.params.camera.width_px
        faced = min(truth, key=lambda t: abs(t.centre_px[0] - w / 2))
        d = np.hypot(*(self.visitors.positions - np.array([self._pose.x_m, self._pose.y_m])).T)
        v = self.visitors[int(np.argmin(d))]
        return faced.artwork_id, v.id, v.judge(faced.artwork_id)
