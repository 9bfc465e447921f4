"""LMS (Widrow-Hoff) conditioning: learn ``out = W^T . VF`` towards a teaching signal.

Equations (MODEL.md section 3, RO-MAN seed eq. 4-6)::

    OEV_j = sum_i W_ij VF_i
    dW_ij = eps1 * VF_i * (EV_j - OEV_j)

The same rule learns the emotional value of a view (``EV`` one-hot from the two-button
mouse) and, in the where channel, the position at which a view was learned (``theta_L``).

The *neutral* value has an extra unconditional input that is always on (a constant input),
associated with the seen views ``neutral_factor`` = 1e-4 times slower than the taught links:
every view seen, taught or not, takes a step ``eps1 * neutral_factor * speedup * VF_i *
(1 - OEV_neutral)`` on its neutral link. Views seen without teaching therefore drift to
neutral and old learning is slowly outweighed (forgotten). ``speedup`` lets the operator
speed the neutral association up (walls, windows).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LMSParams:
    """Parameters of an LMS group.

    Parameters
    ----------
    n_in, n_out : int
        Number of input (VF) and output neurons.
    eps : float
        Learning rate eps1 (0.3 for a first learning, 0.6 for a later short episode).
    neutral_index : int or None
        Output neuron of the neutral value, or None for no constant neutral input.
    neutral_factor : float
        How much slower the constant neutral association learns (seeds: 1/10 000).
    """

    n_in: int
    n_out: int
    eps: float = 0.3
    neutral_index: int | None = None
    neutral_factor: float = 1e-4

    def __post_init__(self) -> None:
        if self.n_in < 1 or self.n_out < 1:
            raise ValueError(f"n_in and n_out must be >= 1, got {self.n_in}, {self.n_out}")
        if not 0.0 < self.eps <= 1.0:
            raise ValueError(f"eps must be in (0, 1], got {self.eps}")
        if self.neutral_index is not None and not 0 <= self.neutral_index < self.n_out:
            raise ValueError(
                f"neutral_index must be in [0, {self.n_out}), got {self.neutral_index}"
            )
        if not 0.0 <= self.neutral_factor <= 1.0:
            raise ValueError(f"neutral_factor must be in [0, 1], got {self.neutral_factor}")


def lms_update(weights: np.ndarray, vf: np.ndarray, target: np.ndarray, eps: float) -> np.ndarray:
    """One Widrow-Hoff step, returned as a new array: ``W + eps * VF (target - W^T VF)``.

    ``weights`` is ``(n_in, n_out)``, ``vf`` ``(n_in,)``, ``target`` ``(n_out,)``.
    """
    w = np.asarray(weights, dtype=float)
    v = np.asarray(vf, dtype=float)
    out = v @ w
    return w + eps * np.outer(v, np.asarray(target, dtype=float) - out)


class LMS:
    """An LMS group with its weights ``weights_`` of shape ``(n_in, n_out)``."""

    def __init__(self, params: LMSParams) -> None:
        self.params = params
        self.weights_ = np.zeros((params.n_in, params.n_out), dtype=float)

    def output(self, vf: np.ndarray) -> np.ndarray:
        """``W^T . VF`` for one VF vector ``(n_in,)`` or a batch ``(k, n_in)``."""
        return np.asarray(vf, dtype=float) @ self.weights_

    def output_sparse(self, index: np.ndarray, activity: np.ndarray) -> np.ndarray:
        """Output for VF vectors with one active neuron each (after a WTA).

        ``index`` ``(k,)`` is the active neuron (-1: none), ``activity`` ``(k,)`` its VF.
        Returns ``(k, n_out)``; rows with no active neuron are 0. O(k n_out), no dense VF.
        """
        idx = np.asarray(index, dtype=np.int64)
        act = np.asarray(activity, dtype=float)
        out = self.weights_[np.maximum(idx, 0)] * act[:, None]
        out[idx < 0] = 0.0
        return out

    def learn(self, vf: np.ndarray, target: np.ndarray | None, eps: float | None = None) -> None:
        """One step: the taught links move towards ``target`` (None: no teaching signal),
        and the constant neutral input always pulls the neutral link slowly towards 1."""
        self.learn_sparse(*_sparse(vf), target=target, eps=eps)

    def learn_sparse(
        self,
        index: int,
        activity: float,
        *,
        target: np.ndarray | None,
        eps: float | None = None,
        neutral_speedup: float = 1.0,
    ) -> None:
        """:meth:`learn` for a VF with one active neuron ``index`` of activity ``activity``."""
        if index < 0 or activity == 0.0:
            return
        p = self.params
        rate = p.eps if eps is None else eps
        w = self.weights_[index]
        if target is not None:
            out = activity * w
            w += rate * activity * (np.asarray(target, dtype=float) - out)
        if p.neutral_index is not None and p.neutral_factor > 0:
            k = p.neutral_index
            out_n = activity * w[k]
            w[k] += rate * p.neutral_factor * neutral_speedup * activity * (1.0 - out_n)

    def copy(self) -> LMS:
        """An independent copy."""
        new = LMS(self.params)
        new.weights_ = self.weights_.copy()
        return new


def _sparse(vf: np.ndarray) -> tuple[int, float]:
    v = np.asarray(vf, dtype=float)
    nz = np.flatnonzero(v)
    if len(nz) == 0:
        return -1, 0.0
    if len(nz) > 1:
        raise ValueError("LMS.learn expects a VF after WTA (one active neuron); use lms_update")
    return int(nz[0]), float(v[nz[0]])
