"""Benchmarks for the world area (registered with berenson.bench.register)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from berenson.bench import rate, register


def cpu_rate(fn: Callable[[], object], *, min_time_s: float = 0.5) -> float:
    """Calls per second of process CPU time (less sensitive than wall time to a busy machine)."""
    fn()
    calls, t0 = 0, time.process_time()
    while True:
        fn()
        calls += 1
        dt = time.process_time() - t0
        if calls >= 3 and dt >= min_time_s:
            return calls / dt


@register("world")
def bench_world(quick: bool) -> dict[str, float | int | str]:
    """Camera frames/s, world steps/s and range scans/s on one core, with a numpy baseline.

    Rates are per wall-clock second (one thread); the ``*_per_cpu_s`` figures count process
    CPU time instead, which a busy shared machine disturbs less.

    ``camera_vs_baseline`` is the frame time over the time of a fixed numpy workload on a
    320 x 240 float32 image in the same process, so machines can be compared.
    """
    from berenson.body.robot import Pose
    from berenson.world.camera import get_camera
    from berenson.world.museum import default_museum
    from berenson.world.sim import SimRobot

    min_time = 0.2 if quick else 1.5
    museum = default_museum()
    cam = get_camera(museum)
    people = np.array([[5.0, 11.0, 0.25], [8.0, 6.0, 0.25], [6.0, 9.0, 0.25]])
    rng = np.random.default_rng(0)
    poses = [Pose(3.0 + 0.02 * i, 10.0 + 0.01 * i, math.pi + 0.05 * i) for i in range(64)]
    state = {"i": 0}

    def frame() -> None:
        state["i"] = (state["i"] + 1) % len(poses)
        cam.render(poses[state["i"]], people=people, rng=rng)

    def frame_truth() -> None:
        state["i"] = (state["i"] + 1) % len(poses)
        cam.frame(poses[state["i"]], people=people, rng=rng)

    robot = SimRobot(museum, rng=0)

    def world_step() -> None:
        robot.command(0.2, 0.3 * math.sin(robot.time_s))
        robot.step(0.1)

    def scan() -> None:
        robot.read_ranges()

    a = np.random.default_rng(1).random((240, 320), dtype=np.float32)

    def baseline() -> None:
        # A fixed image workload of about the size of a frame render.
        b = a
        for _ in range(10):
            b = np.where(b < 0.5, b * 1.01, b * 0.99)
        np.clip(b * 255, 0, 255).astype(np.uint8)

    fps = rate(frame, min_time_s=min_time)
    fps_cpu = cpu_rate(frame, min_time_s=min_time)
    fps_truth = rate(frame_truth, min_time_s=min_time)
    steps = rate(world_step, min_time_s=min_time)
    steps_cpu = cpu_rate(world_step, min_time_s=min_time)
    scans = rate(scan, min_time_s=min_time)
    base = rate(baseline, min_time_s=min_time)
    return {
        "camera_frames_per_s": round(fps, 1),
        "camera_frames_per_cpu_s": round(fps_cpu, 1),
        "camera_frames_with_truth_per_s": round(fps_truth, 1),
        "world_steps_per_s": round(steps, 1),
        "world_steps_per_cpu_s": round(steps_cpu, 1),
        "range_scans_per_s": round(scans, 1),
        "camera_vs_baseline": round(base / fps, 3),
        "world_visitors": len(robot.visitors),
    }
