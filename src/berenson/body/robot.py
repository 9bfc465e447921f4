"""The robot interface: what the brain and motor control read and command.

The simulated robot (:class:`berenson.world.sim.SimRobot`) implements it; a driver for the
real Robulab 10 + expressive head would implement the same methods.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

EXPRESSIONS = ("joy", "sadness", "neutral", "surprise")


_NUMBER = (int, float, np.floating, np.integer)  # what a pose coordinate may be given as


@dataclass(frozen=True)
class Pose:
    """A pose in the world frame: metres, and heading with 0 = +x, counter-clockwise positive."""

    x_m: float
    y_m: float
    theta_rad: float

    def __post_init__(self) -> None:
        for name in ("x_m", "y_m", "theta_rad"):
            val = getattr(self, name)
            if not isinstance(val, _NUMBER) or not math.isfinite(float(val)):
                raise ValueError(f"Pose.{name} must be a finite number, got {val!r}")
            object.__setattr__(self, name, float(val))

    def as_array(self) -> np.ndarray:
        """``[x_m, y_m, theta_rad]`` as float64."""
        return np.array([self.x_m, self.y_m, self.theta_rad], dtype=np.float64)


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle into [-pi, pi)."""
    return (float(angle_rad) + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class RangeScan:
    """One reading of every range sensor.

    Angles are relative to the robot front, counter-clockwise positive (left); ranges are
    metres from the sensor on the body surface to the nearest obstacle, clipped to each
    sensor's ``*_max_m`` (a reading equal to the maximum means "nothing seen").
    """

    infrared_m: np.ndarray
    infrared_angles_rad: np.ndarray
    infrared_max_m: float
    ultrasonic_m: np.ndarray
    ultrasonic_angles_rad: np.ndarray
    ultrasonic_max_m: float
    laser_m: np.ndarray
    laser_angles_rad: np.ndarray
    laser_max_m: float

    def __post_init__(self) -> None:
        for kind in ("infrared", "ultrasonic", "laser"):
            r = getattr(self, f"{kind}_m")
            a = getattr(self, f"{kind}_angles_rad")
            if _shape(r) != _shape(a):
                raise ValueError(f"RangeScan.{kind}_m and {kind}_angles_rad differ in shape")

    def activity(self) -> tuple[np.ndarray, np.ndarray]:
        """All sensors as (angles_rad, activity in [0, 1]): 1 = touching, 0 = nothing in range.

        The motor field adds these as repulsion at their angles (MODEL section 5).
        """
        angles = np.concatenate(
            [self.infrared_angles_rad, self.ultrasonic_angles_rad, self.laser_angles_rad]
        )
        act = np.concatenate(
            [
                1.0 - self.infrared_m / self.infrared_max_m,
                1.0 - self.ultrasonic_m / self.ultrasonic_max_m,
                1.0 - self.laser_m / self.laser_max_m,
            ]
        )
        return angles, np.clip(act, 0.0, 1.0)


def _shape(x: object) -> tuple[int, ...]:
    return x.shape if isinstance(x, np.ndarray) else np.shape(x)


@runtime_checkable
class RobotInterface(Protocol):
    """What a Berenson body offers: sensors, base commands and the face."""

    def read_camera(self) -> np.ndarray:
        """The right-eye camera: (240, 320) uint8 grayscale."""
        ...

    def read_ranges(self) -> RangeScan:
        """The 15 infrared, 9 ultrasonic and laser ranges."""
        ...

    def read_compass(self) -> float:
        """Magnetic heading in radians (noisy), same frame as ``Pose.theta_rad``."""
        ...

    def read_odometry(self) -> Pose:
        """Noisy integrated odometry."""
        ...

    def command(self, linear_m_s: float, angular_rad_s: float) -> None:
        """Set the base speeds (clipped to the base limits), held until the next command."""
        ...

    def set_expression(self, expression: str, servo_us: Mapping[int, int] | None = None) -> None:
        """Show a facial expression (and optionally raw servo pulses, channel -> us)."""
        ...

    @property
    def time_s(self) -> float:
        """Robot clock in seconds."""
        ...
