"""The two scene builders: COIL objects on a table among others, paintings on a museum wall."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from berenson.errors import BerensonError
from berenson.experiments.scenes.compose import (
    _project,
    camera_effects,
    compose_scene,
    mask_centroid,
    object_mask,
    paste_on_wall,
    view_wall,
    wall_homography,
)
from berenson.experiments.scenes.params import BUILTIN_ARTWORKS, BUILTIN_TEXTURES, SceneParams
from berenson.experiments.scenes.sources import (
    _Artwork,
    _placard,
    _texture_from,
    _wall,
    _WallBank,
    builtin_image,
)
from berenson.io import read_image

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
