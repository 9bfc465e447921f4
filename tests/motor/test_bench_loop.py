"""The "loop" benchmark is registered and its quick run returns its figures."""

from __future__ import annotations

from berenson.bench import all_benchmarks


def test_loop_bench_quick() -> None:
    benches = all_benchmarks()
    assert "loop" in benches
    figs = benches["loop"](True)
    for key in (
        "realtime_factor",
        "realtime_factor_motor_only",
        "motor_tick_ms",
        "brain_answer_ms",
        "camera_ms",
        "opencv_floor_frame_ms",
        "realtime_factor_ceiling",
        "realtime_factor_ceiling_with_camera",
    ):
        assert isinstance(figs[key], int | float) and figs[key] > 0, key
    # the camera's frames only lower the ceiling
    assert figs["realtime_factor_ceiling_with_camera"] <= figs["realtime_factor_ceiling"]
