"""Motor read-outs of the heading field: rotation speed and linear speed (seeds eq. 17).

The field lives in world headings (compass frame, CCW positive). The rotation speed is the
spatial derivative of the field's activity at the robot's own heading: a peak on the left
(counter-clockwise) gives a positive derivative there and turns the robot left, toward it.
The activity is first smoothed so that a peak further away than its own width still turns
the robot (the seeds do not give the peak width). Default: the widest smoothing, a cosine
kernel, whose derivative at heading t is ``sum_x a(x) sin(x - t)``, divided by the total
activity so the turn rate does not depend on how wide the peak is (``gain * sin(offset)``
for a narrow peak). ``readout_sigma_deg > 0`` uses a Gaussian of that width instead, and
``readout = "raw"`` the plain central difference.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from berenson.neural.field import angles_rad, circular_distance_rad, index_of


@dataclass(frozen=True)
class ReadoutParams:
    """Gains and limits of the two read-outs.

    Attributes
    ----------
    rotation_gain : angular speed (rad/s) per unit of (normalised) activity slope per radian.
    readout : "cosine" (normalised cosine smoothing), "gaussian" (``readout_sigma_deg``) or "raw".
    readout_sigma_deg : width of the Gaussian smoothing when ``readout = "gaussian"``.
    max_angular_rad_s : clip of the rotation speed (Robulab base limit).
    max_linear_m_s : Vmax of eq. 17 (seeds: 0.3 m/s, a visitor's walking speed).
    front_sigma_deg : width of C(x), the Gaussian centred on the front in eq. 17.
    guard_time_s : safety guard (not in the seeds; 0 = off): the linear speed is also capped
        so that no obstacle seen ahead of the side line is reached within this time (eq. 17
        alone lets the round body scrape obstacles beside it).
    guard_stop_m : the guard keeps this clearance from any obstacle.
    guard_laser_forward_m, guard_body_radius_m : where the laser sits ahead of the body centre
        and the body's radius (``SensorParams``' defaults). The guard sees each laser reading
        from the body centre, as the infrared and ultrasonic ones are: a thin wall end beside
        the front (a doorway jamb, the hall partition's end) that the laser sees at 90-100
        degrees from its own position is 55-60 degrees from the centre, ahead of the side
        line, and stops the robot instead of pinning it (issue 13). 0 forward = the laser's
        own angles and ranges (before issue 13).
    """

    rotation_gain: float = 1.5
    readout: str = "cosine"
    readout_sigma_deg: float = 60.0
    max_angular_rad_s: float = 1.0
    max_linear_m_s: float = 0.3
    front_sigma_deg: float = 45.0
    guard_time_s: float = 1.0
    guard_stop_m: float = 0.05
    guard_laser_forward_m: float = 0.2
    guard_body_radius_m: float = 0.3

    def __post_init__(self) -> None:
        for name in ("rotation_gain", "max_angular_rad_s", "max_linear_m_s", "front_sigma_deg"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if self.readout not in ("cosine", "gaussian", "raw"):
            raise ValueError("readout must be 'cosine', 'gaussian' or 'raw'")
        for name in ("readout_sigma_deg", "guard_time_s", "guard_stop_m", "guard_laser_forward_m", "guard_body_radius_m"):  # fmt: skip
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0")
        if self.guard_laser_forward_m > self.guard_body_radius_m:
            raise ValueError("guard_laser_forward_m must be within guard_body_radius_m")


def _smooth(activity: np.ndarray, sigma_deg: float) -> np.ndarray:
    n = activity.size
    if sigma_deg <= 0:
        return activity
    z = np.minimum(np.arange(n), n - np.arange(n)) * (360.0 / n)
    k = np.exp(-(z**2) / (2 * sigma_deg**2))
    k /= k.sum()
    return np.fft.irfft(np.fft.rfft(activity) * np.fft.rfft(k), n=n)


def activity_slope(activity: np.ndarray, heading_rad: float, *, sigma_deg: float = 0.0) -> float:
    """d(activity)/d(heading) at ``heading_rad`` (per radian), circular central difference."""
    a = _smooth(np.asarray(activity, dtype=float), sigma_deg)
    n = a.size
    i = index_of(heading_rad, n)
    return float((a[(i + 1) % n] - a[(i - 1) % n]) / (2 * (2 * math.pi / n)))


def rotation_speed(
    activity: np.ndarray, heading_rad: float, params: ReadoutParams = ReadoutParams()
) -> float:
    """Angular speed (rad/s, CCW positive) from the field's slope at the robot's heading."""
    a = np.asarray(activity, dtype=float)
    if params.readout == "cosine":
        total = float(a.sum())
        if total <= 0:
            return 0.0
        slope = float(np.dot(a, np.sin(_angles(a.size) - heading_rad))) / total
    else:
        sigma = params.readout_sigma_deg if params.readout == "gaussian" else 0.0
        slope = activity_slope(a, heading_rad, sigma_deg=sigma)
    w = params.rotation_gain * slope
    return float(min(max(w, -params.max_angular_rad_s), params.max_angular_rad_s))  # clip


@functools.lru_cache(maxsize=16)
def _angles(n_neurons: int) -> np.ndarray:
    """:func:`~berenson.neural.field.angles_rad`, computed once per size (read-only)."""
    a = angles_rad(n_neurons)
    a.flags.writeable = False
    return a


def sensor_field(angles_rad_rel: np.ndarray, activity: np.ndarray, n_neurons: int) -> np.ndarray:
    """A(x): sensor activities placed on the neurons at their angles from the front (max per neuron)."""
    a = np.zeros(n_neurons)
    if len(activity):
        idx = _sensor_neurons(np.asarray(angles_rad_rel), n_neurons)
        np.maximum.at(a, idx, _clip01(np.asarray(activity, dtype=float)))
    return a


def _sensor_neurons(angles_rad_rel: np.ndarray, n_neurons: int) -> np.ndarray:
    """The neuron of each sensor angle (from the front) in :func:`sensor_field`."""
    return (
        np.round(
            (circular_distance_rad(angles_rad_rel, 0.0) + math.pi) / (2 * math.pi) * n_neurons
        ).astype(int)
        % n_neurons
    )


def _clip01(a: np.ndarray) -> np.ndarray:
    """``np.clip(a, 0, 1)`` (the same values) without its Python-level overhead."""
    return np.minimum(1.0, np.maximum(0.0, a))


def front_kernel(n_neurons: int, sigma_deg: float) -> np.ndarray:
    """C(x): Gaussian centred on the front (relative angle 0), peak 1."""
    return _front_kernel(n_neurons, sigma_deg).copy()


@functools.lru_cache(maxsize=16)
def _front_kernel(n_neurons: int, sigma_deg: float) -> np.ndarray:
    d = angles_rad(n_neurons)
    c = np.exp(-(d**2) / (2 * math.radians(sigma_deg) ** 2))
    c.flags.writeable = False
    return c


def linear_speed(sensor_activity: np.ndarray, params: ReadoutParams = ReadoutParams()) -> float:
    """Seeds eq. 17: ``s = Vmax * (1 - max_x A(x) C(x))`` with A(x) in [0, 1] in the robot frame."""
    a = _clip01(np.asarray(sensor_activity, dtype=float))
    c = _front_kernel(a.size, params.front_sigma_deg)
    return float(params.max_linear_m_s * (1.0 - float(np.max(a * c))))


def sensor_linear_speed(
    angles_rad_rel: np.ndarray,
    activity: np.ndarray,
    n_neurons: int,
    params: ReadoutParams = ReadoutParams(),
) -> float:
    """``linear_speed(sensor_field(angles_rad_rel, activity, n_neurons), params)``, the same float.

    Only the sensors with some activity are looked at: with C(x) >= 0 and A(x) >= 0, the
    maximum of A(x) C(x) over the neurons is the maximum over the active sensors of their
    activity times C at their neuron (products round monotonically), or 0 when none is active.
    """
    act = np.asarray(activity, dtype=float)
    on = ~(act <= 0)  # NaN stays in, as it does in sensor_field
    if not on.any():
        return float(params.max_linear_m_s * (1.0 - 0.0))
    idx = _sensor_neurons(np.asarray(angles_rad_rel)[on], n_neurons)
    c = _front_kernel(n_neurons, params.front_sigma_deg)
    return float(params.max_linear_m_s * (1.0 - float(np.max(_clip01(act[on]) * c[idx]))))


def guard_speed(
    angles_rel_rad: np.ndarray, ranges_m: np.ndarray, params: ReadoutParams = ReadoutParams()
) -> float:
    """Largest forward speed that reaches no seen obstacle within ``guard_time_s``.

    Only sensors ahead of the side line (cos(angle) > 0) constrain forward motion; the
    closing speed toward an obstacle at angle a is v cos(a).
    """
    if params.guard_time_s <= 0:
        return math.inf
    c = np.cos(np.asarray(angles_rel_rad, dtype=float))
    r = np.asarray(ranges_m, dtype=float)
    ahead = c > 0.05
    if not ahead.any():
        return math.inf
    room = np.maximum(r[ahead] - params.guard_stop_m, 0.0)
    return float((room / (c[ahead] * params.guard_time_s)).min())


def laser_from_centre(
    angles_rad: np.ndarray, ranges_m: np.ndarray, params: ReadoutParams = ReadoutParams()
) -> tuple[np.ndarray, np.ndarray]:
    """Laser readings (angles and ranges from the scanner) as seen from the body centre.

    Returns the angle of each hit point from the centre and its distance from the body's
    edge along that angle (how the infrared and ultrasonic sensors, on the edge, measure),
    for :func:`guard_speed`. With ``guard_laser_forward_m`` = 0 the readings come back as
    they are.
    """
    a = np.asarray(angles_rad, dtype=float)
    r = np.asarray(ranges_m, dtype=float)
    f = params.guard_laser_forward_m
    if f == 0:
        return a, r
    x = f + r * np.cos(a)
    y = r * np.sin(a)
    return np.arctan2(y, x), np.maximum(np.hypot(x, y) - params.guard_body_radius_m, 0.0)
