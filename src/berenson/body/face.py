"""The simulated head: draws Berenson's face from its nine servo positions."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from berenson.body.head import DOFS


def _norm(us: float) -> float:
    """Pulse -> [-1, 1] around the 1500 us centre (600 us = full travel)."""
    return float(np.clip((us - 1500.0) / 600.0, -1.0, 1.0))


def draw_face(servo_us: Mapping[str, float], *, size_px: int = 160) -> np.ndarray:
    """An (size, size, 3) uint8 RGB drawing of the face for DoF name -> pulse (us).

    Brows tilt with their inner/outer servos, the mouth corners and jaw shape the mouth,
    the eyes tilt moves the pupils and the head tilt rotates the whole face.
    """
    import cv2

    missing = [d for d in DOFS if d not in servo_us]
    if missing:
        raise ValueError(f"servo_us lacks {', '.join(missing)}")
    s = size_px
    img = np.full((s, s, 3), 255, np.uint8)
    c = s / 2
    cv2.ellipse(
        img,
        (int(c), int(c)),
        (int(0.4 * s), int(0.46 * s)),
        0,
        0,
        360,
        (236, 214, 190),
        -1,
        cv2.LINE_AA,
    )
    eye_y = 0.42 * s
    eyes_dy = -_norm(servo_us["eyes_tilt"]) * 0.04 * s
    for side in (-1, 1):
        ex = c + side * 0.17 * s
        cv2.ellipse(
            img,
            (int(ex), int(eye_y)),
            (int(0.08 * s), int(0.05 * s)),
            0,
            0,
            360,
            (255, 255, 255),
            -1,
            cv2.LINE_AA,
        )
        cv2.circle(
            img,
            (int(ex), int(eye_y + eyes_dy)),
            max(2, int(0.03 * s)),
            (40, 30, 20),
            -1,
            cv2.LINE_AA,
        )
        name = "left" if side < 0 else "right"
        inner = _norm(servo_us[f"brow_{name}_inner"])
        outer = _norm(servo_us[f"brow_{name}_outer"])
        base = eye_y - 0.1 * s
        p_in = (int(ex - side * 0.07 * s), int(base - inner * 0.06 * s))
        p_out = (int(ex + side * 0.09 * s), int(base - outer * 0.06 * s))
        cv2.line(img, p_in, p_out, (60, 40, 30), max(2, s // 40), cv2.LINE_AA)
    mouth_y = 0.7 * s
    left = (c - 0.15 * s, mouth_y - _norm(servo_us["mouth_left"]) * 0.06 * s)
    right = (c + 0.15 * s, mouth_y - _norm(servo_us["mouth_right"]) * 0.06 * s)
    jaw = max(_norm(servo_us["jaw"]), -0.2)
    smile = (_norm(servo_us["mouth_left"]) + _norm(servo_us["mouth_right"])) / 2
    upper_mid = (c, mouth_y + smile * 0.03 * s)
    lower_mid = (c, mouth_y + smile * 0.03 * s + (jaw + 0.2) * 0.12 * s)
    t = np.linspace(0, 1, 12)[:, None]

    def curve(a: tuple[float, float], m: tuple[float, float], b: tuple[float, float]) -> np.ndarray:
        pa, pm, pb = map(np.array, (a, m, b))
        return ((1 - t) ** 2 * pa + 2 * (1 - t) * t * (2 * pm - (pa + pb) / 2) + t**2 * pb).astype(
            np.int32
        )

    lips = np.vstack([curve(left, upper_mid, right), curve(right, lower_mid, left)])
    cv2.fillPoly(img, [lips], (150, 40, 50), cv2.LINE_AA)
    tilt_deg = _norm(servo_us["head_tilt"]) * 12.0
    if abs(tilt_deg) > 1e-6:
        m = cv2.getRotationMatrix2D((c, c), tilt_deg, 1.0)
        img = cv2.warpAffine(img, m, (s, s), borderValue=(255, 255, 255))
    return img


def face_strip(faces: list[np.ndarray]) -> np.ndarray:
    """Faces side by side (for the report)."""
    if not faces:
        raise ValueError("no faces")
    return np.concatenate(faces, axis=1)


def mouth_curvature(servo_us: Mapping[str, float]) -> float:
    """Mean mouth-corner lift in [-1, 1] (positive = smile); used by tests and the report."""
    return (_norm(servo_us["mouth_left"]) + _norm(servo_us["mouth_right"])) / 2
