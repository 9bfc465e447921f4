"""The pictures of a running visit (camera with focus points, heading field, map, face),
drawn with OpenCV for the dashboard and the video."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

#: Value colours (RGB) as in the seeds: red positive, blue negative, yellow neutral, pink surprise.
VALUE_RGB: dict[str, tuple[int, int, int]] = {
    "positive": (220, 30, 30),
    "negative": (30, 60, 220),
    "neutral": (230, 200, 0),
    "surprise": (240, 100, 200),
}
UNRECOGNISED_RGB = (160, 160, 160)
MAP_PX_PER_M = 20.0
MAP_MARGIN_PX = 20  # draw_map's margin


def camera_panel(
    image: np.ndarray,
    *,
    points: np.ndarray,
    point_labels: Sequence[str | None],
    winner: tuple[float, float] | None,
    label: str | None,
) -> np.ndarray:
    """The camera image (RGB) with each focus point circled in its value's colour.

    ``points`` are (x, y) in pixels of ``image``; ``point_labels`` the value of each (None:
    not recognised, grey); ``winner`` the winning position, marked with a cross.
    """
    import cv2

    img = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB) if image.ndim == 2 else image.copy()
    for (x, y), lab in zip(np.asarray(points).reshape(-1, 2), point_labels, strict=False):
        col = VALUE_RGB.get(lab or "", UNRECOGNISED_RGB)
        cv2.circle(img, (int(x), int(y)), 6, col, 2, cv2.LINE_AA)
    if winner is not None:
        col = VALUE_RGB.get(label or "", (255, 255, 255))
        cv2.drawMarker(img, (int(winner[0]), int(winner[1])), col, cv2.MARKER_CROSS, 22, 3)
    return img


def answer_labels(answer: Any) -> list[str | None]:
    """The value name of each focus point of a brain answer (None: not recognised)."""
    labels = answer.labels
    return [labels[i] if 0 <= i < len(labels) else None for i in np.asarray(answer.point_labels)]


class MapView:
    """The museum map drawn once (artworks in their learned colours) and a world -> pixel transform."""

    def __init__(
        self, museum: Any, learned: Mapping[str, str], *, px_per_m: float = MAP_PX_PER_M
    ) -> None:
        import cv2

        from berenson.world.render import draw_map

        self.px_per_m = px_per_m
        self.lo = museum.outline.min(axis=0).astype(float)
        base = np.ascontiguousarray(draw_map(museum, labels=True, route=True, px_per_m=px_per_m))
        self.height_px = base.shape[0]
        for a in museum.artworks:
            col = VALUE_RGB.get(learned.get(a.id, "neutral"), VALUE_RGB["neutral"])
            cv2.line(base, self.to_px(a.face[:2]), self.to_px(a.face[2:]), col, 7, cv2.LINE_AA)
        self.base = base

    def to_px(self, xy: Sequence[float]) -> tuple[int, int]:
        """Pixel of a world point (x, y) in metres."""
        return (
            int(MAP_MARGIN_PX + (xy[0] - self.lo[0]) * self.px_per_m),
            int(self.height_px - MAP_MARGIN_PX - (xy[1] - self.lo[1]) * self.px_per_m),
        )

    def transform(self) -> dict[str, float]:
        """The transform for the page: px = margin + (x - x0) * scale, py = H - margin - (y - y0) * scale."""
        return {"x0": float(self.lo[0]), "y0": float(self.lo[1]), "scale": self.px_per_m,
                "margin": MAP_MARGIN_PX, "height": self.height_px}  # fmt: skip

    def draw(self, path: np.ndarray, pose: Any, visitors: np.ndarray) -> np.ndarray:
        """The map with the robot's path, the robot (with its heading) and the visitors."""
        import cv2

        img = self.base.copy()
        if len(path) > 1:
            pts = np.array([self.to_px(p) for p in np.asarray(path)[:, :2]], np.int32)
            cv2.polylines(img, [pts], False, (0, 140, 0), 2, cv2.LINE_AA)
        for v in np.asarray(visitors).reshape(-1, 3)[:, :2]:
            cv2.circle(img, self.to_px(v), 5, (120, 60, 160), -1, cv2.LINE_AA)
        c = self.to_px((pose.x_m, pose.y_m))
        tip = self.to_px(
            (pose.x_m + 0.8 * math.cos(pose.theta_rad), pose.y_m + 0.8 * math.sin(pose.theta_rad))
        )
        cv2.circle(img, c, 7, (0, 0, 0), 2, cv2.LINE_AA)
        cv2.line(img, c, tip, (0, 0, 0), 2, cv2.LINE_AA)
        return img


def field_panel(
    activity: np.ndarray,
    heading_deg: float,
    history_deg: np.ndarray,
    *,
    width_px: int = 320,
    height_px: int = 240,
) -> np.ndarray:
    """The heading field (activity over -180..180 deg, robot heading marked) above the
    heading over time (most recent on the right), as one RGB panel."""
    import cv2

    img = np.full((height_px, width_px, 3), 255, np.uint8)
    top = height_px // 2
    act = np.clip(np.asarray(activity, float), 0.0, 1.0)
    if act.size:
        xs = np.linspace(4, width_px - 4, act.size)
        ys = top - 8 - act * (top - 20)
        cv2.polylines(
            img, [np.stack([xs, ys], 1).astype(np.int32)], False, (200, 60, 0), 2, cv2.LINE_AA
        )
    hx = int(4 + (heading_deg + 180.0) / 360.0 * (width_px - 8))
    cv2.line(img, (hx, 10), (hx, top - 4), (0, 150, 200), 1, cv2.LINE_AA)
    cv2.putText(
        img, "heading field", (6, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (60, 60, 60), 1, cv2.LINE_AA
    )
    cv2.line(img, (0, top), (width_px, top), (200, 200, 200), 1)
    h = np.asarray(history_deg, float)
    if h.size > 1:
        xs = np.linspace(4, width_px - 4, h.size)
        ys = height_px - 6 - (h + 180.0) / 360.0 * (height_px - top - 16)
        for x, y in zip(xs.astype(int), ys.astype(int), strict=True):
            img[max(y - 1, 0) : y + 1, max(x - 1, 0) : x + 1] = (0, 150, 200)
    cv2.putText(
        img,
        "heading over time",
        (6, top + 14),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.4,
        (60, 60, 60),
        1,
        cv2.LINE_AA,
    )
    return img


def fit_height(img: np.ndarray, height_px: int) -> np.ndarray:
    """``img`` scaled to ``height_px`` rows (aspect kept)."""
    import cv2

    if img.shape[0] == height_px:
        return img
    w = max(1, int(round(img.shape[1] * height_px / img.shape[0])))
    return cv2.resize(img, (w, height_px), interpolation=cv2.INTER_AREA)


def encode_jpeg(rgb: np.ndarray, *, quality: int = 80) -> bytes:
    """JPEG bytes of an RGB (or gray) uint8 image."""
    import cv2

    bgr = rgb[..., ::-1] if rgb.ndim == 3 else rgb
    ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(bgr), [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:  # pragma: no cover - OpenCV always encodes uint8 images
        raise ValueError("JPEG encoding failed")
    return buf.tobytes()


def encode_png(rgb: np.ndarray) -> bytes:
    """PNG bytes of an RGB uint8 image."""
    import cv2

    ok, buf = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]))
    if not ok:  # pragma: no cover
        raise ValueError("PNG encoding failed")
    return buf.tobytes()
