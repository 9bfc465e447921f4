"""Population coding: positions as Gaussian bumps over M neurons, circular shifts.

Used by the where channel: ``theta`` codes a focus point's position across the image width
(M = 60 neurons, one per degree of the 60-degree camera); the same model runs on y.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PopulationCode:
    """A population of ``n`` neurons coding a position in ``[0, extent_px)``.

    Neuron ``m`` codes the position ``(m + 0.5) * extent_px / n``: the first neuron codes the
    left border, the last the right border.

    Parameters
    ----------
    n : int
        Number of neurons (M).
    extent_px : float
        Width (or height) of the coded range, in pixels.
    sigma : float
        Standard deviation of the bump, in neurons.
    """

    n: int = 60
    extent_px: float = 320.0
    sigma: float = 1.5

    def __post_init__(self) -> None:
        if self.n < 2:
            raise ValueError(f"n must be >= 2, got {self.n}")
        if not self.extent_px > 0:
            raise ValueError(f"extent_px must be > 0, got {self.extent_px}")
        if not self.sigma > 0:
            raise ValueError(f"sigma must be > 0, got {self.sigma}")

    @property
    def px_per_neuron(self) -> float:
        """Pixels covered by one neuron."""
        return self.extent_px / self.n

    def to_index(self, pos_px: np.ndarray | float) -> np.ndarray:
        """Continuous neuron index of a pixel position."""
        return np.asarray(pos_px, dtype=float) / self.px_per_neuron - 0.5

    def to_px(self, index: np.ndarray | float) -> np.ndarray:
        """Pixel position coded by a (continuous) neuron index."""
        return (np.asarray(index, dtype=float) + 0.5) * self.px_per_neuron

    def encode(self, pos_px: np.ndarray | float) -> np.ndarray:
        """Gaussian bump(s) for position(s): ``exp(-(m - d)^2 / (2 sigma^2))``, peak 1.

        Returns shape ``(n,)`` for a scalar, ``(k, n)`` for ``k`` positions.
        """
        d = self.to_index(pos_px)
        return bump(d, self.n, self.sigma)


def bump(centre: np.ndarray | float, n: int, sigma: float, *, circular: bool = False) -> np.ndarray:
    """Gaussian bump(s) of peak 1 centred at (continuous) index ``centre`` over ``n`` neurons.

    With ``circular`` the distance wraps around (``min(|m - c|, n - |m - c|)``).
    """
    c = np.asarray(centre, dtype=float)
    diff = _arange(n) - c[..., None]
    if circular:
        np.abs(diff, out=diff)
        np.remainder(diff, n, out=diff)
        np.minimum(diff, n - diff, out=diff)
    np.square(diff, out=diff)
    diff /= -(2.0 * sigma**2)
    return np.exp(diff, out=diff)


@functools.lru_cache(maxsize=32)
def _arange(n: int) -> np.ndarray:
    a = np.arange(n, dtype=float)
    a.flags.writeable = False
    return a


def circ(x: np.ndarray | int, n: int) -> np.ndarray:
    """The seeds' ``Circ``: ``x`` if ``x >= 0`` else ``x + n`` (wrap an index into [0, n))."""
    return np.mod(np.asarray(x), n)


def circular_shift(theta: np.ndarray, shift: np.ndarray | int) -> np.ndarray:
    """``theta_S(Circ(x - shift)) = theta(x)``: shift each row of ``theta`` left by ``shift``.

    Parameters
    ----------
    theta : array (n,) or (k, n)
    shift : int or array (k,)
        Per-row shift (``argmax(theta_L)`` of the recognised view).
    """
    t = np.atleast_2d(np.asarray(theta, dtype=float))
    n = t.shape[-1]
    s = np.broadcast_to(np.asarray(shift, dtype=int), (t.shape[0],))
    idx = (np.arange(n)[None, :] + s[:, None]) % n
    out = np.take_along_axis(t, idx, axis=1)
    return out[0] if np.ndim(theta) == 1 else out
