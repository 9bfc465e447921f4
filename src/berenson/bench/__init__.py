"""Benchmarks behind ``berenson bench`` and ``benchmarks/``.

Each area registers functions with :func:`register`. A benchmark takes ``quick: bool`` and
returns a flat dict of named figures (``frames_per_s`` ...). Speed is measured here, never by
timed assertions in tests. Figures are also reported as ratios against a baseline run in the
same process where one makes sense, because the machines are shared and noisy.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable

BenchFn = Callable[[bool], dict[str, float | int | str]]

_REGISTRY: dict[str, BenchFn] = {}

# Modules that register benchmarks when imported.
AREAS = [
    "berenson.bench.vision",
    "berenson.bench.world",
    "berenson.bench.loop",
    "berenson.bench.population",
    "berenson.bench.scenes",
    "berenson.bench.live",
    "berenson.bench.visits",
]


def register(name: str) -> Callable[[BenchFn], BenchFn]:
    """Decorator: add a benchmark under ``name``."""

    def deco(fn: BenchFn) -> BenchFn:
        _REGISTRY[name] = fn
        return fn

    return deco


def all_benchmarks() -> dict[str, BenchFn]:
    """Every registered benchmark, by name (imports the area modules)."""
    for mod in AREAS:
        importlib.import_module(mod)
    return dict(_REGISTRY)


def rate(fn: Callable[[], object], *, min_time_s: float = 0.5, min_calls: int = 3) -> float:
    """Calls per second of ``fn``, repeated until ``min_time_s`` has passed (after a warm-up)."""
    fn()  # warm-up
    calls, start = 0, time.perf_counter()
    while True:
        fn()
        calls += 1
        if calls >= min_calls and time.perf_counter() - start >= min_time_s:
            break
    return calls / (time.perf_counter() - start)
