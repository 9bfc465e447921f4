"""Scene builder: recognition benchmarks in the seeds' protocol (objects seen among others).

The seeds test Berenson on 13 objects, 10 learning images and 100 test images each: the
teacher centres the object when learning; test views differ in angle, position and scale, among
other objects. This module builds such benchmarks from real images and writes them in the
project's CSV format (``image,label,x,y,object``), so that ``berenson learn/test/eval`` and the
reproduction can run on them. See ``docs/scenes.md`` for the choices.

Kinds
-----
``coil``
    COIL-100 objects (``objN__ANGLE.png``) pasted on cluttered table-top scenes (textures from
    scikit-image's bundled images plus other COIL objects as distractors).
``paintings``
    Paintings (a folder of images, by default the shared AIC set) hung on a museum wall between
    other framed paintings and wall labels, seen from several distances and yaw angles.
``builtin``
    As ``paintings``, with scikit-image's bundled images as the artworks: needs no shared data.
``folder``
    As ``paintings``, with any folder of images as the artworks.
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field, fields
from functools import cache
from pathlib import Path

import cv2
import numpy as np

from berenson import __version__
from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.io import is_image_path, read_image, write_image, write_json, write_text

KINDS = ("coil", "paintings", "builtin", "folder")
LABELS = ("positive", "negative", "neutral", "surprise")
FORMAT_VERSION = 1
CSV_HEADER = ("image", "label", "x", "y", "object")

# scikit-image images that ship with the package (no download): artworks for ``builtin``.
BUILTIN_ARTWORKS = (
    "astronaut",
    "camera",
    "coffee",
    "chelsea",
    "rocket",
    "coins",
    "moon",
    "page",
    "text",
    "horse",
    "hubble_deep_field",
    "immunohistochemistry",
    "clock",
    "retina",
    "cell",
    "microaneurysms",
    "shepp_logan_phantom",
    "colorwheel",
    "logo",
    "stereo_motorcycle",
    "checkerboard",
)
BUILTIN_TEXTURES = ("brick", "gravel", "grass")

_COIL_RE = re.compile(r"^obj(\d+)__(\d+)\.png$", re.IGNORECASE)

Range = tuple[float, float]


def _check_range(name: str, value: Sequence[float], *, lo: float | None = None) -> None:
    if len(value) != 2 or not all(math.isfinite(float(v)) for v in value):
        raise ValueError(f"{name}: expected two finite numbers (low, high), got {value!r}")
    if value[0] > value[1]:
        raise ValueError(f"{name}: low {value[0]} is above high {value[1]}")
    if lo is not None and value[0] < lo:
        raise ValueError(f"{name}: must be >= {lo}, got {value!r}")


@dataclass(frozen=True)
class SceneParams:
    """How scenes look: geometry, clutter and camera effects (defaults: see docs/scenes.md).

    Ranges are ``(low, high)`` drawn uniformly per image.
    """

    width_px: int = 320
    height_px: int = 240
    # --- coil: table-top scenes
    coil_frame_px: int = 128  # COIL frames are resampled to this size (some are 32 px)
    learn_scale: float = 1.0  # size of the COIL frame in the view when learning (x coil_frame_px)
    test_scale: Range = (0.85, 1.15)  # relative to learn_scale
    learn_arc_deg: float = 90.0  # learning views spread evenly over this arc of object rotation
    test_arc_margin_deg: float = 20.0  # test views: learning arc widened by this on each side
    test_y_offset_px: float = 40.0  # test centres at most this far above/below the centre row
    distractors: tuple[int, int] = (2, 4)  # other COIL objects per image
    distractor_scale: Range = (0.6, 1.0)
    max_overlap: float = 0.15  # of the target's box a distractor may cover
    # True: an object keeps its place (backdrop, table, neighbours) in every view, seen by a
    # camera that orbits the object by the view's turn of angle (parallax); False: new
    # clutter in each view
    same_place: bool = False
    place_backdrop_depth: float = 1.0  # backdrop behind the object, in camera distances
    place_neighbour_depth: Range = (-0.2, 0.4)  # neighbours behind (+) or before the object
    mask_threshold: float = 12.0  # grey levels above the COIL background level
    # --- paintings: museum walls
    fov_deg: float = 60.0  # horizontal field of view of the camera (seeds: 60 degrees)
    painting_size_m: Range = (0.7, 1.0)  # longest side of a painting
    learn_distance_m: Range = (1.8, 2.2)
    test_distance_m: Range = (1.6, 2.6)
    learn_yaw_deg: float = 10.0  # max |yaw| when learning
    test_yaw_deg: float = 35.0  # max |yaw| when testing
    neighbour_gap_m: Range = (0.3, 0.7)
    neighbours_per_side: tuple[int, int] = (1, 2)
    frame_m: Range = (0.03, 0.08)
    px_per_m: float = 160.0  # resolution of the wall plane
    # True (the seeds' museum: test images recorded where the artworks hang): a painting keeps
    # its wall and neighbours in every view; False: a new wall and neighbours in each view
    same_hanging: bool = True
    # --- camera effects
    learn_jitter_px: float = 0.0  # teacher's centring error (0: exactly centred)
    learn_noise_sd: float = 2.0
    learn_gain: Range = (0.95, 1.05)
    test_noise_sd: Range = (2.0, 6.0)
    test_gain: Range = (0.75, 1.25)
    test_gamma: Range = (0.8, 1.25)
    test_gradient: float = 0.25  # max relative illumination change across the frame
    test_blur_sd_px: Range = (0.0, 1.0)
    # --- museum test views only: varnish glare and visitors walking in front
    glare_prob: float = 0.3
    glare_level: Range = (40.0, 110.0)  # grey levels added at the glare's peak
    occluder_prob: float = 0.25
    occluder_cover: Range = (0.1, 0.35)  # fraction of the painting's width hidden

    def __post_init__(self) -> None:
        for name in ("width_px", "height_px", "coil_frame_px"):
            if not 16 <= int(getattr(self, name)) <= 4096:
                raise ValueError(f"{name}: must be in 16..4096, got {getattr(self, name)}")
        if not self.px_per_m <= 2000:  # the wall plane is drawn at this resolution
            raise ValueError(f"px_per_m: must be <= 2000, got {self.px_per_m}")
        for name in ("learn_scale", "fov_deg", "px_per_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        if not self.fov_deg < 150:
            raise ValueError(f"fov_deg: must be < 150, got {self.fov_deg}")
        for name in (
            "learn_arc_deg",
            "test_arc_margin_deg",
            "test_y_offset_px",
            "learn_jitter_px",
            "learn_noise_sd",
            "test_gradient",
            "mask_threshold",
        ):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)}")
        if self.learn_arc_deg > 360:
            raise ValueError(f"learn_arc_deg: must be <= 360, got {self.learn_arc_deg}")
        if not self.place_backdrop_depth >= 0:
            raise ValueError(f"place_backdrop_depth: must be >= 0, got {self.place_backdrop_depth}")
        _check_range("place_neighbour_depth", self.place_neighbour_depth, lo=-0.5)
        if not 0 <= self.max_overlap <= 1:
            raise ValueError(f"max_overlap: must be in [0, 1], got {self.max_overlap}")
        for name in ("glare_prob", "occluder_prob"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"{name}: must be in [0, 1], got {getattr(self, name)}")
        _check_range("glare_level", self.glare_level, lo=0)
        _check_range("occluder_cover", self.occluder_cover, lo=0)
        if self.occluder_cover[1] > 1:
            raise ValueError(f"occluder_cover: must be <= 1, got {self.occluder_cover}")
        if self.test_gradient >= 1:
            raise ValueError(f"test_gradient: must be < 1, got {self.test_gradient}")
        for name in ("learn_yaw_deg", "test_yaw_deg"):
            if not 0 <= getattr(self, name) < 55:
                raise ValueError(f"{name}: must be in [0, 55) degrees, got {getattr(self, name)}")
        for name in (
            "test_scale",
            "distractor_scale",
            "painting_size_m",
            "test_gain",
            "learn_gain",
        ):
            _check_range(name, getattr(self, name), lo=1e-3)
        for name in ("learn_distance_m", "test_distance_m"):
            _check_range(name, getattr(self, name), lo=0.3)
        for name in ("test_gamma",):
            _check_range(name, getattr(self, name), lo=0.1)
        for name in (
            "neighbour_gap_m",
            "frame_m",
            "test_noise_sd",
            "test_blur_sd_px",
            "distractors",
            "neighbours_per_side",
        ):
            _check_range(name, getattr(self, name), lo=0)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> SceneParams:
        """Parameters from a mapping, e.g. the ``params`` of a ``scenes.json`` (lists -> ranges)."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ValueError(f"{unknown[0]}: not a scene parameter")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})  # type: ignore[arg-type]

    @property
    def focal_px(self) -> float:
        """Focal length in pixels of the pinhole camera (from the field of view)."""
        return (self.width_px / 2) / math.tan(math.radians(self.fov_deg) / 2)


