"""The vision front end (MODEL.md section 2).

camera frame -> grayscale 320 x 240 -> Sobel gradient magnitude -> DoG saliency (sigma 2 and
4 px) -> focus points: local maxima of saliency taken in decreasing order, each inhibiting a
disc of radius 20 px around it -> a local view (disc of radius 60 px) around each point ->
log-polar resampling, 20 rings x 20 angles = 400 values scaled to [0, 1].

The local views are sampled from the grey levels (the seeds do not say from which image; on
the dev painting scenes grey-level views scored 90 % label vs 80 % for gradient views);
``view_source="gradient"`` samples them from the gradient image instead.

In learning mode 5 points are taken in the central area of the image only; in test mode 15
over the whole image.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import cv2
import numpy as np

from berenson.vision import compiled


@dataclass(frozen=True)
class FrontEndParams:
    """Every number of the front end, with the seeds' defaults.

    Parameters
    ----------
    width_px, height_px : int
        Frame size after resampling (320 x 240).
    dog_sigma1_px, dog_sigma2_px : float
        Centre and surround of the difference-of-Gaussians saliency filter (2 and 4 px).
    saliency_filter : {"off-centre", "on-centre"}
        The seeds' "convolution between the gradient image and an off-center filter"
        (surround minus centre, default), or on-centre (centre minus surround, an option).
    inhibition_radius_px : float
        Radius of the local competition between focus points (20 px).
    view_radius_px : float
        Radius of a local view (60 px).
    n_rings, n_angles : int
        Log-polar resolution (20 x 20 = 400).
    min_radius_px : float
        Radius of the innermost ring.
    n_learn, n_test : int
        Focus points per image when learning (5) and testing (15).
    central_half_width_px, central_half_height_px : float
        Learning takes points only within this box around the image centre.
    view_source : {"gradient", "gray"}
        Image the local views are sampled from.
    view_border : {"reflect", "zero"}
        How a local view is padded where it leaves the image (reflect: mirror the image;
        zero: black). Reflect scored 52 % vs 44 % label on a dev COIL subset.
    view_blur_px : float
        Gaussian blur of the source before bilinear log-polar sampling. (Sampling each ring
        from a source blurred in proportion to its radius was tried: 5x slower and no better
        on the dev scenes, so it is not offered.)
    """

    width_px: int = 320
    height_px: int = 240
    dog_sigma1_px: float = 2.0
    dog_sigma2_px: float = 4.0
    saliency_filter: Literal["off-centre", "on-centre"] = "off-centre"
    inhibition_radius_px: float = 20.0
    view_radius_px: float = 60.0
    n_rings: int = 20
    n_angles: int = 20
    min_radius_px: float = 2.0
    n_learn: int = 5
    n_test: int = 15
    central_half_width_px: float = 80.0
    central_half_height_px: float = 60.0
    view_source: Literal["gradient", "gray"] = "gray"
    view_border: Literal["reflect", "zero"] = "reflect"
    view_blur_px: float = 1.0

    def __post_init__(self) -> None:
        positive = (
            "width_px", "height_px", "dog_sigma1_px", "dog_sigma2_px", "inhibition_radius_px",
            "view_radius_px", "n_rings", "n_angles", "min_radius_px", "n_learn", "n_test",
            "central_half_width_px", "central_half_height_px",
        )  # fmt: skip
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.dog_sigma2_px <= self.dog_sigma1_px:
            raise ValueError("dog_sigma2_px must be larger than dog_sigma1_px")
        if self.saliency_filter not in ("off-centre", "on-centre"):
            raise ValueError(
                f"saliency_filter must be off-centre or on-centre, got {self.saliency_filter!r}"
            )
        if self.min_radius_px >= self.view_radius_px:
            raise ValueError("min_radius_px must be smaller than view_radius_px")
        if self.view_source not in ("gradient", "gray"):
            raise ValueError(f"view_source must be gradient or gray, got {self.view_source!r}")
        if self.view_border not in ("reflect", "zero"):
            raise ValueError(f"view_border must be reflect or zero, got {self.view_border!r}")
        if self.view_blur_px < 0:
            raise ValueError(f"view_blur_px must be >= 0, got {self.view_blur_px}")

    @property
    def n_view(self) -> int:
        """Size N of a local view (rings x angles)."""
        return self.n_rings * self.n_angles


@dataclass
class Views:
    """Focus points and their local views for one frame.

    Attributes
    ----------
    points : (k, 2) float array
        Focus points (x, y) in pixels of the resampled frame, in decreasing saliency.
    saliency : (k,) float array
        Saliency at each point.
    views : (k, N) float32 array
        Log-polar local views, values in [0, 1].
    scale : (2,) float array
        (sx, sy): multiply original-image pixels by these to get frame pixels.
    """

    points: np.ndarray
    saliency: np.ndarray
    views: np.ndarray
    scale: np.ndarray

    def __len__(self) -> int:
        return len(self.points)

    def subset(self, keep: np.ndarray) -> Views:
        """The focus points selected by ``keep`` (a boolean mask or indices), in order."""
        return Views(self.points[keep], self.saliency[keep], self.views[keep], self.scale)


class FrontEnd:
    """A front end with its sampling grids precomputed (reuse it across frames)."""

    def __init__(self, params: FrontEndParams | None = None) -> None:
        self.params = params or FrontEndParams()

    @cached_property
    def _offsets(self) -> tuple[np.ndarray, np.ndarray]:
        p = self.params
        radii = np.geomspace(p.min_radius_px, p.view_radius_px, p.n_rings)
        angles = 2.0 * np.pi * np.arange(p.n_angles) / p.n_angles
        dx = (radii[:, None] * np.cos(angles)[None, :]).astype(np.float32).ravel()
        dy = (radii[:, None] * np.sin(angles)[None, :]).astype(np.float32).ravel()
        return dx, dy

    def prepare(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grayscale float32 frame at the working size, and the scale factors (sx, sy)."""
        p = self.params
        img = np.asarray(image)
        if img.ndim == 3:
            if img.shape[2] == 4:
                img = img[:, :, :3]
            img = cv2.cvtColor(img.astype(np.float32), cv2.COLOR_RGB2GRAY)
        if img.ndim != 2 or img.shape[0] < 2 or img.shape[1] < 2:
            raise ValueError(
                f"expected a 2-D (or colour) image of at least 2x2 pixels, got shape {np.shape(image)}"
            )
        img = img.astype(np.float32)
        if img.dtype != np.uint8 and np.issubdtype(np.asarray(image).dtype, np.floating):
            if img.max() <= 1.0 + 1e-6:
                img = img * 255.0
        h, w = img.shape
        if (w, h) != (p.width_px, p.height_px):
            interp = cv2.INTER_AREA if w > p.width_px else cv2.INTER_LINEAR
            img = cv2.resize(img, (p.width_px, p.height_px), interpolation=interp)
        scale = np.array([p.width_px / w, p.height_px / h])
        return img, scale

    def gradient(self, frame: np.ndarray) -> np.ndarray:
        """Sobel gradient magnitude of a float32 frame."""
        gx = cv2.Sobel(frame, cv2.CV_32F, 1, 0, ksize=3)
        gy = cv2.Sobel(frame, cv2.CV_32F, 0, 1, ksize=3)
        # not cv2.magnitude: its SIMD path gives results that depend on memory alignment.
        # Elementwise multiply, add and sqrt are exact IEEE operations (same bits as numpy's),
        # without numpy's per-call overhead.
        cv2.multiply(gx, gx, dst=gx)
        cv2.multiply(gy, gy, dst=gy)
        cv2.add(gx, gy, dst=gx)
        return cv2.sqrt(gx, dst=gx)

    def saliency(self, grad: np.ndarray) -> np.ndarray:
        """DoG of the gradient image, rectified: surround sigma2 minus centre sigma1
        (off-centre, the seeds') or centre minus surround (on-centre)."""
        p = self.params
        c = cv2.GaussianBlur(
            grad, _ksize(p.dog_sigma1_px), p.dog_sigma1_px, borderType=cv2.BORDER_REFLECT
        )
        s = cv2.GaussianBlur(
            grad, _ksize(p.dog_sigma2_px), p.dog_sigma2_px, borderType=cv2.BORDER_REFLECT
        )
        if p.saliency_filter == "off-centre":
            dog = cv2.subtract(s, c, dst=c)  # surround minus centre
        else:
            dog = cv2.subtract(c, s, dst=c)  # centre minus surround
        return _rectify(dog)

    def focus_points(
        self, sal: np.ndarray, n: int, *, central_only: bool = False
    ) -> tuple[np.ndarray, np.ndarray]:
        """Up to ``n`` focus points: local maxima of ``sal`` in decreasing order, each one
        inhibiting the others within ``inhibition_radius_px``."""
        p = self.params
        r = p.inhibition_radius_px
        dil = cv2.dilate(sal, _KERNEL_3X3)
        mask = cv2.bitwise_and(cv2.compare(sal, dil, cv2.CMP_GE), cv2.compare(sal, 0.0, cv2.CMP_GT))
        if central_only:
            h, w = sal.shape
            x0 = int(np.ceil((w - 1) / 2.0 - p.central_half_width_px))
            x1 = int(np.floor((w - 1) / 2.0 + p.central_half_width_px)) + 1
            y0 = int(np.ceil((h - 1) / 2.0 - p.central_half_height_px))
            y1 = int(np.floor((h - 1) / 2.0 + p.central_half_height_px)) + 1
            central = np.zeros_like(mask)
            central[max(y0, 0) : max(y1, 0), max(x0, 0) : max(x1, 0)] = 255
            mask &= central
        found = cv2.findNonZero(mask)  # x, y in raster order ((m, 1, 2) or (m, 2)), or None
        if found is None or n <= 0:
            return np.zeros((0, 2)), np.zeros(0)
        found = found.reshape(-1, 2)
        if compiled.kernels() is not None:
            return compiled.greedy_points(sal, found, n, r)
        xs_i, ys_i = found[:, 0], found[:, 1]
        vals = sal[ys_i, xs_i]
        # Greedy selection only depends on stronger candidates, so running it on the
        # strongest few (all ties of the weakest kept) gives the exact answer whenever they
        # yield n points; otherwise the prefix grows.
        m = max(4 * n, 32)
        while True:
            if m < len(vals):
                thr = np.partition(vals, len(vals) - m)[len(vals) - m]
                top = np.flatnonzero(vals >= thr)  # raster order kept
            else:
                top = np.arange(len(vals))
            order = top[np.argsort(-vals[top], kind="stable")]  # decreasing; ties in raster order
            chosen = _greedy(xs_i[order], ys_i[order], r, n)
            if len(chosen) >= n or len(top) == len(vals):
                break
            m *= 4
        idx = order[chosen]
        pts = np.empty((len(idx), 2))
        pts[:, 0] = xs_i[idx]
        pts[:, 1] = ys_i[idx]
        return pts, vals[idx]

    def local_views(self, source: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Log-polar views ``(k, N)`` of ``source`` around ``points``, scaled to [0, 1].

        Outside the image the view is padded as ``view_border`` says.
        """
        p = self.params
        k = len(points)
        if k == 0:
            return np.zeros((0, p.n_view), dtype=np.float32)
        mapx, mapy = self.sampling_maps(points)
        src = cv2.GaussianBlur(source, (0, 0), p.view_blur_px) if p.view_blur_px > 0 else source
        border = cv2.BORDER_REFLECT if p.view_border == "reflect" else cv2.BORDER_CONSTANT
        # every view in one remap: row i of the maps is view i's 400 sampling positions
        v = cv2.remap(src, mapx, mapy, cv2.INTER_LINEAR, borderMode=border, borderValue=0)
        v = v.astype(np.float32, copy=False)
        lo = v.min(axis=1, keepdims=True)
        span = v.max(axis=1, keepdims=True)
        np.subtract(span, lo, out=span)
        span[span <= 1e-6] = 1.0
        np.subtract(v, lo, out=v)
        return np.divide(v, span, out=v)

    def sampling_maps(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """float32 ``(k, N)`` x and y maps of :func:`cv2.remap` for the views around ``points``."""
        dx, dy = self._offsets
        pts = points.astype(np.float32)
        return np.add(pts[:, 0:1], dx[None, :]), np.add(pts[:, 1:2], dy[None, :])

    def extract(
        self, image: np.ndarray, *, n_points: int | None = None, learning: bool = False
    ) -> Views:
        """Focus points and log-polar views of one image.

        Parameters
        ----------
        image : array
            Grayscale (or RGB) image of any size; resampled to the working size.
        n_points : int, optional
            Number of focus points (default: ``n_learn`` when learning, ``n_test`` otherwise).
        learning : bool
            Learning mode: points only in the central area.
        """
        p = self.params
        frame, scale = self.prepare(image)
        grad = self.gradient(frame)
        sal = self.saliency(grad)
        n = (p.n_learn if learning else p.n_test) if n_points is None else int(n_points)
        pts, vals = self.focus_points(sal, n, central_only=learning)
        source = grad if p.view_source == "gradient" else frame
        views = self.local_views(source, pts)
        return Views(points=pts, saliency=vals, views=views, scale=scale)


_KERNEL_3X3 = np.ones((3, 3), np.uint8)


def _greedy(xs: np.ndarray, ys: np.ndarray, r: float, n: int) -> np.ndarray:
    """Indices of up to ``n`` candidates (in the given order) taken greedily, each one
    suppressing the later candidates within distance ``r`` of it."""
    m = len(xs)
    # conflict[i] as an integer bitmask over candidates (bit j: j within r of i, j > i or self)
    dx = xs[:, None] - xs[None, :]
    dy = ys[:, None] - ys[None, :]
    np.multiply(dx, dx, out=dx)
    np.multiply(dy, dy, out=dy)
    np.add(dx, dy, out=dx)
    conflict = np.packbits(dx <= r * r, axis=1, bitorder="little")
    rows = conflict.tobytes()
    w = conflict.shape[1]
    alive = (1 << m) - 1
    chosen: list[int] = []
    while alive and len(chosen) < n:
        i = (alive & -alive).bit_length() - 1  # first candidate still alive
        chosen.append(i)
        alive &= ~int.from_bytes(rows[i * w : (i + 1) * w], "little")
    return np.asarray(chosen, dtype=np.int64)


def _rectify(a: np.ndarray) -> np.ndarray:
    """``max(a, 0)`` in place (one OpenCV pass; the same values as ``np.maximum``)."""
    cv2.threshold(a, 0.0, 0.0, cv2.THRESH_TOZERO, dst=a)
    return a


def _ksize(sigma: float) -> tuple[int, int]:
    k = 2 * int(np.ceil(3.0 * sigma)) + 1  # +-3 sigma holds 99.7 % of the kernel
    return (k, k)


def extract_views(
    image: np.ndarray,
    *,
    n_points: int | None = None,
    learning: bool = False,
    params: FrontEndParams | None = None,
) -> Views:
    """Focus points and log-polar local views of ``image`` (see :class:`FrontEnd`)."""
    return FrontEnd(params).extract(image, n_points=n_points, learning=learning)
