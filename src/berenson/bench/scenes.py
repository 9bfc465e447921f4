"""Benchmark of the scene builder: images built and written per second."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from berenson.bench import register


@register("scenes")
def bench_scenes(quick: bool) -> dict[str, float | int | str]:
    """Build ``builtin`` scenes; baseline: encoding and writing the same number of images."""
    from berenson.experiments.scenes import (
        BUILTIN_ARTWORKS,
        BUILTIN_TEXTURES,
        build_scenes,
        builtin_image,
    )
    from berenson.io import write_image

    for name in BUILTIN_ARTWORKS + BUILTIN_TEXTURES:  # decoding skimage's files is not building
        builtin_image(name)

    n_objects, learn, test = (4, 2, 8) if quick else (13, 10, 100)
    n = n_objects * (learn + test)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        build_scenes(
            Path(tmp) / "sc",
            kind="builtin",
            n_objects=n_objects,
            learn_per_object=learn,
            test_per_object=test,
            rng=0,
            progress=False,
        )
        build_s = time.perf_counter() - t0
        img = np.random.default_rng(0).integers(0, 256, (240, 320), dtype=np.uint8)
        t0 = time.perf_counter()
        for i in range(n):
            write_image(Path(tmp) / "w" / f"{i}.png", img)
        write_s = time.perf_counter() - t0
    return {
        "scenes_images": n,
        "scenes_build_s": round(build_s, 3),
        "scenes_images_per_s": round(n / build_s, 1),
        "scenes_write_only_images_per_s": round(n / write_s, 1),
        "scenes_build_vs_write_ratio": round(build_s / write_s, 2),
    }
