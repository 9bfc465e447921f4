"""Fixtures for the world tests: the default museum (built once) and a tiny museum file."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from berenson.world.museum import Museum, default_museum


@pytest.fixture(scope="session")
def museum() -> Museum:
    """The built-in museum (shared: treat as read-only)."""
    return default_museum()


def _write_picture(path: Path, seed: int) -> None:
    rng = np.random.default_rng(seed)
    img = (rng.random((60, 80)) * 255).astype(np.uint8)
    cv2.imwrite(str(path), cv2.resize(img, (160, 120), interpolation=cv2.INTER_NEAREST))


@pytest.fixture()
def tiny_spec(tmp_path: Path) -> dict:
    """A valid one-room museum description (as parsed YAML), with its images written."""
    _write_picture(tmp_path / "a.png", 1)
    _write_picture(tmp_path / "b.png", 2)
    return {
        "name": "tiny",
        "size_m": [10, 6],
        "walls": [[0, 0, 10, 0], [10, 0, 10, 6], [10, 6, 0, 6], [0, 6, 0, 0]],
        "rooms": [{"name": "only", "polygon": [[0, 0], [10, 0], [10, 6], [0, 6]]}],
        "artworks": [
            {
                "id": "a",
                "name": "Picture A",
                "image": "a.png",
                "wall": 1,
                "side": "left",
                "at_m": 3.0,
                "width_m": 1.2,
            },
            {"id": "b", "image": "b.png", "wall": 0, "at_m": 5.0, "width_m": 1.0},
        ],
        "standing_objects": [
            {"id": "s", "image": "skimage:coffee", "at": [5, 3], "facing_deg": 180}
        ],
        "obstacles": [{"name": "bench", "polygon": [[2, 4.5], [3, 4.5], [3, 5], [2, 5]]}],
        "route": [[1.5, 1.5], [8.5, 1.5], [8.5, 4.5], [1.5, 3.0]],
        "start": {"x_m": 7.0, "y_m": 3.0, "theta_deg": 0},
    }
