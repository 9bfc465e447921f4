"""Amari dynamic neural field over heading (RO-MAN seed eq. 18, MODEL section 5).

``tau du/dt = -u + I + h + sum_z w(z) g(u(x - z))`` on a ring of neurons covering
-180..180 degrees (circular boundary). ``w`` is a difference of Gaussians (excitation near,
inhibition wider) plus an optional global inhibition; ``g`` is a ramp (rectifier saturating
at 1).

Integration scheme: exponential Euler. Over each sub-step of length ``dt`` the lateral term
``w * g(u)`` is held constant, and the linear part is solved exactly::

    u <- s + (u - s) * exp(-dt / tau),   s = I + h + w * g(u)

The decay is unconditionally stable for any ``dt``; the lateral coupling is explicit, so the
motor step (0.1 s at 10 Hz) is split into ``substeps`` sub-steps (default dt = 0.02 s = tau/5).
The circular convolution is done with a real FFT of a precomputed kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class FieldParams:
    """Parameters of the heading field (defaults tuned for selection with hysteresis).

    Attributes
    ----------
    n_neurons : neurons on the ring (MODEL default 360, one per degree).
    tau_s : relaxation time constant of eq. 18.
    resting_level : h, the resting level (negative: no peak without input).
    excitation_gain, excitation_sigma_deg : total weight and width of the near excitation.
    inhibition_gain, inhibition_sigma_deg : total weight and width of the wider inhibition.
    global_inhibition : weight of the inhibition every active neuron sends to all others.
    ramp_saturation : g(u) = clip(u, 0, ramp_saturation).
    substeps : sub-steps per call of :func:`step` (dt = dt_s / substeps).
    """

    n_neurons: int = 360
    tau_s: float = 0.1
    resting_level: float = -0.5
    excitation_gain: float = 3.5
    excitation_sigma_deg: float = 15.0
    inhibition_gain: float = 2.0
    inhibition_sigma_deg: float = 60.0
    global_inhibition: float = 16.0
    ramp_saturation: float = 1.0
    substeps: int = 5

    def __post_init__(self) -> None:
        if self.n_neurons < 8:
            raise ValueError("n_neurons must be >= 8")
        for name in ("tau_s", "excitation_sigma_deg", "inhibition_sigma_deg", "ramp_saturation"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        for name in ("excitation_gain", "inhibition_gain", "global_inhibition"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0")
        if self.substeps < 1:
            raise ValueError("substeps must be >= 1")
        if not math.isfinite(self.resting_level):
            raise ValueError("resting_level must be finite")

    @property
    def resolution_deg(self) -> float:
        """Angular width of one neuron in degrees."""
        return 360.0 / self.n_neurons


@dataclass
class FieldState:
    """The field's potential ``u`` (one value per neuron) and its precomputed kernel."""

    u: np.ndarray
    kernel_fft: np.ndarray = field(repr=False)


def angles_rad(n_neurons: int) -> np.ndarray:
    """Preferred heading of each neuron, in radians, from -pi (inclusive) to pi."""
    return -math.pi + np.arange(n_neurons) * (2 * math.pi / n_neurons)


def wrap_rad(a: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to [-pi, pi) (a float stays a float)."""
    if isinstance(a, np.ndarray):
        return (a + math.pi) % (2 * math.pi) - math.pi
    return (float(a) + math.pi) % (2 * math.pi) - math.pi


def circular_distance_rad(a: np.ndarray | float, b: np.ndarray | float) -> np.ndarray:
    """Signed shortest angle from b to a, in [-pi, pi)."""
    return (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi


def interaction_kernel(params: FieldParams) -> np.ndarray:
    """The lateral weights ``w(z)`` for offsets z = 0, 1, ... N-1 neurons (circular)."""
    n = params.n_neurons
    z_deg = np.minimum(np.arange(n), n - np.arange(n)) * params.resolution_deg
    exc = np.exp(-(z_deg**2) / (2 * params.excitation_sigma_deg**2))
    inh = np.exp(-(z_deg**2) / (2 * params.inhibition_sigma_deg**2))
    w = params.excitation_gain * exc / exc.sum() - params.inhibition_gain * inh / inh.sum()
    return w - params.global_inhibition / n


def new_state(params: FieldParams) -> FieldState:
    """A field at rest (u = h everywhere)."""
    kernel_fft = np.fft.rfft(interaction_kernel(params))
    return FieldState(u=np.full(params.n_neurons, params.resting_level), kernel_fft=kernel_fft)


def output(u: np.ndarray, params: FieldParams) -> np.ndarray:
    """The ramp output g(u) = clip(u, 0, ramp_saturation)."""
    return np.clip(u, 0.0, params.ramp_saturation)


def lateral(u: np.ndarray, state: FieldState, params: FieldParams) -> np.ndarray:
    """The interaction term sum_z w(z) g(u(x - z)) (circular convolution by FFT)."""
    return np.fft.irfft(np.fft.rfft(output(u, params)) * state.kernel_fft, n=params.n_neurons)


def step(state: FieldState, inputs: np.ndarray, dt_s: float, params: FieldParams) -> FieldState:
    """Advance the field by ``dt_s`` under the input ``inputs`` (one value per neuron).

    The state is updated in place and returned. Exponential Euler, ``params.substeps``
    sub-steps (see the module docstring).
    """
    inputs = np.asarray(inputs, dtype=float)
    if inputs.shape != state.u.shape:
        raise ValueError(f"inputs must have shape {state.u.shape}, got {inputs.shape}")
    if dt_s <= 0:
        raise ValueError("dt_s must be > 0")
    dt = dt_s / params.substeps
    decay = math.exp(-dt / params.tau_s)
    drive = inputs + params.resting_level
    u = state.u
    for _ in range(params.substeps):
        s = drive + lateral(u, state, params)
        u = s + (u - s) * decay
    state.u = u
    return state


def gaussian_bump(
    centre_rad: float, *, sigma_rad: float, amplitude: float = 1.0, n_neurons: int = 360
) -> np.ndarray:
    """A circular Gaussian input centred on ``centre_rad`` (used to feed behaviours in)."""
    d = circular_distance_rad(angles_rad(n_neurons), centre_rad)
    return amplitude * np.exp(-(d**2) / (2 * sigma_rad**2))


def peak_heading_rad(state: FieldState, params: FieldParams) -> float | None:
    """Heading of the most active neuron, or None when no neuron is above threshold."""
    g = output(state.u, params)
    if g.max() <= 0:
        return None
    return float(angles_rad(params.n_neurons)[int(np.argmax(state.u))])


def index_of(heading_rad: float, n_neurons: int) -> int:
    """Index of the neuron whose preferred heading is nearest ``heading_rad``."""
    return (
        int(round((wrap_rad(float(heading_rad)) + math.pi) / (2 * math.pi) * n_neurons)) % n_neurons
    )
