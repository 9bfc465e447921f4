"""Worker set-up: one OpenCV thread and glibc's malloc thresholds, without changing results."""

from __future__ import annotations

import sys

import pytest

from berenson.experiments import workers


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_tune_malloc_is_accepted_by_glibc() -> None:
    assert workers.tune_malloc() is True
    assert workers.tune_malloc() is True  # again: the same values, still accepted


def test_bench_visits_quick_checks_the_serial_results() -> None:
    from berenson.bench.visits import bench_visits

    got = bench_visits(True)
    assert got["visits_n"] == 2 and got["visits_serial_s"] > 0 and got["visits_2_workers_s"] > 0
    assert got["visits_speedup_2_workers"] > 0 and got["visits_machine_two_process_speedup"] > 0
