"""Winner-take-all: keep only the most active neuron.

Ties go to the lowest index, so a WTA is deterministic.
"""

from __future__ import annotations

import numpy as np


def wta_index(activity: np.ndarray, axis: int = -1) -> np.ndarray:
    """Index of the most active neuron along ``axis`` (lowest index on ties)."""
    return np.argmax(np.asarray(activity), axis=axis)


def wta(activity: np.ndarray) -> np.ndarray:
    """Winner-take-all over the last axis: the winner keeps its activity, the others are 0.

    Parameters
    ----------
    activity : array (..., n)
        Neuron activities; rows are independent competitions.

    Returns
    -------
    array (..., n)
        Same shape; one non-zero entry per row (or none if the winner's activity is 0).
    """
    a = np.asarray(activity, dtype=float)
    out = np.zeros_like(a)
    if a.shape[-1] == 0:
        return out
    idx = np.expand_dims(wta_index(a), -1)
    np.put_along_axis(out, idx, np.take_along_axis(a, idx, -1), -1)
    return out


def wta_one_hot(activity: np.ndarray) -> np.ndarray:
    """Winner-take-all as a one-hot code (1 for the winner of each row)."""
    a = np.asarray(activity, dtype=float)
    out = np.zeros_like(a)
    if a.shape[-1]:
        np.put_along_axis(out, np.expand_dims(wta_index(a), -1), 1.0, -1)
    return out
