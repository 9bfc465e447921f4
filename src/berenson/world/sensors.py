"""Range sensors around the body: 15 infrared, 9 ultrasonic (wide cone) and one laser scanner.

The seeds give the counts and that the sensors are "all around" the frame; the angles,
ranges and noise below are decisions (documented in ``docs/world.md``). Ranges are measured
from each sensor on the body surface; a reading equal to the maximum means nothing in range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.body.robot import Pose, RangeScan
from berenson.world.geometry import SegmentTable, ray_circles_t, ray_segments_t


@dataclass(frozen=True)
class SensorParams:
    """Counts, placement, limits and noise of the range sensors."""

    n_infrared: int = 15  # seeds
    infrared_max_m: float = 0.8
    infrared_sd_rel: float = 0.03  # relative noise
    n_ultrasonic: int = 9  # seeds
    ultrasonic_max_m: float = 3.0
    ultrasonic_cone_rad: float = math.radians(30.0)  # full cone width
    ultrasonic_rays: int = 5  # rays sampling the cone; the nearest echo wins
    ultrasonic_sd_m: float = 0.02
    laser_fov_rad: float = math.radians(240.0)
    laser_beams: int = 121
    laser_max_m: float = 4.0
    laser_sd_m: float = 0.01
    laser_forward_m: float = 0.2  # the scanner sits this far ahead of the body centre
    body_radius_m: float = 0.3

    def __post_init__(self) -> None:
        for name in ("n_infrared", "n_ultrasonic", "ultrasonic_rays", "laser_beams"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise ValueError(f"SensorParams.{name} must be an integer >= 1, got {v!r}")
        for name in ("infrared_max_m", "ultrasonic_max_m", "laser_max_m", "body_radius_m"):
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0:
                raise ValueError(f"SensorParams.{name} must be > 0, got {v!r}")
        for name in ("infrared_sd_rel", "ultrasonic_sd_m", "laser_sd_m", "ultrasonic_cone_rad", "laser_forward_m"):  # fmt: skip
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise ValueError(f"SensorParams.{name} must be >= 0, got {v!r}")
        if not 0 < self.laser_fov_rad <= 2 * math.pi:
            raise ValueError("SensorParams.laser_fov_rad must be in (0, 2 pi]")
        if self.laser_forward_m > self.body_radius_m:
            raise ValueError("SensorParams.laser_forward_m must be within the body radius")

    @property
    def infrared_angles_rad(self) -> np.ndarray:
        """Evenly all around, the first straight ahead."""
        return _wrap(np.arange(self.n_infrared) * 2 * math.pi / self.n_infrared)

    @property
    def ultrasonic_angles_rad(self) -> np.ndarray:
        """Evenly all around, the first straight ahead."""
        return _wrap(np.arange(self.n_ultrasonic) * 2 * math.pi / self.n_ultrasonic)

    @property
    def laser_angles_rad(self) -> np.ndarray:
        """The scanner's beams, centred on the front."""
        if self.laser_beams == 1:
            return np.zeros(1)
        return np.linspace(-self.laser_fov_rad / 2, self.laser_fov_rad / 2, self.laser_beams)

    @property
    def noiseless(self) -> SensorParams:
        """The same sensors without noise (known-answer tests)."""
        from dataclasses import replace

        return replace(self, infrared_sd_rel=0.0, ultrasonic_sd_m=0.0, laser_sd_m=0.0)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2 * math.pi) - math.pi


