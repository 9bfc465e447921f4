"""Randomness passed in: one ``default_rng`` call, child seeds for components."""

from __future__ import annotations

import numpy as np

RngLike = np.random.Generator | int | None


def as_generator(rng: RngLike) -> np.random.Generator:
    """Return ``rng`` as a Generator (a Generator passes through unchanged)."""
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def child_generators(rng: RngLike, n: int) -> list[np.random.Generator]:
    """Independent child generators for ``n`` components (nengo-style child seeds)."""
    return as_generator(rng).spawn(n)
