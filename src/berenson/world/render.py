"""Pictures for people: the top-down museum map (as an RGB array and as PNG).

Walls, rooms, artworks with their names, obstacles, the route, the robot and its field of
view, the visitors and the trajectory, drawn with OpenCV (fast enough to draw every step).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np

from berenson.body.robot import Pose
from berenson.world.geometry import ray_segments
from berenson.world.museum import Museum

_WALL = (40, 40, 40)
_ART = (200, 60, 30)
_OBJ = (150, 40, 160)
_ROBOT = (20, 110, 220)
_FOV = (150, 200, 255)
_PERSON = (40, 150, 60)
_TRAJ = (230, 140, 20)
_ROUTE = (170, 170, 170)


def draw_map(
    museum: Museum,
    *,
    pose: Pose | None = None,
    visitors: np.ndarray | None = None,
    trajectory: np.ndarray | None = None,
    fov_deg: float = 60.0,
    px_per_m: float = 20.0,
    labels: bool = True,
    route: bool = True,
    highlight: Sequence[str] = (),
) -> np.ndarray:
    """The top-down map as an (H, W, 3) uint8 RGB array (north up, +x to the right).

    ``visitors`` is ``(V, 2+)`` positions (radius in column 2 if present); ``trajectory`` is
    ``(T, 2+)``; ``highlight`` lists artwork ids drawn thicker (for example those in view).
    """
    import cv2

    margin = 20
    lo = museum.outline.min(axis=0)
    hi = museum.outline.max(axis=0)
    W = int(math.ceil((hi[0] - lo[0]) * px_per_m)) + 2 * margin
    H = int(math.ceil((hi[1] - lo[1]) * px_per_m)) + 2 * margin
    img = np.full((H, W, 3), 250, dtype=np.uint8)
    sh = 4  # sub-pixel bits for cv2 drawing

    def to_px(xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        px = np.empty_like(xy)
        px[:, 0] = margin + (xy[:, 0] - lo[0]) * px_per_m
        px[:, 1] = H - margin - (xy[:, 1] - lo[1]) * px_per_m
        return np.round(px * (1 << sh)).astype(np.int32)

    for room in museum.rooms:
        shade = int(np.clip(235 + 12 * (room.light - 1.0), 200, 250))
        cv2.fillPoly(img, [to_px(room.polygon)], (shade, shade, shade - 8), cv2.LINE_AA, sh)
    cv2.polylines(img, [to_px(museum.outline)], True, _WALL, 1, cv2.LINE_AA, sh)
    if route and len(museum.route):
        cv2.polylines(img, [to_px(museum.route)], True, _ROUTE, 1, cv2.LINE_AA, sh)
    for o in museum.obstacles:
        cv2.fillPoly(img, [to_px(o.polygon)], (120, 120, 120), cv2.LINE_AA, sh)
    for w in museum.walls:
        a, b = to_px(w[:2])[0], to_px(w[2:])[0]
        cv2.line(img, tuple(a), tuple(b), _WALL, 3, cv2.LINE_AA, sh)
    if trajectory is not None and len(trajectory) > 1:
        cv2.polylines(img, [to_px(np.asarray(trajectory)[:, :2])], False, _TRAJ, 2, cv2.LINE_AA, sh)
    for a in museum.artworks:
        thick = 5 if a.id in highlight else 3
        colour = _ART if a.kind == "painting" else _OBJ
        if a.footprint is not None:
            cv2.fillPoly(img, [to_px(a.footprint)], (210, 190, 215), cv2.LINE_AA, sh)
        p1, p2 = to_px(a.face[:2])[0], to_px(a.face[2:])[0]
        cv2.line(img, tuple(p1), tuple(p2), colour, thick, cv2.LINE_AA, sh)
        if labels:
            anchor = a.centre_xy + 0.6 * a.normal
            x, y = (to_px(anchor)[0] >> sh).tolist()
            text = a.name[:22]
            (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, 0.33, 1)
            x = int(np.clip(x - tw // 2, 1, W - tw - 1))
            y = int(np.clip(y + th // 2, th + 1, H - 2))
            cv2.putText(img, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, 0.33, colour, 1, cv2.LINE_AA)
    if visitors is not None:
        vis = np.atleast_2d(np.asarray(visitors, dtype=np.float64))
        for v in vis:
            rad = v[2] if len(v) > 2 else 0.25
            c = to_px(v[:2])[0]
            cv2.circle(img, tuple(c), int(rad * px_per_m * (1 << sh)), _PERSON, -1, cv2.LINE_AA, sh)
    if pose is not None:
        c = np.array([pose.x_m, pose.y_m])
        half = math.radians(fov_deg) / 2
        angs = pose.theta_rad + np.linspace(-half, half, 31)
        dirs = np.stack([np.cos(angs), np.sin(angs)], axis=1)
        t, _, _ = ray_segments(c[None, :], dirs, museum.walls)
        reach = np.minimum(np.where(np.isfinite(t), t, 8.0), 8.0)  # the view stops at walls
        wedge = np.vstack([c, c + reach[:, None] * dirs])
        overlay = img.copy()
        cv2.fillPoly(overlay, [to_px(wedge)], _FOV, cv2.LINE_AA, sh)
        img[:] = (0.6 * img + 0.4 * overlay).astype(np.uint8)
        cv2.circle(
            img, tuple(to_px(c)[0]), int(0.3 * px_per_m * (1 << sh)), _ROBOT, -1, cv2.LINE_AA, sh
        )
        tip = c + 0.45 * np.array([math.cos(pose.theta_rad), math.sin(pose.theta_rad)])
        cv2.line(img, tuple(to_px(c)[0]), tuple(to_px(tip)[0]), (255, 255, 255), 2, cv2.LINE_AA, sh)
    return img


def save_map(path: str | os.PathLike[str], image_rgb: np.ndarray) -> None:
    """Write an RGB map array as PNG (atomically)."""
    from berenson.io import write_image

    write_image(path, np.ascontiguousarray(image_rgb[..., ::-1]))
