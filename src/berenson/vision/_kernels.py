"""The numba kernels of :mod:`berenson.vision.compiled` (imported only when numba is)."""

from __future__ import annotations

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True, fastmath=False, boundscheck=False)


@_jit
def greedy_points(sal, found, n, r2, pts, vals):  # pragma: no cover - compiled
    """The greedy choice of up to ``n`` focus points among the local maxima ``found``
    (``(m, 2)`` x, y in raster order, from ``cv2.findNonZero``) in decreasing saliency, ties
    in raster order, each taken unless within ``sqrt(r2)`` of one taken before. Returns how
    many were taken."""
    m = found.shape[0]
    cx = np.empty(m, np.int64)
    cy = np.empty(m, np.int64)
    cv = np.empty(m, sal.dtype)
    for i in range(m):
        cx[i] = found[i, 0]
        cy[i] = found[i, 1]
        cv[i] = sal[cy[i], cx[i]]
    order = np.argsort(-cv, kind="mergesort")  # decreasing, ties in raster order (stable)
    got = 0
    for o in order:
        x, y = cx[o], cy[o]
        free = True
        for j in range(got):
            dx = x - pts[j, 0]
            dy = y - pts[j, 1]
            if dx * dx + dy * dy <= r2:
                free = False
                break
        if free:
            pts[got, 0] = x
            pts[got, 1] = y
            vals[got] = cv[o]
            got += 1
            if got == n:
                break
    return got