class RangeSensors:
    """Casts every sensor ray against the solid segments and the people in one numpy pass."""

    def __init__(self, params: SensorParams = SensorParams()) -> None:
        p = self.params = params
        self._ir = p.infrared_angles_rad
        self._us = p.ultrasonic_angles_rad
        self._laser = p.laser_angles_rad
        k = p.ultrasonic_rays
        spread = (
            np.linspace(-p.ultrasonic_cone_rad / 2, p.ultrasonic_cone_rad / 2, k)
            if k > 1
            else np.zeros(1)
        )
        us_dirs = (self._us[:, None] + spread[None, :]).ravel()
        # Mount angle (where on the body) and beam angle (where it points), in the robot frame.
        self._mount = np.concatenate([self._ir, np.repeat(self._us, k)])
        self._beam = np.concatenate([self._ir, us_dirs, self._laser])
        self._n_ir, self._n_us = len(self._ir), len(us_dirs)
        # The readings of one scan, all sensors in a row: infrared, ultrasonic, laser.
        n_ir, n_us, n_la = len(self._ir), len(self._us), len(self._laser)
        self._groups = (slice(0, n_ir), slice(n_ir, n_ir + n_us), slice(n_ir + n_us, None))
        self._r_max = np.concatenate(
            [
                np.full(n_ir, p.infrared_max_m),
                np.full(n_us, p.ultrasonic_max_m),
                np.full(n_la, p.laser_max_m),
            ]
        )
        self._sd_fixed = np.concatenate(
            [np.full(n_us, p.ultrasonic_sd_m), np.full(n_la, p.laser_sd_m)]
        )  # ultrasonic and laser noise do not depend on the range
        self._fixed_noisy = (p.ultrasonic_sd_m > 0, p.laser_sd_m > 0)

    def scan(
        self,
        pose: Pose,
        segments: np.ndarray | SegmentTable,
        circles: np.ndarray | None = None,
        *,
        rng: RngLike = None,
    ) -> RangeScan:
        """Read every sensor at ``pose``; ``circles`` is ``(C, 3)`` ``[x, y, radius]`` (people).

        ``segments`` may be a :class:`~berenson.world.geometry.SegmentTable` (the museum's
        :meth:`~berenson.world.museum.Museum.solid_table`), which spares recomputing edges.
        """
        p = self.params
        th = pose.theta_rad
        c = np.array([pose.x_m, pose.y_m])
        mount = self._mount + th
        m = len(mount)
        origins = np.empty((len(self._beam), 2))
        origins[:m, 0] = c[0] + p.body_radius_m * np.cos(mount)
        origins[:m, 1] = c[1] + p.body_radius_m * np.sin(mount)
        origins[m:] = c + p.laser_forward_m * np.array([math.cos(th), math.sin(th)])
        beam = self._beam + th
        dirs = np.empty((len(beam), 2))
        np.cos(beam, out=dirs[:, 0])
        np.sin(beam, out=dirs[:, 1])
        # Only segments and people within reach can give a reading below the maximum (the
        # sensors sit at most body_radius_m from the centre): the same readings, fewer pairs.
        reach = p.body_radius_m + max(p.infrared_max_m, p.ultrasonic_max_m, p.laser_max_m)
        table = segments if isinstance(segments, SegmentTable) else SegmentTable(segments)
        near = table.segs[table.distance(c[None, :])[0] <= reach] if len(table) else table.segs
        t = ray_segments_t(origins, dirs, near, t_min=0.0)
        if circles is not None and len(circles):
            gap = np.hypot(circles[:, 0] - c[0], circles[:, 1] - c[1]) - circles[:, 2]
            people = circles[gap <= reach]
            if len(people):
                t = np.minimum(t, ray_circles_t(origins, dirs, people[:, :2], people[:, 2]))
        n_ir, n_us = self._n_ir, self._n_us
        ir = t[:n_ir]
        us = t[n_ir : n_ir + n_us].reshape(len(self._us), -1).min(axis=1)
        r = np.concatenate([ir, us, t[n_ir + n_us :]])
        sd = np.concatenate([np.minimum(ir, p.infrared_max_m) * p.infrared_sd_rel, self._sd_fixed])
        r = self._noisy(r, sd, as_generator(rng))
        ir, us, laser = (r[g] for g in self._groups)
        return RangeScan(
            infrared_m=ir, infrared_angles_rad=self._ir.copy(), infrared_max_m=p.infrared_max_m,
            ultrasonic_m=us, ultrasonic_angles_rad=self._us.copy(), ultrasonic_max_m=p.ultrasonic_max_m,
            laser_m=laser, laser_angles_rad=self._laser.copy(), laser_max_m=p.laser_max_m,
        )  # fmt: skip

    def _noisy(self, r: np.ndarray, sd: np.ndarray, g: np.random.Generator) -> np.ndarray:
        """Noise and clipping of every reading ``r`` (one row: infrared, ultrasonic, laser).

        A reading at or beyond its maximum is the maximum, without noise. Each sensor kind
        with any ``sd > 0`` draws one standard normal per reading, in the order infrared,
        ultrasonic, laser (the draws of a row are those of one draw per kind, in turn).
        """
        r_max = self._r_max
        seen = r < r_max
        on = (bool((sd[self._groups[0]] > 0).any()), *self._fixed_noisy)
        noisy = [grp for grp, o in zip(self._groups, on, strict=True) if o]
        if len(noisy) == len(self._groups):
            r = r + np.where(seen, sd, 0.0) * g.standard_normal(len(r))
        elif noisy:
            r = r.copy()
            for grp in noisy:
                k = len(r[grp])
                r[grp] = r[grp] + np.where(seen[grp], sd[grp], 0.0) * g.standard_normal(k)
        return np.minimum(r_max, np.maximum(0.0, np.where(seen, r, r_max)))  # clip to [0, max]
