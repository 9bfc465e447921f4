"""A simulated partner: a person who imitates the robot's expression, as in the imitation game.

The partner shows a face image of the expression it imitates, after a reaction delay, with
what a webcam at arm's length gives: the head moves a little (a pose drawn for each imitation
plus a slow sway), the face's scale changes, the lighting varies (gain and a side gradient)
and the sensor adds noise. A settable share of imitations is wrong (another expression) or
absent (the partner looks away: the frame shows the background only, the face out of view).
Before its first reaction the partner is neutral.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import cv2
import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.social.expressions import VALUES
from berenson.social.faces import FaceSet


@dataclass(frozen=True)
class PartnerParams:
    """How the partner imitates and how the camera sees it.

    Attributes
    ----------
    delay_s, delay_sd_s : reaction delay (mean and sd; never below 0).
    wrong_share : share of imitations showing another expression (drawn uniformly).
    absent_share : share of imitations where the face is out of view.
    shift_px : sd of the head's position per imitation (frame pixels).
    sway_px, sway_hz : amplitude and rate of the slow head sway within an imitation.
    rotation_deg : sd of the head's roll per imitation.
    scale_sd : sd of the face's relative scale per imitation (distance to the camera).
    gain_sd : sd of the lighting gain per imitation.
    gradient_sd : sd of the side-lighting gradient (share of full grey across the frame).
    noise_sd : sensor noise per frame (grey levels).
    width_px, height_px : camera frame size.
    """

    delay_s: float = 0.5
    delay_sd_s: float = 0.15
    wrong_share: float = 0.0
    absent_share: float = 0.0
    shift_px: float = 6.0
    sway_px: float = 2.0
    sway_hz: float = 0.4
    rotation_deg: float = 3.0
    scale_sd: float = 0.04
    gain_sd: float = 0.1
    gradient_sd: float = 0.1
    noise_sd: float = 2.0
    width_px: int = 320
    height_px: int = 240

    def __post_init__(self) -> None:
        for name in ("wrong_share", "absent_share"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {v}")
        if self.wrong_share + self.absent_share > 1.0:
            raise ValueError("wrong_share + absent_share must be <= 1")
        for name in ("delay_s", "delay_sd_s", "shift_px", "sway_px", "sway_hz", "rotation_deg",
                     "scale_sd", "gain_sd", "gradient_sd", "noise_sd"):  # fmt: skip
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be >= 0, got {v}")
        if self.width_px < 16 or self.height_px < 16:
            raise ValueError("width_px and height_px must be >= 16")


@dataclass(frozen=True)
class Imitation:
    """One reaction of the partner: from ``t_s`` on it shows ``value`` (None: absent)."""

    t_s: float
    meant: str
    value: str | None
    image: int
    pose: tuple[float, float, float, float]  # dx px, dy px, roll deg, scale
    light: tuple[float, float]  # gain, gradient
    phase: float


class Partner:
    """One person imitating the robot.

    Parameters
    ----------
    faces : FaceSet
        Face images; the partner uses those of ``person``.
    person : str
        Who the partner is (must have an image of every expression).
    params : PartnerParams
    rng : seed or Generator (same seed, same partner).
    """

    def __init__(
        self,
        faces: FaceSet,
        person: str,
        params: PartnerParams | None = None,
        rng: RngLike = None,
    ) -> None:
        self.params = params or PartnerParams()
        self.person = person
        self.images = {v: [f.image for f in faces.of(person, v)] for v in VALUES}
        lacking = [v for v, imgs in self.images.items() if not imgs]
        if lacking:
            raise ValueError(f"person {person!r} has no image of {', '.join(lacking)}")
        self.rng = as_generator(rng)
        self.imitations: list[Imitation] = []
        self._times: list[float] = []
        self._background = self._make_background()
        self._start = self._draw("neutral", "neutral", 0.0, absent=False)

    def _make_background(self) -> np.ndarray:
        # What the camera sees when the face is out of view: the borders of the person's
        # images, smeared (the room behind).
        img = self._fit(self.images["neutral"][0])
        edge = np.concatenate([img[:, :8].ravel(), img[:, -8:].ravel()])
        return np.full_like(img, float(np.median(edge)))

    def _fit(self, image: np.ndarray) -> np.ndarray:
        p = self.params
        img = np.asarray(image, dtype=np.float32)
        if img.ndim == 3:
            img = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
        if img.shape != (p.height_px, p.width_px):
            img = cv2.resize(img, (p.width_px, p.height_px), interpolation=cv2.INTER_AREA)
        return img

    def _draw(self, meant: str, value: str | None, t_s: float, *, absent: bool) -> Imitation:
        p, g = self.params, self.rng
        v = None if absent else value
        n_img = len(self.images[v]) if v is not None else 1
        return Imitation(
            t_s=t_s, meant=meant, value=v, image=int(g.integers(n_img)),
            pose=(float(g.normal(0, p.shift_px)), float(g.normal(0, p.shift_px)),
                  float(g.normal(0, p.rotation_deg)), float(np.exp(g.normal(0, p.scale_sd)))),
            light=(float(np.exp(g.normal(0, p.gain_sd))), float(g.normal(0, p.gradient_sd))),
            phase=float(g.uniform(0, 2 * np.pi)),
        )  # fmt: skip

    # -- behaviour ---------------------------------------------------------------------
    def react(self, t_s: float, robot_value: str) -> Imitation:
        """The robot started showing ``robot_value`` at ``t_s``: plan the imitation."""
        if robot_value not in VALUES:
            raise ValueError(f"unknown value {robot_value!r}")
        p, g = self.params, self.rng
        delay = max(0.0, float(g.normal(p.delay_s, p.delay_sd_s)))
        shown = self._shown(robot_value)
        im = self._draw(robot_value, shown, t_s + delay, absent=shown is None)
        i = bisect.bisect_right(self._times, im.t_s)
        self._times.insert(i, im.t_s)
        self.imitations.insert(i, im)
        return im

    def current(self, t_s: float) -> Imitation:
        """The imitation shown at ``t_s``."""
        i = bisect.bisect_right(self._times, t_s) - 1
        return self.imitations[i] if i >= 0 else self._start

    def expression_at(self, t_s: float) -> str | None:
        """The expression the partner shows at ``t_s`` (None: face out of view)."""
        return self.current(t_s).value

    def frame(self, t_s: float) -> np.ndarray:
        """The camera frame at ``t_s`` (grey uint8, ``height x width``)."""
        return self.render(self.current(t_s), t_s)

    def render(self, im: Imitation, t_s: float) -> np.ndarray:
        """A frame of imitation ``im`` at time ``t_s`` (sway and noise change with time)."""
        p = self.params
        if im.value is None:
            img = self._background.copy()
        else:
            src = self._fit(self.images[im.value][im.image])
            dx, dy, roll, scale = im.pose
            sway = p.sway_px * math.sin(2 * math.pi * p.sway_hz * t_s + im.phase)
            c = ((p.width_px - 1) / 2.0, (p.height_px - 1) / 2.0)
            m = cv2.getRotationMatrix2D(c, roll, scale)
            m[0, 2] += dx + sway
            m[1, 2] += dy + 0.5 * sway
            img = cv2.warpAffine(src, m, (p.width_px, p.height_px), flags=cv2.INTER_LINEAR,
                                 borderMode=cv2.BORDER_REPLICATE)  # fmt: skip
        gain, grad = im.light
        ramp = np.linspace(-0.5, 0.5, p.width_px, dtype=np.float32)[None, :] * (grad * 255.0)
        img = img * gain + ramp
        if p.noise_sd > 0:
            seed = (int(round(t_s * 1000.0)) * 7919 + int(im.phase * 1e6)) % (2**32)
            img = img + np.random.default_rng(seed).normal(0, p.noise_sd, img.shape)
        return np.clip(img, 0, 255).astype(np.uint8)

    def _shown(self, meant: str) -> str | None:
        """What the face shows when ``meant`` is meant: ``None`` (absent) with
        ``absent_share``, another value (uniformly) with ``wrong_share``, else ``meant``."""
        p, g = self.params, self.rng
        u = float(g.random())
        if u < p.absent_share:
            return None
        if u < p.absent_share + p.wrong_share:
            others = [v for v in VALUES if v != meant]
            return others[int(g.integers(len(others)))]
        return meant

    def show(self, value: str, *, frames: int, frame_hz: float) -> list[np.ndarray]:
        """The partner shows ``value`` (a visitor's judgement) for ``frames`` frames: no delay
        (the robot reads once the face is set), wrong and absent shares as in imitation."""
        g = self.rng
        shown = self._shown(value)
        im = self._draw(value, shown, 0.0, absent=shown is None)
        t0 = float(g.uniform(0, 1000.0))
        return [self.render(im, t0 + k / frame_hz) for k in range(frames)]