@dataclass(frozen=True)
class SceneObject:
    """One object of a benchmark: its name (the CSV ``object`` column), label and source."""

    name: str
    label: str
    source: str


@dataclass(frozen=True)
class SceneSet:
    """What :func:`build_scenes` wrote: the CSVs, the description and the objects."""

    out_dir: Path
    learn_csv: Path
    test_csv: Path
    json_path: Path
    objects: tuple[SceneObject, ...]
    n_learn: int
    n_test: int
    labels: tuple[str, ...] = field(default=LABELS)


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


# ----------------------------------------------------------------------------- sources


def _to_gray_u8(x: np.ndarray) -> np.ndarray:
    a = np.asarray(x)
    if a.dtype == bool:
        a = a.astype(np.uint8) * 255
    elif a.dtype.kind == "f":
        a = np.clip(a * (255.0 if a.max() <= 1.0 else 1.0), 0, 255).astype(np.uint8)
    a = a.astype(np.uint8)
    if a.ndim == 3:
        a = cv2.cvtColor(a[..., :3], cv2.COLOR_RGB2GRAY)
    return np.ascontiguousarray(a)


@cache
def builtin_image(name: str) -> np.ndarray:
    """A scikit-image bundled image as uint8 grey (read-only; cached)."""
    import skimage.data

    if name not in BUILTIN_ARTWORKS + BUILTIN_TEXTURES:
        raise BerensonError(f"unknown built-in image {name!r}")
    x = getattr(skimage.data, name)()
    if isinstance(x, tuple):  # stereo_motorcycle: (left, right, disparity)
        x = x[0]
    g = _to_gray_u8(x)
    if name == "horse":  # a silhouette: give it a light ground
        g = 255 - g // 2
    g.setflags(write=False)
    return g


@dataclass(frozen=True)
class _Artwork:
    name: str
    source: str
    load: Callable[[], np.ndarray]


def _sanitize(stem: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_-]+", "_", stem).strip("_")
    return s or "image"


def _folder_artworks(folder: Path, option: str) -> list[_Artwork]:
    if not folder.exists():
        raise BerensonError(f"no such folder (given by {option})", path=folder)
    if not folder.is_dir():
        raise BerensonError(f"not a folder (given by {option})", path=folder)
    files = sorted(p for p in folder.iterdir() if p.is_file() and is_image_path(p))
    if not files:
        raise BerensonError("no images in this folder (.png, .jpg, ...)", path=folder)
    out, seen = [], set()
    for p in files:
        name = _sanitize(p.stem)
        if name in seen:
            name = f"{name}_{len(seen)}"
        seen.add(name)
        out.append(_Artwork(name, str(p), lambda p=p: read_image(p)))
    return out


def _builtin_artworks() -> list[_Artwork]:
    return [
        _Artwork(n, f"skimage.data.{n}", lambda n=n: builtin_image(n)) for n in BUILTIN_ARTWORKS
    ]


def _coil_objects(folder: Path) -> dict[str, dict[int, Path]]:
    if not folder.exists():
        raise BerensonError("no such folder (COIL-100 images, --source)", path=folder)
    if not folder.is_dir():
        raise BerensonError("not a folder (COIL-100 images, --source)", path=folder)
    objs: dict[int, dict[int, Path]] = {}
    for p in folder.iterdir():
        m = _COIL_RE.match(p.name)
        if m and p.is_file():
            objs.setdefault(int(m.group(1)), {})[int(m.group(2)) % 360] = p
    if not objs:
        raise BerensonError("no COIL-100 images (objN__ANGLE.png) in this folder", path=folder)
    return {f"obj{k}": objs[k] for k in sorted(objs)}


def _default_source(kind: str) -> Path:
    from berenson.paths import dev_data_dir

    return dev_data_dir() / ("coil-100" if kind == "coil" else "aic-paintings")


# ----------------------------------------------------------------------------- textures


