"""What a worker process sets up once before it computes (local pools and Dask workers).

- One OpenCV thread: one worker per core, no thread pool on top of it.
- glibc's malloc told to keep freed blocks of up to 16 MiB in the heap. Dask's nannies start
  their workers with ``MALLOC_TRIM_THRESHOLD_=65536`` (``distributed.nanny.pre-spawn-environ``),
  and setting that variable at all also freezes glibc's mmap threshold at 128 KiB: every
  frame-sized array (a 320 x 240 float32 frame is 300 KiB) is then a fresh ``mmap`` whose
  pages the kernel zero-fills on first touch, frame after frame. Those page faults are what
  made a Dask task slower than the same work in a plain process, and slower still beside
  another worker (zero-filling is memory bandwidth, which the two cores share). See
  docs/performance.md.
"""

from __future__ import annotations

import contextlib
import logging
import sys

_log = logging.getLogger(__name__)

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD_BYTES = 16 * 1024 * 1024  # glibc's maximum is 32 MiB on 64-bit
TRIM_THRESHOLD_BYTES = 64 * 1024 * 1024

_DONE = False


def tune_malloc() -> bool:
    """Keep blocks below 16 MiB in glibc's heap (trimmed past 64 MiB free). True when set;
    False off glibc (nothing to do there)."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None)
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    ok = mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES) == 1
    ok = mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES) == 1 and ok
    return ok


def tune_worker() -> None:
    """Once per process: one OpenCV thread and :func:`tune_malloc` (idempotent, cheap)."""
    global _DONE  # once per process
    if _DONE:
        return
    _DONE = True
    import cv2

    cv2.setNumThreads(1)
    with contextlib.suppress(Exception):
        if not tune_malloc():
            _log.debug("malloc thresholds left as they are (not glibc)")
