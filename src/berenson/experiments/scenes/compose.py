"""Low-level compositing: object masks, pasting, walls seen in perspective, camera effects."""

from __future__ import annotations

import math

import cv2
import numpy as np

from berenson._rng import RngLike, as_generator

# ----------------------------------------------------------------------------- low level


def object_mask(obj: np.ndarray, *, threshold: float = 12.0) -> np.ndarray:
    """Soft mask (float32 in [0, 1]) of an object photographed on a dark uniform background.

    The background level is the median of the image border; pixels more than ``threshold``
    grey levels above it are object, holes are filled, specks removed, edges softened.
    """
    img = np.asarray(obj)
    if img.ndim != 2 or img.size == 0:
        raise ValueError("object_mask: expected a non-empty 2-D grey image")
    img = img.astype(np.float32)
    border = np.concatenate([img[0], img[-1], img[:, 0], img[:, -1]])
    level = float(np.median(border))
    hard = (cv2.GaussianBlur(img, (0, 0), 1.0) > level + threshold).astype(np.uint8)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
    hard = cv2.morphologyEx(hard, cv2.MORPH_CLOSE, kernel)
    # fill holes: what the border's flood fill cannot reach is inside the object
    h, w = hard.shape
    flood = np.pad(hard, 1).copy()
    ff_mask = np.zeros((h + 4, w + 4), np.uint8)
    cv2.floodFill(flood, ff_mask, (0, 0), 2)
    hard = (flood[1:-1, 1:-1] != 2).astype(np.uint8)
    n, lab, stats, _ = cv2.connectedComponentsWithStats(hard, connectivity=8)
    if n > 1:
        areas = stats[1:, cv2.CC_STAT_AREA]
        keep = np.zeros(n, bool)
        keep[1:] = areas >= max(20, 0.05 * areas.max())
        hard = keep[lab].astype(np.uint8)
    # the pre-blur and closing grow the mask by about a pixel: shrink it back so that no
    # dark rim of the photographic background is pasted with the object
    hard = cv2.erode(hard, np.ones((3, 3), np.uint8))
    return cv2.GaussianBlur(hard.astype(np.float32), (0, 0), 0.7)


def mask_centroid(mask: np.ndarray) -> tuple[float, float]:
    """Centre of mass ``(x, y)`` of a mask, in pixel coordinates (pixel centres at integers)."""
    m = np.asarray(mask, dtype=np.float64)
    total = m.sum()
    if not total > 0:
        raise ValueError("mask_centroid: empty mask")
    ys, xs = np.indices(m.shape)
    return float((m * xs).sum() / total), float((m * ys).sum() / total)


def compose_scene(
    background: np.ndarray,
    obj: np.ndarray,
    mask: np.ndarray,
    *,
    centre_px: tuple[float, float],
    scale: float = 1.0,
    angle_deg: float = 0.0,
    anchor_px: tuple[float, float] | None = None,
) -> tuple[np.ndarray, tuple[float, float]]:
    """Paste ``obj`` (through ``mask``) on ``background`` with its centre at ``centre_px``.

    Parameters
    ----------
    background : 2-D array, the scene (any size); not modified.
    obj, mask : 2-D arrays of one shape: the object's grey image and its opacity in [0, 1].
    centre_px : where the object's centre lands, ``(x, y)`` in background pixels.
    scale, angle_deg : zoom and in-plane rotation (counter-clockwise) about the centre.
    anchor_px : the object's centre in ``obj`` pixels; default the mask's centroid.

    Returns
    -------
    image : float32 array, the shape of ``background``.
    centre : ``(x, y)`` of the object's centre in the image (the mask centroid lands there).
    """
    bg = np.asarray(background, dtype=np.float32)
    ob = np.asarray(obj, dtype=np.float32)
    mk = np.asarray(mask, dtype=np.float32)
    if bg.ndim != 2 or ob.ndim != 2 or ob.shape != mk.shape:
        raise ValueError("compose_scene: background, obj and mask must be 2-D; obj and mask alike")
    if not scale > 0:
        raise ValueError(f"compose_scene: scale must be > 0, got {scale}")
    ax, ay = mask_centroid(mk) if anchor_px is None else anchor_px
    rot = cv2.getRotationMatrix2D((float(ax), float(ay)), float(angle_deg), float(scale))
    rot[0, 2] += centre_px[0] - ax
    rot[1, 2] += centre_px[1] - ay
    h, w = bg.shape
    if scale < 0.8:  # anti-alias before shrinking
        sd = 0.45 / scale
        ob = cv2.GaussianBlur(ob * mk, (0, 0), sd)
        mk = cv2.GaussianBlur(mk, (0, 0), sd)
        ob = np.divide(ob, mk, out=np.zeros_like(ob), where=mk > 1e-6)
    # premultiplied alpha: interpolation at the edges then mixes colour and opacity alike
    warped = cv2.warpAffine(ob * mk, rot, (w, h), flags=cv2.INTER_LINEAR, borderValue=0.0)
    alpha = cv2.warpAffine(mk, rot, (w, h), flags=cv2.INTER_LINEAR, borderValue=0.0)
    np.clip(alpha, 0.0, 1.0, out=alpha)
    image = bg * (1.0 - alpha) + warped
    return image, (float(centre_px[0]), float(centre_px[1]))