def _plaster(rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
    h, w = shape
    # fine grain made at half resolution (four times fewer draws), then enlarged
    half = rng.normal(0, 1, (h // 2 + 1, w // 2 + 1)).astype(np.float32)
    fine = cv2.resize(cv2.GaussianBlur(half, (0, 0), 0.8), (w, h), interpolation=cv2.INTER_LINEAR)
    coarse = cv2.resize(
        rng.normal(0, 1, (h // 32 + 2, w // 32 + 2)).astype(np.float32),
        (w, h),
        interpolation=cv2.INTER_CUBIC,
    )
    t = 6.0 * fine / (fine.std() + 1e-6) + 10.0 * coarse / (coarse.std() + 1e-6)
    return t + float(rng.uniform(110, 200))


def _texture_from(
    img: np.ndarray,
    rng: np.random.Generator,
    shape: tuple[int, int],
    *,
    contrast: Range,
    zoom: Range,
) -> np.ndarray:
    """A random crop of ``img`` covering ``shape``, rescaled, with reduced contrast."""
    h, w = shape
    src = np.asarray(img, dtype=np.float32)
    z = float(rng.uniform(*zoom))
    s = max(h / src.shape[0], w / src.shape[1]) * z
    big = cv2.resize(
        src,
        (max(w, math.ceil(src.shape[1] * s)), max(h, math.ceil(src.shape[0] * s))),
        interpolation=cv2.INTER_LINEAR,
    )
    y0 = int(rng.integers(0, big.shape[0] - h + 1))
    x0 = int(rng.integers(0, big.shape[1] - w + 1))
    crop = big[y0 : y0 + h, x0 : x0 + w]
    if rng.random() < 0.5:
        crop = crop[:, ::-1]
    c = float(rng.uniform(*contrast))
    m = float(crop.mean())
    return (m + c * (crop - m)) * float(rng.uniform(0.8, 1.1))


def _tiled_texture(
    img: np.ndarray,
    rng: np.random.Generator,
    shape: tuple[int, int],
    *,
    tile_px: int,
    contrast: float,
) -> np.ndarray:
    h, w = shape
    src = np.asarray(img, dtype=np.float32)
    tile = cv2.resize(
        src, (tile_px, round(tile_px * src.shape[0] / src.shape[1])), interpolation=cv2.INTER_AREA
    )
    reps = (h // tile.shape[0] + 2, w // tile.shape[1] + 2)
    big = np.tile(tile, reps)
    y0 = int(rng.integers(0, tile.shape[0]))
    x0 = int(rng.integers(0, tile.shape[1]))
    t = big[y0 : y0 + h, x0 : x0 + w]
    m = float(t.mean())
    return m + contrast * (t - m) + float(rng.uniform(-20, 40))


class _WallBank:
    """A few large wall textures (plaster, brick, gravel), each made once, when first drawn."""

    def __init__(
        self, rng: np.random.Generator, shape: tuple[int, int], px_per_m: float, n: int = 6
    ) -> None:
        self.shape, self.ppm = shape, px_per_m
        self.rngs = rng.spawn(n)
        self.textures: list[np.ndarray | None] = [None] * n

    def texture(self, i: int) -> np.ndarray:
        t = self.textures[i]
        if t is None:
            h, w = self.shape
            big = (h + h // 4, w + w // 4)
            rng = self.rngs[i]
            kind = i % 3
            if kind == 0:
                t = _plaster(rng, big)
            else:
                name = "brick" if kind == 1 else "gravel"
                tile = round(float(rng.uniform(1.5, 2.5)) * self.ppm)
                t = _tiled_texture(
                    builtin_image(name),
                    rng,
                    big,
                    tile_px=tile,
                    contrast=float(rng.uniform(0.25, 0.5)),
                )
            t = (t - float(t.mean())).astype(np.float32)
            self.textures[i] = t
        return t


def _wall(rng: np.random.Generator, bank: _WallBank, shape: tuple[int, int]) -> np.ndarray:
    """A wall for one hanging: a random crop of a bank texture, its own brightness and contrast."""
    h, w = shape
    t = bank.texture(int(rng.integers(len(bank.textures))))
    y0 = int(rng.integers(0, t.shape[0] - h + 1))
    x0 = int(rng.integers(0, t.shape[1] - w + 1))
    crop = t[y0 : y0 + h, x0 : x0 + w]
    if rng.random() < 0.5:
        crop = crop[:, ::-1]
    return crop * float(rng.uniform(0.6, 1.3)) + float(rng.uniform(100, 200))


def _placard(rng: np.random.Generator, px_per_m: float) -> np.ndarray:
    w, h = round(0.16 * px_per_m), round(0.1 * px_per_m)
    card = np.full((h, w), int(rng.uniform(200, 240)), np.uint8)
    for i in range(3):
        n = int(rng.integers(3, 10))
        txt = "".join(chr(int(c)) for c in rng.integers(97, 123, size=n))
        y = round((i + 1) * h / 4) + 2
        cv2.putText(
            card, txt, (2, y), cv2.FONT_HERSHEY_PLAIN, 0.6 * px_per_m / 160, 30, 1, cv2.LINE_AA
        )
    return card.astype(np.float32)


# ----------------------------------------------------------------------------- builders


@dataclass
class _Shot:
    image: np.ndarray  # uint8
    centre: tuple[float, float]


@dataclass(frozen=True)
class _Place:
    """Where a COIL object stands (``same_place``), in the frame of its front view: the
    backdrop and the table top as canvases (the object at their centre, rows past ``edge``
    are table), the neighbours (name, angle, scale, dx, dy, depth, tilt; offsets and depth in
    pixels at the object's distance) and the object's front angle."""

    backdrop: np.ndarray
    table: np.ndarray
    edge: int
    others: tuple[tuple[str, int, float, float, float, float, float], ...]
    front_deg: float


class _CoilBuilder:
    """Table-top scenes: a COIL object among other COIL objects on a textured background."""

    def __init__(
        self, objects: dict[str, dict[int, Path]], targets: list[str], params: SceneParams
    ) -> None:
        self.objects = objects
        self.targets = targets
        self.pool = [o for o in objects if o not in set(targets)]
        self.p = params
        self._cache: dict[tuple[str, int], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._places: dict[str, _Place] = {}
        self.backgrounds = [
            builtin_image(n)
            for n in BUILTIN_ARTWORKS + BUILTIN_TEXTURES
            if n not in ("checkerboard", "colorwheel", "logo")
        ]

    def _view(self, name: str, angle: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(image, mask, box of the mask relative to its centroid: x0, y0, x1, y1)."""
        angles = self.objects[name]
        if angle not in angles:  # missing file: nearest available angle
            angle = min(angles, key=lambda a: (min(abs(a - angle), 360 - abs(a - angle)), a))
        key = (name, angle)
        if key not in self._cache:
            img = read_image(angles[angle])
            n = self.p.coil_frame_px
            if img.shape != (n, n):
                img = cv2.resize(
                    img,
                    (n, n),
                    interpolation=cv2.INTER_AREA if img.shape[0] > n else cv2.INTER_CUBIC,
                )
            mask = object_mask(img, threshold=self.p.mask_threshold)
            if mask.max() < 0.5:
                raise BerensonError(
                    "no object found in this COIL image (all background)", path=angles[angle]
                )
            cx, cy = mask_centroid(mask)
            ys, xs = np.nonzero(mask > 0.5)
            box = np.array([xs.min() - cx, ys.min() - cy, xs.max() - cx, ys.max() - cy])
            self._cache[key] = (img.astype(np.float32), mask, box)
        return self._cache[key]

    def front_angles(self, rng: np.random.Generator, n_learn: int) -> tuple[list[int], list[int]]:
        front = float(rng.integers(0, 72) * 5)
        arc = self.p.learn_arc_deg
        rel = np.linspace(-arc / 2, arc / 2, n_learn) if n_learn > 1 else np.zeros(1)
        learn = [int(round((front + r) / 5) * 5) % 360 for r in rel]
        half = arc / 2 + self.p.test_arc_margin_deg
        cand = [int(round((front + r) / 5) * 5) % 360 for r in np.arange(-half, half + 1e-9, 5.0)]
        test = sorted(set(cand) - set(learn)) or sorted(set(range(0, 360, 5)) - set(learn)) or learn
        return learn, test

    def _background(self, rng: np.random.Generator) -> np.ndarray:
        p = self.p
        shape = (p.height_px, p.width_px)
        bg = _texture_from(
            self.backgrounds[int(rng.integers(len(self.backgrounds)))],
            rng,
            shape,
            contrast=(0.35, 0.8),
            zoom=(1.0, 2.5),
        )
        # a table top: the lower part of the view is another surface
        edge = int(rng.uniform(0.55, 0.8) * p.height_px)
        table = _texture_from(
            self.backgrounds[int(rng.integers(len(self.backgrounds)))],
            rng,
            (p.height_px - edge, p.width_px),
            contrast=(0.2, 0.5),
            zoom=(1.5, 3.0),
        )
        bg[edge:] = table
        return bg

    def _shift_px(self, depth: float, turn_rad: float) -> float:
        """How far a surface ``depth`` camera distances behind the object slides in the view
        when the camera orbits the object by ``turn_rad`` (the object stays centred)."""
        return self.p.focal_px * depth / (1.0 + depth) * math.sin(turn_rad)

    def _canvas_shape(self) -> tuple[int, int]:
        p = self.p
        slack = math.ceil(self._shift_px(p.place_backdrop_depth, math.pi / 2)) + 2
        return 2 * p.height_px, 2 * (p.width_px + slack)

    def place(self, name: str, rng: np.random.Generator, front_deg: float = 0.0) -> _Place:
        """The object's place (``same_place``): made once from ``rng``, then kept."""
        if name not in self._places:
            p = self.p
            w, h = p.width_px, p.height_px
            shape = self._canvas_shape()
            backdrop = _texture_from(self.backgrounds[int(rng.integers(len(self.backgrounds)))],
                                     rng, shape, contrast=(0.35, 0.8), zoom=(1.0, 2.5))  # fmt: skip
            table = _texture_from(self.backgrounds[int(rng.integers(len(self.backgrounds)))],
                                  rng, shape, contrast=(0.2, 0.5), zoom=(1.5, 3.0))  # fmt: skip
            edge = int(h / 2 + rng.uniform(0.55, 0.8) * h)  # as in a view of the object centred
            _, _, box = self._view(name, int(round(front_deg / 5) * 5) % 360)
            k = int(rng.integers(p.distractors[0], p.distractors[1] + 1)) if self.pool else 0
            others = []
            for _ in range(k):
                dname = self.pool[int(rng.integers(len(self.pool)))]
                angle = int(rng.integers(0, 72)) * 5
                _, _, dbox = self._view(dname, angle)
                ds = p.learn_scale * float(rng.uniform(*p.distractor_scale))
                tilt = float(rng.uniform(-10, 10))
                depth = p.focal_px * float(rng.uniform(*p.place_neighbour_depth))
                tb = box * p.learn_scale
                for _try in range(30):
                    rx, ry = (
                        float(rng.uniform(-w / 2, w / 2)),
                        float(rng.uniform(-0.3 * h, 0.35 * h)),
                    )
                    if _covers_little(tb, dbox * ds + np.array([rx, ry, rx, ry]), p.max_overlap):
                        others.append((dname, angle, ds, rx, ry, depth, tilt))
                        break
            self._places[name] = _Place(backdrop, table, edge, tuple(others), float(front_deg))
        return self._places[name]

    def shot(
        self,
        name: str,
        angle: int,
        rng: np.random.Generator,
        *,
        learning: bool,
        place: _Place | None = None,
    ) -> _Shot:
        p = self.p
        w, h = p.width_px, p.height_px
        img, mask, box = self._view(name, angle)
        if learning:
            scale = p.learn_scale
            jit = rng.uniform(-1, 1, 2) * p.learn_jitter_px
            cx = float(np.clip(w / 2 + jit[0], 0, w - 1))
            cy = float(np.clip(h / 2 + jit[1], 0, h - 1))
        else:
            scale = p.learn_scale * float(rng.uniform(*p.test_scale))
            b = box * scale
            lo_x, hi_x = -b[0] + 1, w - 2 - b[2]
            lo_y = max(-b[1] + 1, h / 2 - p.test_y_offset_px)
            hi_y = min(h - 2 - b[3], h / 2 + p.test_y_offset_px)
            cx = float(rng.uniform(lo_x, hi_x)) if hi_x > lo_x else w / 2
            cy = float(rng.uniform(lo_y, hi_y)) if hi_y > lo_y else h / 2
        if place is not None:
            scene = self._at_place(place, cx, cy, scale / p.learn_scale, float(angle))
            scene, centre = compose_scene(scene, img, mask, centre_px=(cx, cy), scale=scale)
            return _Shot(_camera(scene, rng, p, learning=learning), centre)
        scene = self._background(rng)
        tb = box * scale + np.array([cx, cy, cx, cy])
        k = int(rng.integers(p.distractors[0], p.distractors[1] + 1)) if self.pool else 0
        for _ in range(k):
            dname = self.pool[int(rng.integers(len(self.pool)))]
            dimg, dmask, dbox = self._view(dname, int(rng.integers(0, 72)) * 5)
            ds = p.learn_scale * float(rng.uniform(*p.distractor_scale))
            for _try in range(30):
                dx, dy = float(rng.uniform(0, w - 1)), float(rng.uniform(h * 0.2, h * 0.85))
                if _covers_little(tb, dbox * ds + np.array([dx, dy, dx, dy]), p.max_overlap):
                    scene, _ = compose_scene(
                        scene,
                        dimg,
                        dmask,
                        centre_px=(dx, dy),
                        scale=ds,
                        angle_deg=float(rng.uniform(-10, 10)),
                    )
                    break
        scene, centre = compose_scene(scene, img, mask, centre_px=(cx, cy), scale=scale)
        return _Shot(_camera(scene, rng, p, learning=learning), centre)

    def _at_place(
        self, place: _Place, cx: float, cy: float, zoom: float, angle_deg: float
    ) -> np.ndarray:
        """The view of a place with the object (turned to ``angle_deg``) centred at (cx, cy),
        ``zoom`` times nearer: the camera has orbited the object by the turn from its front,
        so the backdrop and the table slide by their depth (parallax) and the neighbours move
        around the object, turn with it and grow or shrink with their distance."""
        p = self.p
        w, h = p.width_px, p.height_px
        turn = math.radians((angle_deg - place.front_deg + 180.0) % 360.0 - 180.0)
        ch, cw = place.backdrop.shape
        y0 = round(ch / 2 - cy)
        scene = np.empty((h, w), np.float32)
        for img, depth, rows in (
            (place.backdrop, p.place_backdrop_depth, slice(0, max(0, min(h, place.edge - y0)))),
            (place.table, 0.3 * p.place_backdrop_depth, slice(max(0, min(h, place.edge - y0)), h)),
        ):
            x0 = round(cw / 2 - cx - self._shift_px(depth, turn))
            scene[rows] = img[y0 + rows.start : y0 + rows.stop, x0 : x0 + w]
        f = p.focal_px
        c, s_ = math.cos(turn), math.sin(turn)
        seen = []
        for dname, angle, ds, rx, ry, depth, tilt in place.others:
            x, z = rx * c + depth * s_, -rx * s_ + depth * c  # turned about the object
            if f + z < 0.3 * f:
                continue  # too near the camera to be seen whole
            seen.append((z, dname, angle, ds, x, ry, tilt))
        for z, dname, angle, ds, x, ry, tilt in sorted(seen, key=lambda t: -t[0]):  # far first
            g = zoom * f / (f + z)
            turned = int(round((angle + math.degrees(turn)) / 5) * 5) % 360
            dimg, dmask, _ = self._view(dname, turned)
            scene, _ = compose_scene(scene, dimg, dmask, centre_px=(cx + g * x, cy + g * ry),
                                     scale=ds * g, angle_deg=tilt)  # fmt: skip
        return scene


def _covers_little(target: np.ndarray, box: np.ndarray, max_overlap: float) -> bool:
    """Whether ``box`` covers at most ``max_overlap`` of the ``target`` box (x0, y0, x1, y1)."""
    ix = max(0.0, min(target[2], box[2]) - max(target[0], box[0]))
    iy = max(0.0, min(target[3], box[3]) - max(target[1], box[1]))
    return ix * iy <= max_overlap * (target[2] - target[0]) * (target[3] - target[1])


def _camera(
    scene: np.ndarray, rng: np.random.Generator, p: SceneParams, *, learning: bool
) -> np.ndarray:
    if learning:
        return camera_effects(
            scene, rng=rng, gain=float(rng.uniform(*p.learn_gain)), noise_sd=p.learn_noise_sd
        )
    return camera_effects(
        scene,
        rng=rng,
        gain=float(rng.uniform(*p.test_gain)),
        gamma=float(rng.uniform(*p.test_gamma)),
        gradient=float(rng.uniform(0, p.test_gradient)),
        gradient_angle_deg=float(rng.uniform(0, 360)),
        blur_sd_px=float(rng.uniform(*p.test_blur_sd_px)),
        noise_sd=float(rng.uniform(*p.test_noise_sd)),
    )


# a hanging: the wall image, the painting's centre on it (px), its half width and height (m)
_Hanging = tuple[np.ndarray, tuple[float, float], tuple[float, float]]


class _WallBuilder:
    """Museum walls: a framed painting between other paintings and wall labels."""

    def __init__(
        self,
        artworks: list[_Artwork],
        targets: list[str],
        params: SceneParams,
        rng: np.random.Generator,
    ) -> None:
        self.wall_shape = (round(4.5 * params.px_per_m), round(8.0 * params.px_per_m))
        self.bank = _WallBank(rng, self.wall_shape, params.px_per_m)
        self.art = {a.name: a for a in artworks}
        self.targets = targets
        self.pool = [a.name for a in artworks if a.name not in set(targets)]
        if not self.pool:  # too few images for neighbours of their own: borrow built-in ones
            self.pool = [f"builtin:{n}" for n in BUILTIN_ARTWORKS]
        self.p = params
        self._imgs: dict[str, np.ndarray] = {}
        self._hangings: dict[str, _Hanging] = {}

    def _image(self, name: str) -> np.ndarray:
        if name not in self._imgs:
            if name.startswith("builtin:"):
                self._imgs[name] = builtin_image(name.split(":", 1)[1])
            else:
                self._imgs[name] = self.art[name].load()
            img = self._imgs[name]
            # never needed larger than the wall's resolution: shrink once, not at every paste
            limit = round(1.2 * max(self.p.painting_size_m[1], 1.1) * self.p.px_per_m)
            if max(img.shape) > limit:
                f = limit / max(img.shape)
                size = (max(2, round(img.shape[1] * f)), max(2, round(img.shape[0] * f)))
                self._imgs[name] = cv2.resize(img, size, interpolation=cv2.INTER_AREA)
        return self._imgs[name]

    def _hang(self, name: str, rng: np.random.Generator) -> _Hanging:
        """A wall with the painting at its middle: (wall, target px, half width and height in m)."""
        p = self.p
        ppm = p.px_per_m
        shape = self.wall_shape
        wall = _wall(rng, self.bank, shape)
        target = ((shape[1] - 1) / 2, (shape[0] - 1) / 2)
        img = self._image(name)
        size_m = float(rng.uniform(*p.painting_size_m))
        frame_m = float(rng.uniform(*p.frame_m))
        level = float(rng.choice([rng.uniform(20, 70), rng.uniform(150, 210)]))
        hw = size_m * img.shape[1] / max(img.shape) / 2 + frame_m
        hh = size_m * img.shape[0] / max(img.shape) / 2 + frame_m
        paste_on_wall(
            wall,
            img,
            centre_px=target,
            width_px=size_m * ppm,
            frame_px=round(frame_m * ppm),
            frame_level=level,
        )
        self._placard_near(wall, rng, (target[0] + hw * ppm, target[1] + hh * ppm))
        for side in (-1, 1):
            edge = hw
            for _ in range(
                int(rng.integers(p.neighbours_per_side[0], p.neighbours_per_side[1] + 1))
            ):
                nimg = self._image(self.pool[int(rng.integers(len(self.pool)))])
                ns = float(rng.uniform(0.5, 1.1))
                nf = float(rng.uniform(*p.frame_m))
                nhw = ns * nimg.shape[1] / max(nimg.shape) / 2 + nf
                nhh = ns * nimg.shape[0] / max(nimg.shape) / 2 + nf
                gap = float(rng.uniform(*p.neighbour_gap_m))
                ncx = target[0] + side * (edge + gap + nhw) * ppm
                ncy = target[1] + float(rng.uniform(-0.15, 0.15)) * ppm
                nlevel = float(rng.choice([rng.uniform(20, 70), rng.uniform(150, 210)]))
                paste_on_wall(
                    wall,
                    nimg,
                    centre_px=(ncx, ncy),
                    width_px=ns * ppm,
                    frame_px=round(nf * ppm),
                    frame_level=nlevel,
                )
                self._placard_near(wall, rng, (ncx + nhw * ppm, ncy + nhh * ppm))
                edge = edge + gap + 2 * nhw
        return wall, target, (hw, hh)

    def _placard_near(
        self, wall: np.ndarray, rng: np.random.Generator, corner: tuple[float, float]
    ) -> None:
        card = _placard(rng, self.p.px_per_m)
        x0 = round(corner[0] + 0.05 * self.p.px_per_m)
        y0 = round(corner[1] - card.shape[0])
        h, w = wall.shape
        if 0 <= x0 and x0 + card.shape[1] <= w and 0 <= y0 and y0 + card.shape[0] <= h:
            wall[y0 : y0 + card.shape[0], x0 : x0 + card.shape[1]] = card

    def hanging(self, name: str, rng: np.random.Generator) -> _Hanging:
        if not self.p.same_hanging:
            return self._hang(name, rng)
        if name not in self._hangings:
            self._hangings[name] = self._hang(name, rng)
        return self._hangings[name]

    def shot(
        self, name: str, rng: np.random.Generator, *, learning: bool, hang_rng: np.random.Generator
    ) -> _Shot:
        p = self.p
        w, h = p.width_px, p.height_px
        wall, target, (hw, hh) = self.hanging(name, hang_rng if p.same_hanging else rng)
        ppm = p.px_per_m
        corners = np.array(
            [
                [target[0] + sx * hw * ppm, target[1] + sy * hh * ppm]
                for sx in (-1, 1)
                for sy in (-1, 1)
            ]
        )

        def painting_at(
            centre: tuple[float, float], d: float, yaw: float, pts: np.ndarray
        ) -> np.ndarray:
            """Where the wall points ``pts`` land in the view of the target at ``centre``."""
            hom = wall_homography(target_px=target, distance_m=d, yaw_deg=yaw, centre_px=centre,
                                  px_per_m=ppm, focal_px=p.focal_px, size_px=(w, h))  # fmt: skip
            return _project(hom, pts)

        if learning:
            d = float(rng.uniform(*p.learn_distance_m))
            yaw = float(rng.uniform(-p.learn_yaw_deg, p.learn_yaw_deg))
            jit = rng.uniform(-1, 1, 2) * p.learn_jitter_px
            centre = (w / 2 + jit[0], h / 2 + jit[1])
        else:
            d = float(rng.uniform(*p.test_distance_m))
            yaw = float(rng.uniform(-p.test_yaw_deg, p.test_yaw_deg))
            centre = (w / 2, h / 2)
            for _try in range(20):
                pc = painting_at(centre, d, yaw, corners)
                half_w = (pc[:, 0].max() - pc[:, 0].min()) / 2
                half_h = (pc[:, 1].max() - pc[:, 1].min()) / 2
                lo_y, hi_y = (
                    max(half_h, h / 2 - p.test_y_offset_px),
                    min(h - 1 - half_h, h / 2 + p.test_y_offset_px),
                )
                cand = (
                    float(rng.uniform(half_w, w - 1 - half_w)) if w - 1 > 2 * half_w else w / 2,
                    float(rng.uniform(lo_y, hi_y)) if hi_y > lo_y else h / 2,
                )
                pc = painting_at(cand, d, yaw, corners)
                if (
                    pc[:, 0].min() >= 0
                    and pc[:, 0].max() <= w - 1
                    and pc[:, 1].min() >= 0
                    and pc[:, 1].max() <= h - 1
                ):
                    centre = cand
                    break
                d = min(d * 1.1, p.test_distance_m[1])  # too big for the view: step back
        view, c = view_wall(
            wall,
            target_px=target,
            distance_m=d,
            yaw_deg=yaw,
            centre_px=centre,
            px_per_m=ppm,
            fov_deg=p.fov_deg,
            size_px=(w, h),
        )
        if not learning:
            quad = painting_at(centre, d, yaw, corners[[0, 1, 3, 2]])
            if rng.random() < p.glare_prob:
                view = _glare(view, quad, rng, p)
            if rng.random() < p.occluder_prob:
                view = _visitor(view, quad, rng, p)
        return _Shot(_camera(view, rng, p, learning=learning), c)


def _glare(
    view: np.ndarray, quad: np.ndarray, rng: np.random.Generator, p: SceneParams
) -> np.ndarray:
    """A soft specular highlight on the painting (varnish or glass), inside its outline."""
    h, w = view.shape
    inside = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(inside, np.rint(quad).astype(np.int32), 1)
    lo, hi = quad.min(0), quad.max(0)
    gx, gy = rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1])
    sd = float(rng.uniform(0.08, 0.25)) * float(hi[0] - lo[0])
    amp = float(rng.uniform(*p.glare_level))
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
    blob = np.exp(-((xs - gx) ** 2 + ((ys - gy) / 1.6) ** 2) / (2 * sd * sd))
    return view + amp * blob * inside


def _visitor(
    view: np.ndarray, quad: np.ndarray, rng: np.random.Generator, p: SceneParams
) -> np.ndarray:
    """A visitor walking past in front of the painting, hiding part of it from one side."""
    h, w = view.shape
    lo, hi = quad.min(0), quad.max(0)
    pw = float(hi[0] - lo[0])
    body_w = float(rng.uniform(0.5, 1.0)) * max(pw, 60.0)
    cover = float(rng.uniform(*p.occluder_cover)) * pw
    left = rng.random() < 0.5
    x_edge = lo[0] + cover if left else hi[0] - cover  # the body's inner edge
    xc = x_edge - body_w / 2 if left else x_edge + body_w / 2
    top = float(rng.uniform(lo[1] - 0.2 * (hi[1] - lo[1]), (lo[1] + hi[1]) / 2))
    head_r = body_w * 0.22
    mask = np.zeros((h, w), np.uint8)
    cv2.ellipse(
        mask,
        (round(xc), round(top + 2.2 * head_r + body_w * 0.3)),
        (round(body_w / 2), round(body_w * 0.3)),
        0,
        180,
        360,
        1,
        -1,
    )
    cv2.rectangle(
        mask,
        (round(xc - body_w / 2), round(top + 2.2 * head_r + body_w * 0.3)),
        (round(xc + body_w / 2), h),
        1,
        -1,
    )
    cv2.circle(mask, (round(xc), round(top + head_r)), round(head_r), 1, -1)
    cloth = _texture_from(
        builtin_image(BUILTIN_TEXTURES[int(rng.integers(len(BUILTIN_TEXTURES)))]),
        rng,
        (h, w),
        contrast=(0.2, 0.4),
        zoom=(1.0, 2.0),
    )
    cloth = cloth - float(cloth.mean()) + float(rng.uniform(25, 110))
    alpha = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), 1.0)
    return view * (1 - alpha) + cloth * alpha


# ----------------------------------------------------------------------------- build


def _check_counts(n_objects: int, learn_per_object: int, test_per_object: int) -> None:
    for opt, v in (
        ("--objects", n_objects),
        ("--learn-per-object", learn_per_object),
        ("--test-per-object", test_per_object),
    ):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < 1:
            raise BerensonError(f"must be a positive whole number, got {v!r}", path=opt)


def _check_labels(labels: Sequence[str]) -> tuple[str, ...]:
    labs = tuple(str(x).strip() for x in labels)
    if not labs or any(not x for x in labs):
        raise BerensonError(
            "labels must be non-empty names, e.g. positive,negative", path="--labels"
        )
    if len(set(labs)) != len(labs):
        raise BerensonError(f"repeated label in {','.join(labs)}", path="--labels")
    return labs


def _prepare_out(out: Path, overwrite: bool) -> None:
    if out.exists() and not out.is_dir():
        raise BerensonError("exists and is not a folder", path=out)
    if out.is_dir() and any(out.iterdir()):
        if not overwrite:
            raise BerensonError(
                "folder is not empty (use --force to rebuild a scenes folder)", path=out
            )
        if not (out / "scenes.json").is_file():
            raise BerensonError(
                "not a scenes folder (no scenes.json): refusing to replace it", path=out
            )
        for sub in ("learn", "test"):
            d = out / sub
            if d.is_dir():
                for f in d.glob("*.png"):
                    f.unlink()
        for f in ("learn.csv", "test.csv", "preview.png"):
            (out / f).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)


def _csv_text(rows: list[tuple[str, str, float, float, str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_HEADER)
    for img, lab, x, y, obj in rows:
        w.writerow([img, lab, f"{x:.1f}", f"{y:.1f}", obj])
    return buf.getvalue()


def assign_labels(n_objects: int, labels: Sequence[str], rng: RngLike = None) -> list[str]:
    """One label per object, balanced (counts differ by at most one), shuffled from ``rng``."""
    gen = as_generator(rng)
    labs = list(labels)
    base = [labs[i % len(labs)] for i in range(n_objects)]
    # which labels get the extra objects is part of the draw too
    order = gen.permutation(len(labs))
    remap = {labs[i]: labs[order[i]] for i in range(len(labs))}
    base = [remap[b] for b in base]
    return [base[i] for i in gen.permutation(n_objects)]


def build_scenes(
    out_dir: str | Path,
    *,
    kind: str,
    source: str | Path | None = None,
    n_objects: int | None = 13,
    learn_per_object: int = 10,
    test_per_object: int = 100,
    labels: Sequence[str] = LABELS,
    params: SceneParams | None = None,
    rng: RngLike = None,
    progress: bool = True,
    overwrite: bool = False,
) -> SceneSet:
    """Build a recognition benchmark: images, ``learn.csv``, ``test.csv`` and ``scenes.json``.

    Parameters
    ----------
    out_dir : folder to write (must be empty or absent, or a scenes folder with ``overwrite``).
    kind : ``coil``, ``paintings``, ``builtin`` or ``folder`` (see the module docstring).
    source : the image folder; default the shared dev data for ``coil``/``paintings``, unused
        for ``builtin``, required for ``folder``.
    n_objects, learn_per_object, test_per_object : the seeds' protocol is 13, 10, 100
        (``n_objects=None``: 13, or every image of a smaller ``folder``).
    labels : values to learn; each object gets one, balanced, drawn from ``rng``.
    params : scene geometry and camera effects (:class:`SceneParams`).
    rng : seed or Generator; the same seed gives byte-identical files.

    Raises
    ------
    BerensonError
        Missing or empty source folder, unreadable images, too few objects, bad counts.
    """
    if kind not in KINDS:
        raise BerensonError(
            f"unknown kind {kind!r} (choose from {', '.join(KINDS)})", path="--kind"
        )
    _check_counts(13 if n_objects is None else n_objects, learn_per_object, test_per_object)
    labs = _check_labels(labels)
    p = params or SceneParams()
    seed = int(rng) if isinstance(rng, int | np.integer) and not isinstance(rng, bool) else None
    gen = as_generator(rng)
    g_select, g_labels, g_objects, g_scene = gen.spawn(4)

    if kind == "folder" and source is None:
        raise BerensonError(
            "--kind folder needs --source DIR (a folder of images)", path="--source"
        )
    src = (
        None if kind == "builtin" else Path(source) if source is not None else _default_source(kind)
    )

    if kind == "coil":
        assert src is not None
        coil = _coil_objects(src)
        names = list(coil)
        sources = {n: str(src / f"{n}__*.png") for n in names}
    else:
        arts = _builtin_artworks() if kind == "builtin" else _folder_artworks(src, "--source")  # type: ignore[arg-type]
        names = [a.name for a in arts]
        sources = {a.name: a.source for a in arts}
    if n_objects is None:  # the seeds' 13, or every image of a smaller folder
        n_objects = min(13, len(names)) if kind == "folder" else 13
    if n_objects > len(names):
        where = "scikit-image built-in images" if kind == "builtin" else f"objects in {src}"
        raise BerensonError(
            f"asks for {n_objects} objects but there are only {len(names)} {where}",
            path="--objects",
        )

    chosen = [names[i] for i in sorted(g_select.choice(len(names), size=n_objects, replace=False))]
    obj_labels = assign_labels(n_objects, labs, g_labels)
    objects = tuple(
        SceneObject(n, lab, sources[n]) for n, lab in zip(chosen, obj_labels, strict=True)
    )
    builder: _CoilBuilder | _WallBuilder
    builder = (
        _CoilBuilder(coil, chosen, p) if kind == "coil" else _WallBuilder(arts, chosen, p, g_scene)
    )

    out = Path(out_dir)
    _prepare_out(out, overwrite)
    meta = {
        "format_version": FORMAT_VERSION,
        "berenson_version": __version__,
        "complete": False,
        "kind": kind,
        "source": None if src is None else str(src),
        "n_objects": n_objects,
        "learn_per_object": learn_per_object,
        "test_per_object": test_per_object,
        "labels": list(labs),
        "seed": seed,
        "size_px": [p.width_px, p.height_px],
        "params": asdict(p),
        "objects": [asdict(o) for o in objects],
    }
    json_path = out / "scenes.json"
    write_json(json_path, meta)

    learn_rows: list[tuple[str, str, float, float, str]] = []
    test_rows: list[tuple[str, str, float, float, str]] = []
    total = n_objects * (learn_per_object + test_per_object)
    obj_gens = g_objects.spawn(n_objects)
    with _progress(progress, total, f"building {kind} scenes") as advance:
        for o, og in zip(objects, obj_gens, strict=True):
            g_plan, g_hang, g_learn, g_test = og.spawn(4)
            if isinstance(builder, _CoilBuilder):
                learn_angles, test_angles = builder.front_angles(g_plan, learn_per_object)
            for phase, count, pg, rows in (
                ("learn", learn_per_object, g_learn, learn_rows),
                ("test", test_per_object, g_test, test_rows),
            ):
                for k, ig in enumerate(pg.spawn(count)):
                    if isinstance(builder, _CoilBuilder):
                        angle = (
                            learn_angles[k]
                            if phase == "learn"
                            else test_angles[int(ig.integers(len(test_angles)))]
                        )
                        front = float(
                            np.degrees(np.angle(np.exp(1j * np.radians(learn_angles)).mean()))
                        )
                        place = builder.place(o.name, g_hang, front) if p.same_place else None
                        shot = builder.shot(
                            o.name, angle, ig, learning=phase == "learn", place=place
                        )
                    else:
                        shot = builder.shot(o.name, ig, learning=phase == "learn", hang_rng=g_hang)
                    rel = f"{phase}/{o.name}_{k:03d}.png"
                    write_image(out / rel, shot.image)
                    rows.append((rel, o.label, shot.centre[0], shot.centre[1], o.name))
                    advance()
    write_text(out / "learn.csv", _csv_text(learn_rows))
    write_text(out / "test.csv", _csv_text(test_rows))
    meta["complete"] = True
    meta["n_learn"] = len(learn_rows)
    meta["n_test"] = len(test_rows)
    write_json(json_path, meta)
    return SceneSet(
        out,
        out / "learn.csv",
        out / "test.csv",
        json_path,
        objects,
        len(learn_rows),
        len(test_rows),
        labs,
    )


@contextlib.contextmanager
def _progress(show: bool, total: int, text: str) -> Iterator[Callable[[], None]]:
    """A progress bar (or nothing) yielding an ``advance()`` callable."""
    from berenson.progress import progress_bar

    with progress_bar(total, text, enabled=show) as bar:
        yield lambda: bar.advance(1)


def preview(
    scene_set: SceneSet | str | Path, path: str | Path, *, n_per_row: int = 6, rows: int = 4
) -> Path:
    """A contact sheet PNG of learning and test images with the written centre marked."""
    base = Path(scene_set.out_dir if isinstance(scene_set, SceneSet) else scene_set)
    tiles = []
    for name in ("learn.csv", "test.csv"):
        with open(base / name, encoding="utf-8", newline="") as fh:
            recs = list(csv.DictReader(fh))
        step = max(1, len(recs) // (n_per_row * rows // 2))
        for r in recs[::step][: n_per_row * rows // 2]:
            img = cv2.cvtColor(read_image(base / r["image"]), cv2.COLOR_GRAY2BGR)
            x, y = round(float(r["x"])), round(float(r["y"]))
            cv2.drawMarker(img, (x, y), (0, 0, 255), cv2.MARKER_CROSS, 16, 2)
            cv2.circle(img, (x, y), 30, (0, 255, 255), 1)
            cv2.putText(
                img,
                f"{name[:-4]} {r['object']} {r['label']}",
                (4, 14),
                cv2.FONT_HERSHEY_PLAIN,
                0.9,
                (0, 255, 0),
                1,
                cv2.LINE_AA,
            )
            tiles.append(img)
    if not tiles:
        raise BerensonError("no images to preview", path=base)
    h, w = tiles[0].shape[:2]
    while len(tiles) % n_per_row:
        tiles.append(np.zeros((h, w, 3), np.uint8))
    grid = np.vstack([np.hstack(tiles[i : i + n_per_row]) for i in range(0, len(tiles), n_per_row)])
    out = Path(path)
    write_image(out, grid)
    return out


__all__ = [
    "BUILTIN_ARTWORKS",
    "CSV_HEADER",
    "KINDS",
    "LABELS",
    "SceneObject",
    "SceneParams",
    "SceneSet",
    "assign_labels",
    "build_scenes",
    "builtin_image",
    "camera_effects",
    "compose_scene",
    "frame_painting",
    "hang_painting",
    "mask_centroid",
    "object_mask",
    "paste_on_wall",
    "preview",
    "view_wall",
    "wall_homography",
]
