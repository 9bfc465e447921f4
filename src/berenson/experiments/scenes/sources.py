"""Where the artworks and textures come from: scikit-image's bundled images, folders, COIL-100;
wall textures and placards."""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import cv2
import numpy as np

from berenson.errors import BerensonError
from berenson.experiments.scenes.params import _COIL_RE, BUILTIN_ARTWORKS, BUILTIN_TEXTURES, Range
from berenson.io import is_image_path, read_image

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
