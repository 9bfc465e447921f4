"""The camera in Berenson's right eye: 320 x 240 grayscale, 60 degrees, by vectorised ray casting.

One ray per image column is cast against every wall, painting, low object and person at
once (numpy broadcasting); rows follow from a pinhole projection, so artworks appear in true
perspective (size falls as 1/depth, oblique ones are foreshortened). Textures are sampled by
fancy indexing in a mip-mapped atlas. Lighting varies per room, per artwork (spotlights), with
distance and per frame (exposure); sensor noise comes from a pre-drawn bank at a random
offset. The renderer also returns the ground truth of what is visible where.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.body.robot import Pose
from berenson.world.geometry import (
    nearest,
    points_in_polygon,
    polygon_segments,
    ray_circles,
    ray_hits,
)
from berenson.world.museum import Museum


@dataclass(frozen=True)
class CameraParams:
    """Optics, placement, lighting and noise of the eye camera."""

    width_px: int = 320
    height_px: int = 240
    fov_deg: float = 60.0  # seeds: one population neuron per degree
    eye_height_m: float = 1.7  # the right eye of a 1.80 m robot
    eye_forward_m: float = 0.1  # eye ahead of the body centre
    eye_right_m: float = 0.03  # the right eye, not the middle of the face
    noise_sd: float = 3.0  # grey levels, per pixel
    exposure_sd: float = 0.04  # per-frame gain jitter (log scale)
    light_falloff_m: float = 25.0  # brightness halves at this distance (1 / (1 + (d/f)^2))
    texture_px: int = 256
    frame_fraction: float = 0.04  # dark picture frame, fraction of the texture side
    person_height_m: float = 1.7
    wall_gray: float = 175.0
    floor_gray: float = 95.0
    ceiling_gray: float = 215.0

    def __post_init__(self) -> None:
        for name in ("width_px", "height_px", "texture_px"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 8:
                raise ValueError(f"CameraParams.{name} must be an integer >= 8, got {v!r}")
        if self.texture_px & (self.texture_px - 1):
            raise ValueError(
                f"CameraParams.texture_px must be a power of two, got {self.texture_px}"
            )
        if not 1.0 <= self.fov_deg <= 170.0:
            raise ValueError(f"CameraParams.fov_deg must be in [1, 170], got {self.fov_deg}")
        for name in ("eye_height_m", "light_falloff_m", "person_height_m"):
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0:
                raise ValueError(f"CameraParams.{name} must be > 0, got {v!r}")
        for name in ("noise_sd", "exposure_sd", "frame_fraction"):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise ValueError(f"CameraParams.{name} must be >= 0, got {v!r}")
        if self.frame_fraction >= 0.25:
            raise ValueError("CameraParams.frame_fraction must be < 0.25")
        for name in ("eye_forward_m", "eye_right_m", "wall_gray", "floor_gray", "ceiling_gray"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"CameraParams.{name} must be finite")

    @property
    def focal_px(self) -> float:
        """Focal length in pixels: (width / 2) / tan(fov / 2)."""
        return (self.width_px / 2) / math.tan(math.radians(self.fov_deg) / 2)

    @property
    def noiseless(self) -> CameraParams:
        """The same camera without pixel noise and exposure jitter (known-answer tests)."""
        from dataclasses import replace

        return replace(self, noise_sd=0.0, exposure_sd=0.0)


class VisibleArtwork(NamedTuple):
    """Ground truth for one visible artwork (pixels are continuous, x right, y down).

    ``centre_px`` and the sizes describe the visible part's bounding box in the frame;
    ``fraction_of_view`` is its visible pixel count over the frame area.
    """

    artwork_id: str
    centre_px: tuple[float, float]
    apparent_width_px: float
    apparent_height_px: float
    distance_m: float
    fraction_of_view: float


class Frame(NamedTuple):
    """A rendered image with its ground truth and the per-pixel artwork index (-1: none)."""

    image: np.ndarray
    truth: list[VisibleArtwork]
    artwork_index: np.ndarray


def camera_pose(pose: Pose, params: CameraParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Camera position, forward and right unit vectors (floor plane) for a body pose."""
    f = np.array([math.cos(pose.theta_rad), math.sin(pose.theta_rad)])
    r = np.array([f[1], -f[0]])
    c = np.array([pose.x_m, pose.y_m]) + params.eye_forward_m * f + params.eye_right_m * r
    return c, f, r


