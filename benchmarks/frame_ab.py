"""The frame with and without the compiled focus points, in one process, against its floor.

Usage: ``python benchmarks/frame_ab.py [--rounds 5] [--frames 300]``. Runs the vision
bench's frame loop (``Brain.answer`` on the bench's frames, 500 neurons, one OpenCV thread)
in interleaved rounds with numba's kernels on and off, and the bench's OpenCV floor in the
same rounds, all in CPU time (``time.process_time``, which other processes' load inflates
less than wall time). Prints the median CPU microseconds per frame of each and floor/frame.
Needs numba (``pip install -e '.[fast]'``) for the "numba" column.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import cv2


def main(argv: list[str] | None = None) -> int:
    """Print the medians (microseconds of CPU per frame) and the floor/frame ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=300)
    args = ap.parse_args(argv)

    import berenson.bench.vision as bv
    from berenson.vision import compiled

    frames = bv._frames()
    brain = bv._full_brain(frames)
    cv2.setNumThreads(1)
    kernels = compiled.kernels()
    modes = {"numpy": None, **({"numba": kernels} if kernels is not None else {})}

    def cpu_per_frame() -> float:
        c0 = time.process_time()
        for i in range(args.frames):
            brain.answer(frames[i % len(frames)])
        return (time.process_time() - c0) / args.frames * 1e6

    def floor_per_frame() -> float:
        wall = time.perf_counter
        time.perf_counter = time.process_time  # the bench's floor, timed in CPU time
        try:
            return 1e6 / bv.opencv_floor_per_s(brain, frames, min_time_s=0.3)
        finally:
            time.perf_counter = wall

    got: dict[str, list[float]] = {m: [] for m in (*modes, "floor")}
    try:
        for k in modes.values():  # warm-up (vote tables, numba's cache)
            compiled.kernels = lambda k=k: k
            brain.answer(frames[0])
        for _ in range(args.rounds):
            for m, k in modes.items():
                compiled.kernels = lambda k=k: k
                got[m].append(cpu_per_frame())
            got["floor"].append(floor_per_frame())
    finally:
        compiled.kernels = lambda: kernels
    med = {m: statistics.median(v) for m, v in got.items()}
    print(" ".join(f"{m} {v:.0f} us" for m, v in med.items()))
    print(" ".join(f"floor/{m} {med['floor'] / med[m]:.3f}" for m in modes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
