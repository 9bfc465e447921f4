"""The Robulab 10 differential-drive base: speed limits, motion, odometry and compass noise.

Commands arrive at 10 Hz (the platform's limit, seeds) and are held between commands. The
base integrates the commanded (clipped) speeds exactly along an arc; whether the body may
move there is the world's business (:mod:`berenson.world.sim`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from berenson._rng import RngLike, as_generator
from berenson.body.robot import Pose, wrap_angle


@dataclass(frozen=True)
class BaseParams:
    """Robulab 10 base and its proprioceptive sensors (defaults from the seeds where given)."""

    max_linear_m_s: float = 0.3  # seeds: a visitor's walking speed
    max_angular_rad_s: float = 1.0
    wheel_base_m: float = 0.4
    body_radius_m: float = 0.3
    height_m: float = 1.8  # seeds
    command_rate_hz: float = 10.0  # seeds
    odometry_linear_sd: float = 0.02  # relative error per metre travelled
    odometry_angular_sd: float = 0.02  # relative error per radian turned
    compass_sd_rad: float = math.radians(2.0)
    compass_bias_rad: float = 0.0

    def __post_init__(self) -> None:
        for name in ("max_linear_m_s", "max_angular_rad_s", "wheel_base_m", "body_radius_m", "height_m", "command_rate_hz"):  # fmt: skip
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0:
                raise ValueError(f"BaseParams.{name} must be > 0, got {v!r}")
        for name in ("odometry_linear_sd", "odometry_angular_sd", "compass_sd_rad"):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise ValueError(f"BaseParams.{name} must be >= 0, got {v!r}")
        if not math.isfinite(self.compass_bias_rad):
            raise ValueError("BaseParams.compass_bias_rad must be finite")

    @property
    def noiseless(self) -> BaseParams:
        """The same base with perfect odometry and compass (for known-answer tests)."""
        from dataclasses import replace

        return replace(self, odometry_linear_sd=0.0, odometry_angular_sd=0.0, compass_sd_rad=0.0)


def arc_step(pose: Pose, linear_m_s: float, angular_rad_s: float, dt_s: float) -> Pose:
    """Exact unicycle motion for ``dt_s`` at constant speeds."""
    dth = angular_rad_s * dt_s
    if abs(dth) < 1e-9:
        dx = linear_m_s * dt_s * math.cos(pose.theta_rad + dth / 2)
        dy = linear_m_s * dt_s * math.sin(pose.theta_rad + dth / 2)
    else:
        r = linear_m_s / angular_rad_s
        dx = r * (math.sin(pose.theta_rad + dth) - math.sin(pose.theta_rad))
        dy = -r * (math.cos(pose.theta_rad + dth) - math.cos(pose.theta_rad))
    return Pose(pose.x_m + dx, pose.y_m + dy, wrap_angle(pose.theta_rad + dth))


def _clamp(x: float, limit: float) -> float:
    """``x`` clipped to ``[-limit, limit]``, NaN read as 0 (``limit`` finite and > 0).

    The same float as ``float(np.clip(np.nan_to_num(x), -limit, limit))``, on plain floats.
    """
    x = float(x)
    if math.isnan(x):
        return 0.0
    return float(min(max(x, -limit), limit))


class DifferentialDrive:
    """Command clipping, motion proposals, noisy odometry and compass for one base."""

    def __init__(
        self, params: BaseParams = BaseParams(), *, start: Pose, rng: RngLike = None
    ) -> None:
        self.params = params
        self._rng = as_generator(rng)
        self.linear_m_s = 0.0
        self.angular_rad_s = 0.0
        self.odometry = Pose(start.x_m, start.y_m, start.theta_rad)

    def command(self, linear_m_s: float, angular_rad_s: float) -> tuple[float, float]:
        """Clip to the speed limits (and to the wheels' limit), hold; return what was kept."""
        p = self.params
        v = _clamp(linear_m_s, p.max_linear_m_s)
        w = _clamp(angular_rad_s, p.max_angular_rad_s)
        # Each wheel is limited to the top speed: scale both down together if one exceeds it.
        wheel = abs(v) + abs(w) * p.wheel_base_m / 2
        if wheel > p.max_linear_m_s:
            scale = p.max_linear_m_s / wheel
            v, w = v * scale, w * scale
        self.linear_m_s, self.angular_rad_s = v, w
        return v, w

    def propose(self, pose: Pose, dt_s: float) -> Pose:
        """Where the held command takes the body from ``pose`` in ``dt_s``."""
        return arc_step(pose, self.linear_m_s, self.angular_rad_s, dt_s)

    def record_motion(self, before: Pose, after: Pose) -> None:
        """Integrate the motion the wheels really made into the noisy odometry."""
        p = self.params
        dx, dy = after.x_m - before.x_m, after.y_m - before.y_m
        dist = math.hypot(dx, dy)
        dth = wrap_angle(after.theta_rad - before.theta_rad)
        if p.odometry_linear_sd > 0 or p.odometry_angular_sd > 0:
            n = self._rng.standard_normal(2)
            dist *= 1.0 + p.odometry_linear_sd * n[0]
            dth *= 1.0 + p.odometry_angular_sd * n[1]
        # Motion direction in the robot frame (forward or backward), applied in the odometry frame.
        heading = math.atan2(dy, dx) - before.theta_rad if dist > 0 else 0.0
        o = self.odometry
        th = o.theta_rad + heading
        self.odometry = Pose(
            o.x_m + dist * math.cos(th), o.y_m + dist * math.sin(th), wrap_angle(o.theta_rad + dth)
        )

    def compass(self, true_heading_rad: float) -> float:
        """A noisy magnetic compass reading of ``true_heading_rad``."""
        p = self.params
        noise = (
            p.compass_sd_rad * float(self._rng.standard_normal()) if p.compass_sd_rad > 0 else 0.0
        )
        return wrap_angle(true_heading_rad + p.compass_bias_rad + noise)
