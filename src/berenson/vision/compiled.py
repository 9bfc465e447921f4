"""A compiled (numba) greedy choice of focus points, the front end's one kernel that pays.

An optional extra (``pip install 'berenson[fast]'``): when numba is importable
:meth:`FrontEnd.focus_points` chooses its points with :func:`greedy_points`, otherwise with
its numpy path. Both give the same answers: the same candidates (OpenCV's dilation,
comparisons and ``findNonZero`` stay), the same order (decreasing saliency, ties in raster
order: a stable sort) and the same integer distance test. The kernel replaces the numpy
path's dozen calls (gather, partition, sort, distance matrix, bit masks) with one.

Kernels for the gradient magnitude, the DoG's rectified difference and the views'
normalisation were tried too (same bits) and were slower than the OpenCV/numpy passes they
replaced (numba's scalar float32 square root, no gain on simple passes), so they were left
out (docs/performance.md section 1).

``BERENSON_NUMBA=0`` in the environment turns the kernel off (the numpy path then runs even
with numba installed).
"""

from __future__ import annotations

import logging
import os
from functools import cache
from types import ModuleType

import numpy as np

log = logging.getLogger(__name__)


@cache
def kernels() -> ModuleType | None:
    """The compiled kernels (compiled once, cached on disk by numba), or None when numba is
    not installed or ``BERENSON_NUMBA=0``."""
    if os.environ.get("BERENSON_NUMBA", "1").strip().lower() in ("0", "false", "no", "off"):
        return None
    try:
        import numba  # noqa: F401
    except ImportError:
        return None
    try:
        from berenson.vision import _kernels
    except Exception as exc:  # numba present but unusable here (no cache folder, ...)
        log.info("front end: numba kernels off (%s); the numpy path runs", exc)
        return None
    log.debug("front end: numba kernels on")
    return _kernels


def available() -> bool:
    """True when the front end runs its compiled kernels."""
    return kernels() is not None


def greedy_points(
    sal: np.ndarray, found: np.ndarray, n: int, r: float
) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`FrontEnd.focus_points`' greedy choice among the local maxima ``found``
    (``(m, 2)`` int x, y in raster order): points ``(k, 2)`` and their saliency ``(k,)``."""
    k = kernels()
    assert k is not None
    pts = np.empty((n, 2))
    vals = np.empty(n, dtype=sal.dtype)
    got = k.greedy_points(sal, found, n, float(r) * float(r), pts, vals)
    return pts[:got], vals[:got]