class Camera:
    """A camera bound to one museum: the atlas and segment tables are built once."""

    def __init__(self, museum: Museum, params: CameraParams = CameraParams()) -> None:
        import cv2

        self.museum = museum
        self.params = p = params
        W, H = p.width_px, p.height_px
        self._f = p.focal_px
        self._s = ((np.arange(W) + 0.5 - W / 2) / self._f).astype(np.float64)
        self._s_max = float(np.abs(self._s).max())
        self._y = (np.arange(H, dtype=np.float32) + 0.5)[:, None]
        cy = H / 2
        # Floor and ceiling shade by row (distance fades towards the horizon).
        with np.errstate(divide="ignore"):
            d_floor = p.eye_height_m * self._f / np.maximum(self._y[:, 0] - cy, 1e-3)
            d_ceil = (
                (museum.wall_height_m - p.eye_height_m)
                * self._f
                / np.maximum(cy - self._y[:, 0], 1e-3)
            )
        self._floor = (p.floor_gray * self._fall(d_floor)).astype(np.float32)[:, None]
        self._ceil = (p.ceiling_gray * self._fall(d_ceil)).astype(np.float32)[:, None]
        self._floor_full = np.ascontiguousarray(np.broadcast_to(self._floor, (H, W)))
        self._ceil_full = np.ascontiguousarray(np.broadcast_to(self._ceil, (H, W)))

        arts = museum.artworks
        self._ids = [a.id for a in arts]
        # Walls: tall segments, shaded per wall and per room light.
        self._walls = np.ascontiguousarray(museum.walls, dtype=np.float64)
        mids = (self._walls[:, :2] + self._walls[:, 2:]) / 2
        wall_light = self._room_light(mids)
        normals = self._walls[:, 2:] - self._walls[:, :2]
        ang = np.arctan2(normals[:, 1], normals[:, 0])
        # Differently oriented walls are lit differently (one main light direction).
        self._wall_shade = (p.wall_gray * wall_light * (0.88 + 0.12 * np.cos(2 * ang))).astype(
            np.float32
        )

        paint = [i for i, a in enumerate(arts) if a.kind == "painting"]
        objs = [i for i, a in enumerate(arts) if a.kind != "painting"]
        self._paint_k = np.array(paint, dtype=np.int64)
        self._paint = np.array([arts[i].face for i in paint], dtype=np.float64).reshape(-1, 4)
        self._paint_n = np.array([arts[i].normal for i in paint]).reshape(-1, 2)
        # Low things: obstacles, pedestals, and the image faces of standing objects.
        segs, heights, shades, tex = [], [], [], []
        for o in museum.obstacles:
            s = polygon_segments(o.polygon)
            segs.append(s)
            heights += [o.height_m] * len(s)
            shades += [70.0] * len(s)
            tex += [-1] * len(s)
        for i in objs:
            a = arts[i]
            s = polygon_segments(a.footprint)
            segs.append(s)
            heights += [a.top_m] * len(s)
            shades += [150.0] * len(s)
            tex += [-1] * len(s)
            segs.append(a.face[None, :])
            heights.append(a.top_m)
            shades.append(160.0)
            tex.append(i)
        self._low = np.concatenate(segs, axis=0) if segs else np.zeros((0, 4))
        self._low_h = np.array(heights, dtype=np.float64)
        self._low_shade = np.array(shades, dtype=np.float32) * self._room_light(
            (self._low[:, :2] + self._low[:, 2:]) / 2
        ).astype(np.float32)
        self._low_tex = np.array(tex, dtype=np.int64)
        # One table for the single ray cast per frame: walls, then paintings, then low things.
        self._all = np.ascontiguousarray(
            np.concatenate([self._walls, self._paint, self._low], axis=0)
        )
        self._n_w, self._n_p = len(self._walls), len(self._paint)

        self._bottom = np.array([a.bottom_m for a in arts], dtype=np.float64)
        self._top = np.array([a.top_m for a in arts], dtype=np.float64)
        self._light = np.array([a.light for a in arts], dtype=np.float32) * self._room_light(
            np.array([a.centre_xy for a in arts]).reshape(-1, 2)
        ).astype(np.float32)
        # Mip-mapped texture atlas, flattened: level l has side S >> l.
        S = p.texture_px
        self._levels = max(1, int(math.log2(S)) - 3)
        bufs, self._lvl_off = [], np.zeros(self._levels, dtype=np.int64)
        base = []
        for a in arts:
            t = cv2.resize(a.image, (S, S), interpolation=cv2.INTER_AREA).astype(np.float32)
            b = max(1, int(round(p.frame_fraction * S))) if p.frame_fraction > 0 else 0
            if b:
                t[:b, :] = t[-b:, :] = t[:, :b] = t[:, -b:] = 35.0
            base.append(t)
        off = 0
        for lev in range(self._levels):
            side = S >> lev
            lv = [cv2.resize(t, (side, side), interpolation=cv2.INTER_AREA) for t in base]
            arr = np.stack(lv) if lv else np.zeros((0, side, side), np.float32)
            self._lvl_off[lev] = off
            bufs.append(arr.ravel())
            off += arr.size
        self._tex = np.concatenate(bufs) if bufs else np.zeros(1, np.float32)
        # Pre-drawn noise: one frame's worth is read at a random offset.
        n = W * H
        bank_rng = np.random.default_rng(0x5EED)
        self._noise = (p.noise_sd * bank_rng.standard_normal(3 * n)).astype(np.float32)

    def _fall(self, d: np.ndarray) -> np.ndarray:
        return 1.0 / (1.0 + (np.asarray(d) / self.params.light_falloff_m) ** 2)

    def _room_light(self, pts: np.ndarray) -> np.ndarray:
        light = np.ones(len(pts))
        for room in self.museum.rooms:
            light = np.where(points_in_polygon(pts, room.polygon), room.light, light)
        return light

    # ----------------------------------------------------------------------------------------

    def render(
        self, pose: Pose, *, people: np.ndarray | None = None, rng: RngLike = None
    ) -> np.ndarray:
        """The (H, W) uint8 image seen from ``pose`` (``people``: ``(P, 3)`` x, y, radius)."""
        return self._render(pose, people, rng, want_truth=False)[0]

    def frame(self, pose: Pose, *, people: np.ndarray | None = None, rng: RngLike = None) -> Frame:
        """The image plus the ground truth of the visible artworks."""
        img, ids, cols = self._render(pose, people, rng, want_truth=True)
        return Frame(img, self._truth(pose, ids, cols), ids)

    def _render(
        self, pose: Pose, people: np.ndarray | None, rng: RngLike, *, want_truth: bool
    ) -> tuple[np.ndarray, np.ndarray | None, tuple[np.ndarray | None, np.ndarray | None]]:
        import cv2

        p = self.params
        W, H = p.width_px, p.height_px
        fpx, cy, eye = self._f, H / 2, p.eye_height_m
        g = as_generator(rng) if (p.exposure_sd > 0 or p.noise_sd > 0) else None
        # Per-frame exposure, folded into every shade (cheaper than scaling the image).
        gain = float(np.exp(p.exposure_sd * g.standard_normal())) if p.exposure_sd > 0 else 1.0
        cam, fw, rt = camera_pose(pose, p)
        dirs = fw[None, :] + self._s[:, None] * rt[None, :]  # forward component 1: t is depth

        near = self._hits(cam, fw, rt, dirs)
        nw, npt = self._n_w, self._n_p
        z_w, iw, _ = near(0, nw)
        z_w = np.where(np.isfinite(z_w), z_w, 1e3)
        wall_col = np.where(iw >= 0, self._wall_shade[np.maximum(iw, 0)], p.wall_gray) * (
            gain * self._fall(z_w)
        )
        top_w = (cy - fpx * (self.museum.wall_height_m - eye) / z_w).astype(np.float32)
        bot_w = (cy + fpx * eye / z_w).astype(np.float32)
        Y = self._y
        img = np.empty((H, W), dtype=np.float32)
        img[:] = wall_col.astype(np.float32)[None, :]
        # cv2.copyTo with a mask is several times faster than a broadcasting np.where; each
        # works on the band of rows it can touch (writing through the row-slice view).
        Yc = Y[:, 0]
        rc = int(np.searchsorted(Yc, top_w.max(), side="left"))
        if rc > 0:
            ceil = self._ceil_full[:rc]
            cv2.copyTo(
                ceil * np.float32(gain) if gain != 1.0 else ceil,
                (Y[:rc] < top_w[None, :]).view(np.uint8),
                img[:rc],
            )
        rf = int(np.searchsorted(Yc, bot_w.min(), side="left"))
        if rf < H:
            floor = self._floor_full[rf:]
            cv2.copyTo(
                floor * np.float32(gain) if gain != 1.0 else floor,
                (Y[rf:] >= bot_w[None, :]).view(np.uint8),
                img[rf:],
            )

        ids = np.full((H, W), -1, dtype=np.int16) if want_truth else None
        col_top = np.full(W, np.inf, dtype=np.float32) if want_truth else None
        col_bot = np.full(W, -np.inf, dtype=np.float32) if want_truth else None

        # Paintings: hit no further than their wall, seen from the front.
        if npt:
            z_a, ia, ua = near(nw, nw + npt)
            ia_c = np.maximum(ia, 0)
            facing = np.einsum("ij,ij->i", dirs, self._paint_n[ia_c]) < 0
            cols = np.nonzero((ia >= 0) & (z_a <= z_w + 0.05) & facing)[0]
            if len(cols):
                k = self._paint_k[ia_c[cols]]
                self._draw_textured(img, ids, col_top, col_bot, cols, k, z_a[cols], ua[cols], gain)

        # Low things and people, nearer than the wall: drawn over the wall from the floor up.
        z_l, il, ul = near(nw + npt, len(self._all))
        if people is not None and len(people):
            ppl = np.asarray(people, dtype=np.float64).reshape(-1, 3)
            z_p, ip = ray_circles(cam[None, :], dirs, ppl[:, :2], ppl[:, 2])
            use_p = z_p < z_l
            z_l = np.where(use_p, z_p, z_l)
            il = np.where(use_p, -2 - ip, il)  # people coded as -2 - index
        cols = np.nonzero((il != -1) & (z_l < z_w))[0]
        if len(cols):
            z = z_l[cols]
            code = il[cols]
            person = code <= -2
            seg = np.maximum(code, 0)
            h = np.where(person, p.person_height_m, self._low_h[seg] if len(self._low_h) else 0.0)
            pid = np.maximum(-2 - code, 0)
            body = np.where(
                person,
                45.0 + 22.0 * (pid % 5),
                self._low_shade[seg] if len(self._low_shade) else 0.0,
            )
            fall = gain * self._fall(z)
            top_thing = cy - fpx * (h - eye) / z
            neck_row = cy - fpx * (p.person_height_m - 0.25 - eye) / z
            top = np.full(W, np.inf, dtype=np.float32)
            bot = np.full(W, -np.inf, dtype=np.float32)
            # People: a body up to the neck, then a narrower, lighter head.
            top[cols] = np.where(person, neck_row, top_thing)
            bot[cols] = cy + fpx * eye / z
            shade = np.empty((H, W), dtype=np.float32)
            shade[:] = np.bincount(cols, weights=body * fall, minlength=W).astype(np.float32)[
                None, :
            ]
            m = (Y >= top[None, :]) & (Y < bot[None, :])
            cv2.copyTo(shade, m.view(np.uint8), img)
            if person.any():
                centre = ppl[pid[person]]
                rel = centre[:, :2] - cam[None, :]
                d = dirs[cols[person]]
                off = np.abs(d[:, 0] * rel[:, 1] - d[:, 1] * rel[:, 0]) / np.hypot(d[:, 0], d[:, 1])
                head = off <= 0.55 * centre[:, 2]
                hcols = cols[person][head]
                htop = np.full(W, np.inf, dtype=np.float32)
                hbot = np.full(W, -np.inf, dtype=np.float32)
                htop[hcols] = top_thing[person][head]
                hbot[hcols] = neck_row[person][head]
                mh = (Y >= htop[None, :]) & (Y < hbot[None, :])
                shade[:] = (
                    np.float32(150.0)
                    * np.bincount(cols, weights=fall, minlength=W).astype(np.float32)[None, :]
                )
                cv2.copyTo(shade, mh.view(np.uint8), img)
                m |= mh
            if ids is not None:
                np.copyto(ids, np.int16(-1), where=m)
                # Columns where a low thing hides a painting completely: forget its extent there.
                covered = cols[~np.any(ids[:, cols] >= 0, axis=0)]
                col_top[covered] = np.inf
                col_bot[covered] = -np.inf
            tex = np.where(person, -1, self._low_tex[seg] if len(self._low_tex) else -1)
            tcols = np.nonzero(tex >= 0)[0]
            if len(tcols):
                self._draw_textured(
                    img,
                    ids,
                    col_top,
                    col_bot,
                    cols[tcols],
                    tex[tcols],
                    z[tcols],
                    ul[cols[tcols]],
                    gain,
                )

        if p.noise_sd > 0:
            n = W * H
            off = int(g.integers(0, len(self._noise) - n))
            img += self._noise[off : off + n].reshape(H, W)
        np.clip(img, 0, 255, out=img)
        return img.astype(np.uint8), ids, (col_top, col_bot)

    def _hits(
        self, cam: np.ndarray, fw: np.ndarray, rt: np.ndarray, dirs: np.ndarray
    ) -> Callable[[int, int], tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """:func:`ray_hits` of every column's ray on the segments some ray can reach (not
        behind the camera, not wholly outside the field of view: the others' ``t`` is ``inf``
        anyway). Returns ``nearest(lo, hi)``: :func:`nearest` over segments ``lo:hi``."""
        rel = self._all.reshape(-1, 2, 2) - cam[None, None, :]
        f = rel @ fw
        lat = rel @ rt
        sm = self._s_max
        kept = np.flatnonzero(
            ~(
                (f <= 0).all(axis=1)
                | (lat - sm * f > 1e-9).all(axis=1)
                | (lat + sm * f < -1e-9).all(axis=1)
            )
        )
        ts, us = ray_hits(cam, dirs, self._all[kept])

        def near(lo: int, hi: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            a, b = (int(i) for i in np.searchsorted(kept, [lo, hi]))
            tb, i, ub = nearest(ts, us, a, b)  # kept is sorted: lo:hi is the block a:b
            if b <= a:
                return tb, i, ub
            return tb, np.where(i >= 0, kept[a + np.maximum(i, 0)] - lo, -1), ub

        return near

    def _draw_textured(
        self,
        img: np.ndarray,
        ids: np.ndarray | None,
        col_top: np.ndarray | None,
        col_bot: np.ndarray | None,
        cols: np.ndarray,
        k: np.ndarray,
        z: np.ndarray,
        u: np.ndarray,
        gain: float,
    ) -> None:
        """Sample artwork ``k`` (per column) between its bottom and top heights."""
        p = self.params
        fpx, cy, eye = self._f, p.height_px / 2, p.eye_height_m
        top = (cy - fpx * (self._top[k] - eye) / z).astype(np.float32)
        bot = (cy - fpx * (self._bottom[k] - eye) / z).astype(np.float32)
        Yc = self._y[:, 0]
        # Only the rows some column covers (pixel centre y + 0.5 in [top, bot)).
        r0 = int(np.searchsorted(Yc, top.min(), side="left"))
        r1 = int(np.searchsorted(Yc, bot.max(), side="left"))
        if r1 <= r0:
            return
        Y = self._y[r0:r1]
        m = (Y >= top[None, :]) & (Y < bot[None, :])
        if not m.any():
            return
        if ids is not None:
            col_top[cols] = top
            col_bot[cols] = bot
        span = np.maximum(bot - top, 1e-6)
        S = p.texture_px
        lev = np.clip(np.floor(np.log2(np.maximum(S / span, 1.0))), 0, self._levels - 1).astype(
            np.int64
        )
        side = S >> lev
        v = (Y - top[None, :]) / span[None, :]  # (rows, cols) float32
        vi = np.minimum((v * side[None, :]).astype(np.int64), side - 1)
        ui = np.minimum((u * side).astype(np.int64), side - 1)
        base = self._lvl_off[lev] + k * side * side + ui  # per column
        idx = base[None, :] + vi * side[None, :]
        col_light = (self._light * np.float32(gain))[k] * self._fall(z).astype(np.float32)
        light = col_light[None, :] * (1.08 - 0.16 * v)
        vals = self._tex[np.where(m, idx, 0)] * light
        c0, c1 = int(cols[0]), int(cols[-1]) + 1
        if c1 - c0 == len(cols):  # contiguous columns: write through a view
            np.copyto(img[r0:r1, c0:c1], vals, where=m)
            if ids is not None:
                np.copyto(ids[r0:r1, c0:c1], np.broadcast_to(k.astype(np.int16), m.shape), where=m)
        else:
            sub = img[r0:r1][:, cols]
            np.copyto(sub, vals, where=m)
            img[r0:r1, cols] = sub
            if ids is not None:
                sid = ids[r0:r1][:, cols]
                np.copyto(sid, np.broadcast_to(k.astype(np.int16), m.shape), where=m)
                ids[r0:r1, cols] = sid

    def _truth(
        self, pose: Pose, ids: np.ndarray, cols_tb: tuple[np.ndarray, np.ndarray]
    ) -> list[VisibleArtwork]:
        p = self.params
        W, H = p.width_px, p.height_px
        col_top, col_bot = cols_tb
        counts = np.bincount(ids.ravel() + 1, minlength=len(self._ids) + 1)[1:]
        cam, fw, rt = camera_pose(pose, p)
        out = []
        for k in np.nonzero(counts)[0]:
            a = self.museum.artworks[k]
            present = np.nonzero(np.any(ids == k, axis=0))[0]
            xs = []
            for end in (a.face[:2], a.face[2:]):
                rel = end - cam
                zz, lat = float(rel @ fw), float(rel @ rt)
                xs.append(
                    W / 2 + self._f * lat / zz if zz > 1e-9 else (np.inf if lat > 0 else -np.inf)
                )
            # A column is present when its centre ray hits: the edge lies within half a pixel.
            x_lo = max(0.0, float(present[0]) - 0.5, min(xs))
            x_hi = min(float(W), float(present[-1]) + 1.5, max(xs))
            t = col_top[present]
            b = col_bot[present]
            y_lo = max(0.0, float(t[np.isfinite(t)].min())) if np.isfinite(t).any() else 0.0
            y_hi = min(float(H), float(b[np.isfinite(b)].max())) if np.isfinite(b).any() else 0.0
            out.append(
                VisibleArtwork(
                    a.id,
                    ((x_lo + x_hi) / 2, (y_lo + y_hi) / 2),
                    x_hi - x_lo,
                    y_hi - y_lo,
                    float(np.hypot(*(a.centre_xy - cam))),
                    float(counts[k]) / (W * H),
                )
            )
        out.sort(key=lambda v: -v.fraction_of_view)
        return out


def get_camera(museum: Museum, params: CameraParams = CameraParams()) -> Camera:
    """The museum's cached :class:`Camera` for these parameters."""
    key = ("camera", params)
    cam = museum._cache.get(key)
    if cam is None:
        cam = museum._cache[key] = Camera(museum, params)
    return cam


def render(
    museum: Museum,
    pose: Pose,
    *,
    people: np.ndarray | None = None,
    params: CameraParams = CameraParams(),
    rng: RngLike = None,
) -> np.ndarray:
    """Render the right-eye camera image (H, W) uint8 of ``museum`` seen from ``pose``."""
    return get_camera(museum, params).render(pose, people=people, rng=rng)


def render_frame(
    museum: Museum,
    pose: Pose,
    *,
    people: np.ndarray | None = None,
    params: CameraParams = CameraParams(),
    rng: RngLike = None,
) -> Frame:
    """Render and return the image with its ground truth (:class:`Frame`)."""
    return get_camera(museum, params).frame(pose, people=people, rng=rng)


def ground_truth(
    museum: Museum,
    pose: Pose,
    *,
    people: np.ndarray | None = None,
    params: CameraParams = CameraParams(),
) -> list[VisibleArtwork]:
    """What artworks are visible from ``pose``, where and how large (noise-free)."""
    return get_camera(museum, params.noiseless).frame(pose, people=people).truth
