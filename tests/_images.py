"""Built-in test images: skimage.data crops pasted on a plain background at known centres.

Tests run with ``--import-mode=importlib``, so ``tests/`` is not a package: each test module
loads this file with ``importlib.util.spec_from_file_location`` under the name
``berenson_tests_images`` (see ``_images()`` in the test modules), then e.g.
``IM.scene("cameraman", 200, 140)``.

A tiny annotated set (PNG files plus ``learn.csv`` / ``test.csv``) is written by
:func:`write_toy_set`; nothing is copied from the shared data.
"""

from __future__ import annotations

import csv
from functools import cache
from pathlib import Path

import cv2
import numpy as np

OBJECT_PX = 100
BACKGROUND = 128
# object name -> value taught for it in the toy set
TOY_VALUES = {"cameraman": "positive", "coins": "negative"}
# (dx, dy) displacements of the test scenes from the frame centre (160, 120)
TEST_SHIFTS = ((0, 0), (40, 20), (-50, -30), (30, -40))


@cache
def _objects() -> dict[str, np.ndarray]:
    import skimage.data as data

    def crop(img: np.ndarray, y0: int, y1: int, x0: int, x1: int) -> np.ndarray:
        return cv2.resize(img[y0:y1, x0:x1], (OBJECT_PX, OBJECT_PX), interpolation=cv2.INTER_AREA)

    return {
        "cameraman": crop(data.camera(), 60, 260, 160, 360),
        "coins": crop(data.coins(), 20, 180, 20, 180),
        "clock": crop(data.clock(), 50, 250, 100, 300),
    }


def obj(name: str) -> np.ndarray:
    """A 100 x 100 uint8 object crop (cameraman, coins, clock)."""
    return _objects()[name].copy()


def scene(
    name: str | np.ndarray,
    cx: float,
    cy: float,
    *,
    size: tuple[int, int] = (320, 240),
    background: int = BACKGROUND,
) -> np.ndarray:
    """A ``size`` (w, h) uint8 image: the object pasted centred at (cx, cy) on a plain field."""
    o = obj(name) if isinstance(name, str) else np.asarray(name, dtype=np.uint8)
    w, h = size
    img = np.full((h, w), background, np.uint8)
    oh, ow = o.shape
    x0, y0 = int(round(cx - ow / 2)), int(round(cy - oh / 2))
    if x0 < 0 or y0 < 0 or x0 + ow > w or y0 + oh > h:
        raise ValueError("object does not fit in the scene")
    img[y0 : y0 + oh, x0 : x0 + ow] = o
    return img


def textured(size: tuple[int, int] = (320, 240)) -> np.ndarray:
    """A cluttered uint8 frame (the cameraman resized): plenty of saliency everywhere."""
    import skimage.data as data

    return cv2.resize(data.camera(), size, interpolation=cv2.INTER_AREA)


def write_csv(
    path: Path,
    rows: list[dict],
    *,
    header: tuple[str, ...] = ("image", "label", "x", "y", "object"),
) -> Path:
    """Write an annotation CSV (rows are dicts keyed by header names)."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(header))
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in header})
    return path


def write_toy_set(folder: Path) -> dict[str, Path]:
    """Two objects (cameraman: positive, coins: negative): 3 learning and 4 test images each.

    Learning images: the object centred (x, y empty), centred with x, y given, and one
    640 x 480 image with the object off-centre (x, y given in that image's pixels).
    Test images: the object moved by ``TEST_SHIFTS`` in a 320 x 240 frame, plus one
    640 x 480 image (x, y in its pixels). Returns the paths of the two CSVs.
    """
    folder = Path(folder)
    (folder / "img").mkdir(parents=True, exist_ok=True)
    learn, test = [], []
    for name, value in TOY_VALUES.items():
        cases = [
            (f"{name}_l0.png", scene(name, 160, 120), "", ""),
            (f"{name}_l1.png", scene(name, 160, 120), 160, 120),
            (f"{name}_l2.png", scene(_big(name), 260, 300, size=(640, 480)), 260, 300),
        ]
        for fname, img, x, y in cases:
            cv2.imwrite(str(folder / "img" / fname), img)
            learn.append({"image": f"img/{fname}", "label": value, "x": x, "y": y, "object": name})
        for k, (dx, dy) in enumerate(TEST_SHIFTS):
            fname = f"{name}_t{k}.png"
            cv2.imwrite(str(folder / "img" / fname), scene(name, 160 + dx, 120 + dy))
            test.append(
                {
                    "image": f"img/{fname}",
                    "label": value,
                    "x": 160 + dx,
                    "y": 120 + dy,
                    "object": name,
                }
            )
        fname = f"{name}_t_big.png"
        cv2.imwrite(str(folder / "img" / fname), scene(_big(name), 420, 200, size=(640, 480)))
        test.append({"image": f"img/{fname}", "label": value, "x": 420, "y": 200, "object": name})
    return {
        "learn": write_csv(folder / "learn.csv", learn),
        "test": write_csv(folder / "test.csv", test),
    }


def _big(name: str) -> np.ndarray:
    """The object at twice the size (for 640 x 480 images: same look once resampled)."""
    return cv2.resize(obj(name), (2 * OBJECT_PX, 2 * OBJECT_PX), interpolation=cv2.INTER_LINEAR)