def frame_painting(painting: np.ndarray, *, frame_px: int, frame_level: float = 60.0) -> np.ndarray:
    """The painting with a frame ``frame_px`` wide around it (a bevelled grey border)."""
    p = np.asarray(painting, dtype=np.float32)
    if frame_px <= 0:
        return p
    out = cv2.copyMakeBorder(
        p, frame_px, frame_px, frame_px, frame_px, cv2.BORDER_CONSTANT, value=float(frame_level)
    )
    # bevel: a lighter inner edge and a darker outer edge make frames look like frames
    b = max(1, frame_px // 4)
    h, w = out.shape
    hi, lo = min(255.0, frame_level + 50.0), max(0.0, frame_level - 35.0)
    out[frame_px - b : frame_px, frame_px - b : w - frame_px + b] = hi
    out[h - frame_px : h - frame_px + b, frame_px - b : w - frame_px + b] = hi
    out[frame_px - b : h - frame_px + b, frame_px - b : frame_px] = hi
    out[frame_px - b : h - frame_px + b, w - frame_px : w - frame_px + b] = hi
    out[:b, :] = lo
    out[-b:, :] = lo
    out[:, :b] = lo
    out[:, -b:] = lo
    out[frame_px:-frame_px, frame_px:-frame_px] = p
    return out


def paste_on_wall(
    wall: np.ndarray,
    painting: np.ndarray,
    *,
    centre_px: tuple[float, float],
    width_px: float,
    frame_px: int = 0,
    frame_level: float = 60.0,
) -> np.ndarray:
    """Hang ``painting`` (longest side ``width_px``, plus frame) on a wall image, in place.

    Returns the wall (the same array, float32 expected).
    """
    p = np.asarray(painting, dtype=np.float32)
    s = width_px / max(p.shape)
    size = (max(2, round(p.shape[1] * s)), max(2, round(p.shape[0] * s)))
    interp = cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR
    framed = frame_painting(
        cv2.resize(p, size, interpolation=interp), frame_px=frame_px, frame_level=frame_level
    )
    fh, fw = framed.shape
    x0 = round(centre_px[0] - (fw - 1) / 2)
    y0 = round(centre_px[1] - (fh - 1) / 2)
    H, W = wall.shape
    xa, ya, xb, yb = max(0, x0), max(0, y0), min(W, x0 + fw), min(H, y0 + fh)
    if xa < xb and ya < yb:
        wall[ya:yb, xa:xb] = framed[ya - y0 : yb - y0, xa - x0 : xb - x0]
    return wall


def wall_homography(
    *,
    target_px: tuple[float, float],
    distance_m: float,
    yaw_deg: float,
    centre_px: tuple[float, float],
    px_per_m: float,
    focal_px: float,
    size_px: tuple[int, int],
) -> np.ndarray:
    """Homography from wall-image pixels to camera pixels (pinhole camera, no roll or pitch).

    The wall point ``target_px`` is seen at ``centre_px``, ``distance_m`` away; the wall's
    normal makes ``yaw_deg`` with the optical axis.
    """
    w, h = size_px
    cx, cy = w / 2, h / 2
    ray = np.array([(centre_px[0] - cx) / focal_px, (centre_px[1] - cy) / focal_px, 1.0])
    c = distance_m * ray / np.linalg.norm(ray)
    psi = math.radians(yaw_deg)
    e_x = np.array([math.cos(psi), 0.0, math.sin(psi)])
    e_y = np.array([0.0, 1.0, 0.0])
    k = np.array([[focal_px, 0, cx], [0, focal_px, cy], [0, 0, 1.0]])
    to_m = np.array(
        [
            [1 / px_per_m, 0, -target_px[0] / px_per_m],
            [0, 1 / px_per_m, -target_px[1] / px_per_m],
            [0, 0, 1.0],
        ]
    )
    return k @ np.column_stack([e_x, e_y, c]) @ to_m


def _project(hom: np.ndarray, pts: np.ndarray) -> np.ndarray:
    p = np.column_stack([pts, np.ones(len(pts))]) @ hom.T
    return p[:, :2] / p[:, 2:3]


def view_wall(
    wall: np.ndarray,
    *,
    target_px: tuple[float, float],
    distance_m: float,
    yaw_deg: float,
    centre_px: tuple[float, float] | None = None,
    px_per_m: float = 160.0,
    fov_deg: float = 60.0,
    size_px: tuple[int, int] = (320, 240),
) -> tuple[np.ndarray, tuple[float, float]]:
    """What the camera sees of a wall image, with wall point ``target_px`` at ``centre_px``.

    Returns the float32 view (``size_px`` = (width, height)) and the projected target.
    """
    w, h = size_px
    if centre_px is None:
        centre_px = (w / 2, h / 2)
    if not abs(yaw_deg) < 90 - fov_deg / 2:
        raise ValueError(f"view_wall: |yaw_deg| must be < {90 - fov_deg / 2}, got {yaw_deg}")
    focal = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    hom = wall_homography(
        target_px=target_px,
        distance_m=distance_m,
        yaw_deg=yaw_deg,
        centre_px=centre_px,
        px_per_m=px_per_m,
        focal_px=focal,
        size_px=size_px,
    )
    src = np.asarray(wall, dtype=np.float32)
    zoom = focal / (px_per_m * distance_m)  # view pixels per wall pixel near the target
    if zoom < 0.8:
        src = cv2.GaussianBlur(src, (0, 0), 0.45 / zoom)
    view = cv2.warpPerspective(
        src, hom, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT_101
    )
    cx, cy = _project(hom, np.array([target_px], dtype=np.float64))[0]
    return view, (float(cx), float(cy))


def hang_painting(
    wall: np.ndarray,
    painting: np.ndarray,
    *,
    distance_m: float,
    yaw_deg: float,
    centre_px: tuple[float, float] | None = None,
    width_m: float = 0.8,
    frame_m: float = 0.05,
    frame_level: float = 60.0,
    px_per_m: float = 160.0,
    fov_deg: float = 60.0,
    size_px: tuple[int, int] = (320, 240),
) -> tuple[np.ndarray, tuple[float, float]]:
    """Hang a framed painting at the middle of a wall image and photograph it.

    Parameters
    ----------
    wall : 2-D wall texture seen face-on, ``px_per_m`` pixels per metre (not modified).
    painting : 2-D grey image; its longest side becomes ``width_m`` metres.
    distance_m, yaw_deg : camera to painting centre, and the angle between the wall's normal
        and the optical axis (perspective: the far side shrinks).
    centre_px : where the painting's centre appears, default the image centre.

    Returns
    -------
    image : float32 view, ``size_px`` = (width, height).
    centre : ``(x, y)`` of the painting's centre in the view.
    """
    canvas = np.array(wall, dtype=np.float32)
    if canvas.ndim != 2:
        raise ValueError("hang_painting: wall must be a 2-D grey image")
    target = ((canvas.shape[1] - 1) / 2, (canvas.shape[0] - 1) / 2)
    paste_on_wall(
        canvas,
        painting,
        centre_px=target,
        width_px=width_m * px_per_m,
        frame_px=round(frame_m * px_per_m),
        frame_level=frame_level,
    )
    return view_wall(
        canvas,
        target_px=target,
        distance_m=distance_m,
        yaw_deg=yaw_deg,
        centre_px=centre_px,
        px_per_m=px_per_m,
        fov_deg=fov_deg,
        size_px=size_px,
    )


def camera_effects(
    image: np.ndarray,
    *,
    rng: RngLike = None,
    gain: float = 1.0,
    gamma: float = 1.0,
    gradient: float = 0.0,
    gradient_angle_deg: float = 0.0,
    blur_sd_px: float = 0.0,
    noise_sd: float = 0.0,
) -> np.ndarray:
    """Lighting and sensor: gain, gamma, a linear illumination gradient, blur, noise -> uint8.

    ``gradient`` is the relative illumination change from one side of the frame to the other,
    along ``gradient_angle_deg``.
    """
    gen = as_generator(rng)
    img = np.asarray(image, dtype=np.float32)
    h, w = img.shape
    out = np.clip(img, 0.0, 255.0)
    if gamma != 1.0:
        out = 255.0 * np.power(out / 255.0, gamma)
    out = out * gain
    if gradient:
        a = math.radians(gradient_angle_deg)
        tx = (np.arange(w, dtype=np.float32) - w / 2) * (math.cos(a) / max(w, h))
        ty = (np.arange(h, dtype=np.float32) - h / 2) * (math.sin(a) / max(w, h))
        out = out * (1.0 + gradient * (ty[:, None] + tx[None, :]))
    if blur_sd_px > 0.05:
        out = cv2.GaussianBlur(out, (0, 0), blur_sd_px)
    if noise_sd > 0:
        out = out + gen.normal(0.0, noise_sd, size=out.shape).astype(np.float32)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)
