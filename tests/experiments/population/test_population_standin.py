"""A tiny stand-in robot for the population tests (not the Brain: fast and simple).

It has the Brain API the study uses: ``learn(image, label, centre=None, eps1=...)``,
``answer(image).label``, ``scan(image, n_points)`` with x, y, label per focus point.
Local views are 7x7 patches of a 32x24 thumbnail around salient points; a nearest-prototype
memory with a vigilance (recruit when far) and an LMS value vector per prototype (eps1).
Other test files load this module by path under the name ``population_standin`` so that
worker processes (fork) and Dask threads find the factory ``population_standin:StandIn``.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import cv2
import numpy as np

HERE = Path(__file__).resolve()
LABELS = ("positive", "negative", "neutral", "surprise")


def load() -> object:
    """Import this file as ``population_standin`` (idempotent) and return the module."""
    if "population_standin" in sys.modules:
        return sys.modules["population_standin"]
    spec = importlib.util.spec_from_file_location("population_standin", HERE)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["population_standin"] = mod
    spec.loader.exec_module(mod)
    return mod


def focus_points(image, *, n_points=200, radius_px=20.0):
    """Cheap salient points (x, y) of a 320x240 frame: local maxima of the gradient."""
    f = image.astype(np.float32)
    mag = cv2.GaussianBlur(
        cv2.magnitude(cv2.Sobel(f, cv2.CV_32F, 1, 0), cv2.Sobel(f, cv2.CV_32F, 0, 1)), (0, 0), 2
    )
    peaks = (mag == cv2.dilate(mag, np.ones((3, 3), np.uint8))) & (mag > 0)
    ys, xs = np.nonzero(peaks)
    order = np.lexsort((xs, ys, -mag[ys, xs]))
    cand = np.stack([xs[order], ys[order]], axis=1).astype(float)
    alive = np.ones(len(cand), bool)
    chosen = []
    while len(chosen) < n_points and alive.any():
        i = int(np.flatnonzero(alive)[0])
        chosen.append(cand[i])
        alive &= ((cand - cand[i]) ** 2).sum(axis=1) > radius_px**2
    return np.array(chosen).reshape(-1, 2)


class StandIn:
    """Nearest-prototype robot with a vigilance and LMS values."""

    frame_size = (320, 240)

    def __init__(self, *, labels=LABELS, rng=None, vigilance=0.12, die_once=None):
        self.labels = tuple(labels)
        self.rng = np.random.default_rng(rng)
        self.vigilance = vigilance
        self.w = np.zeros((0, 49))
        self.v = np.zeros((0, len(self.labels)))
        self._die_once = die_once

    def _views(self, image, n, central=False):
        frame = cv2.resize(image, self.frame_size, interpolation=cv2.INTER_AREA)
        pts = focus_points(frame, n_points=n * 4 if central else n)
        if central:
            keep = (np.abs(pts[:, 0] - 160) < 80) & (np.abs(pts[:, 1] - 120) < 60)
            pts = pts[keep][:n] if keep.any() else pts[:n]
        small = np.pad(cv2.resize(frame, (32, 24), interpolation=cv2.INTER_AREA), 3, mode="edge")
        sx = np.clip((pts[:, 0] / 10).astype(int), 0, 31)
        sy = np.clip((pts[:, 1] / 10).astype(int), 0, 23)
        off = np.arange(7)
        patches = small[
            sy[:, None, None] + off[None, :, None], sx[:, None, None] + off[None, None, :]
        ]
        return pts, patches.reshape(len(pts), 49).astype(float) / 255.0

    def _nearest(self, views):
        d = np.abs(views[:, None, :] - self.w[None, :, :]).mean(axis=2)
        return d.argmin(axis=1), d.min(axis=1)

    def learn(self, image, label, centre=None, eps1=0.3):
        if self._die_once is not None and not os.path.exists(self._die_once):
            Path(self._die_once).write_text("died")
            os._exit(13)  # a worker dying mid-run
        _, views = self._views(image, 5, central=True)
        target = np.eye(len(self.labels))[self.labels.index(label)]
        for view in views:
            if len(self.w):
                j, dist = self._nearest(view[None])
                j, dist = int(j[0]), float(dist[0])
            if not len(self.w) or dist > self.vigilance:
                self.w = np.vstack([self.w, view + self.rng.normal(0, 1e-3, view.shape)])
                self.v = np.vstack([self.v, np.zeros(len(self.labels))])
                j = len(self.w) - 1
            self.v[j] += eps1 * (target - self.v[j])

    def _labels_of(self, views):
        if not len(self.w):
            return np.array(["neutral"] * len(views), dtype=object)
        j, _ = self._nearest(views)
        return np.array(self.labels, dtype=object)[self.v[j].argmax(axis=1)]

    def scan(self, image, n_points=200):
        pts, views = self._views(image, n_points)
        labs = self._labels_of(views)
        return [SimpleNamespace(x=x, y=y, label=lab) for (x, y), lab in zip(pts, labs, strict=True)]

    def answer(self, image):
        _, views = self._views(image, 15)
        labs = list(self._labels_of(views))
        return SimpleNamespace(label=max(self.labels, key=labs.count))

    def copy(self):
        other = StandIn(labels=self.labels, rng=self.rng, vigilance=self.vigilance)
        other.w, other.v = self.w.copy(), self.v.copy()
        return other


def test_standin_learns_what_it_sees():
    img = (np.indices((120, 160)).sum(axis=0) % 37 * 6).astype(np.uint8)
    r = StandIn(rng=0)
    r.learn(img, "negative")
    assert r.answer(img).label == "negative"
    pts = r.scan(img, n_points=10)
    assert 1 <= len(pts) <= 10 and all(p.label in LABELS for p in pts)
