"""Benchmarks for the loop area: the closed loop's real-time factor (registered as "loop")."""

from __future__ import annotations

import time

import numpy as np

from berenson.bench import register


def _baseline_s() -> float:
    """Seconds of a fixed numpy workload (FFT ring convolutions), to compare machines."""
    a = np.random.default_rng(0).random(360)
    k = np.fft.rfft(np.exp(-np.arange(360) / 10.0))
    t0 = time.process_time()
    for _ in range(2000):
        a = np.fft.irfft(np.fft.rfft(a) * k, n=360)
        a /= a.max()
    return time.process_time() - t0


@register("loop")
def bench_loop(quick: bool) -> dict[str, float | int | str]:
    """Closed-loop real-time factor (simulated s per CPU s of the visiting phase, one core).

    ``realtime_factor`` is the whole loop at the seeds' rates (vision 15 Hz, motor 10 Hz);
    ``realtime_factor_vision_5hz`` with vision at 5 Hz; ``realtime_factor_motor_only`` the
    motor loop and world without vision (the part this area owns). Component times are CPU
    milliseconds per call. ``motor_tick_vs_baseline`` = motor tick time / baseline workload.
    """
    import cv2

    from berenson.world.museum import default_museum

    museum = default_museum()
    visit_s = 5.0 if quick else 60.0
    threads = cv2.getNumThreads()
    cv2.setNumThreads(1)  # "on one core": OpenCV would otherwise use every core
    try:
        return _bench_loop(quick, museum, visit_s)
    finally:
        cv2.setNumThreads(threads)


def _bench_loop(quick: bool, museum, visit_s: float) -> dict[str, float | int | str]:
    from berenson.brain import Brain, BrainParams
    from berenson.experiments.visit.run import (
        LABELS,
        VisitParams,
        run_visit,
        teach,
        teaching_judgements,
    )
    from berenson.motor.controller import MotorController, MotorParams
    from berenson.world.camera import get_camera
    from berenson.world.sim import SimRobot

    small = dict(teach_distances_m=(2.0,), teach_offsets_m=(0.0,), neutral_views=4, snapshots=0)
    out: dict[str, float | int | str] = {}
    for key, hz in (("realtime_factor", 15.0), ("realtime_factor_vision_5hz", 5.0)):
        p = VisitParams(visit_s=visit_s, vision_hz=hz, **small)
        r = run_visit(p, museum=museum, rng=0)
        out[key] = round(r.summary["realtime_factor_cpu"], 2)
        out[key + "_wall"] = round(r.summary["realtime_factor"], 2)

    # Motor loop + world only.
    robot = SimRobot(museum, rng=0)
    mc = MotorController(MotorParams(), route=museum.route, rng=0)
    n = 100 if quick else 600
    tick_cpu = 0.0
    c0 = time.process_time()
    for _ in range(n):
        o = robot.read_odometry()
        scan = robot.read_ranges()
        t1 = time.process_time()
        res = mc.step(heading_rad=robot.read_compass(), x_m=o.x_m, y_m=o.y_m, scan=scan)
        tick_cpu += time.process_time() - t1
        robot.command(res.linear_m_s, res.angular_rad_s)
        robot.step(0.1)
    cpu = time.process_time() - c0
    out["realtime_factor_motor_only"] = round(n * 0.1 / cpu, 2)
    out["motor_tick_ms"] = round(1000 * tick_cpu / n, 3)
    out["world_step_and_sensors_ms"] = round(1000 * (cpu - tick_cpu) / n, 3)

    # Vision components.
    brain = Brain(BrainParams(model="nm"), labels=LABELS)
    teach(brain, museum, teaching_judgements(museum, 0), VisitParams(**small), 0)
    cam = get_camera(museum, robot.params.camera)
    img = cam.render(museum.start)
    m = 3 if quick else 30
    c0 = time.process_time()
    for _ in range(m):
        cam.render(museum.start)
    out["camera_ms"] = round(1000 * (time.process_time() - c0) / m, 3)
    c0 = time.process_time()
    for _ in range(m):
        brain.answer(img)
    out["brain_answer_ms"] = round(1000 * (time.process_time() - c0) / m, 3)
    # The ceiling at the seeds' rates: 15 vision frames of the OpenCV calls alone (nothing
    # else of the brain, no camera) plus 10 motor ticks of the motor loop and world as they are.
    from berenson.bench.vision import opencv_floor_per_s

    floor = opencv_floor_per_s(brain, [img], min_time_s=0.2 if quick else 1.0)
    motor_s = cpu / n  # per motor tick (0.1 simulated s)
    out["opencv_floor_frame_ms"] = round(1000 / floor, 3)
    out["realtime_factor_ceiling"] = round(1.0 / (15.0 / floor + 10.0 * motor_s), 1)
    cam_s = out["camera_ms"] / 1000.0
    out["realtime_factor_ceiling_with_camera"] = round(
        1.0 / (15.0 * (1.0 / floor + cam_s) + 10.0 * motor_s), 1
    )
    out["realtime_factor_vs_ceiling_with_camera"] = round(
        out["realtime_factor"] / out["realtime_factor_ceiling_with_camera"], 3
    )
    base = _baseline_s()
    out["baseline_s"] = round(base, 4)
    out["motor_tick_vs_baseline"] = round((tick_cpu / n) / base, 4)
    out["target_realtime_factor"] = 50
    return out
