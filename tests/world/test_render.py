"""The top-down map as an array and as PNG."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from berenson.world.render import draw_map, save_map


def test_map_array_and_png(museum, tmp_path: Path) -> None:
    plain = draw_map(museum)
    assert plain.dtype == np.uint8 and plain.shape == (440, 840, 3)
    traj = np.array([[3.0, 10.0], [5.0, 8.0], [8.0, 8.0]])
    busy = draw_map(
        museum,
        pose=museum.start,
        visitors=np.array([[5.0, 5.0, 0.25]]),
        trajectory=traj,
        highlight=["camera"],
    )
    assert np.any(busy != plain)
    # The robot (blue) is drawn at its start: x = 20 + 3 * 20, y = 440 - 20 - 10 * 20.
    r, g, b = busy[224, 80]  # below the white heading mark
    assert b > 150 and r < 100
    save_map(tmp_path / "map.png", busy)
    back = cv2.imread(str(tmp_path / "map.png"))[..., ::-1]
    np.testing.assert_array_equal(back, busy)
