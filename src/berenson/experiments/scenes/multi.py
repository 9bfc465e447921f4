"""Multi-object scenes: the views where normalisation and competition have work to do.

The seeds built normalisation and competition for views that hold several learned objects of
different values, among textured clutter whose views generalise with weak, mixed values (their
Fig. 6: a negative pentagon seen through five views beside a positive triangle seen through
three). The other scene kinds put one learned object in each view; this one puts two or three:

- **targets** (``n_objects``, default 6): artworks taught with one value each (positive,
  negative or surprise, balanced); each test view has one target, whose value and centre are
  the row's ``label``, ``x``, ``y`` (and its name the ``target`` column);
- **neutral objects** (walls, doors: ``n_neutral``): artworks taught *neutral*;
- **two-valued objects** (``n_two_valued``): each learning image taught positive, then the
  same image again negative (re-teaching), so that the same neurons carry two values;
- **clutter**: heavily textured backgrounds (two of scikit-image's textures blended, with
  random shapes), taught neutral in ``learn_per_object`` bare views when ``teach_clutter``.

A test view holds its target and one or two distractors drawn from the others (a neutral
object, a two-valued one, or a target of another value), shown larger than the target so that
they take more focus points. The ``case`` column names the distractors' roles and ``others``
lists them as ``name:label@x,y``.

Sources: ``multi`` uses scikit-image's bundled images (no shared data) or ``--source DIR`` (a
folder of images); ``multi-paintings`` the shared dev paintings.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import cv2
import numpy as np

from berenson import __version__
from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.experiments.scenes.build import _check_counts, _prepare_out, _progress
from berenson.experiments.scenes.compose import frame_painting
from berenson.experiments.scenes.params import BUILTIN_TEXTURES, SceneObject, SceneSet
from berenson.experiments.scenes.sources import (
    _builtin_artworks,
    _folder_artworks,
    _texture_from,
    builtin_image,
)
from berenson.io import write_image, write_json, write_text

KINDS = ("multi", "multi-paintings")
TARGET_LABELS = ("positive", "negative", "surprise")
LABELS = ("positive", "negative", "neutral", "surprise")
CSV_HEADER = ("image", "label", "x", "y", "object", "target", "case", "others")
FORMAT_VERSION = 2  # 2: two-valued objects re-taught on the same image

Range = tuple[float, float]


@dataclass(frozen=True)
class MultiParams:
    """Geometry of the multi-object scenes (sizes as fractions of the frame height).

    Parameters
    ----------
    width_px, height_px : frame size (the seeds' 320 x 240).
    n_neutral, n_two_valued : objects taught neutral, and taught both positive and negative.
    learn_height : the object's height when learning (centred by the teacher).
    target_height, distractor_height : heights in the test views; distractors are shown
        larger, so they take more focus points than the target.
    three_objects : share of the test views with two distractors instead of one.
    clutter_contrast : contrast of the background textures (1: as scikit-image ships them).
    teach_clutter : teach ``learn_per_object`` bare clutter views as neutral (the seeds'
        walls taught neutral).
    noise_sd : grey-level sd of the camera noise.
    """

    width_px: int = 320
    height_px: int = 240
    n_neutral: int = 2
    n_two_valued: int = 2
    learn_height: Range = (0.42, 0.5)
    target_height: Range = (0.36, 0.46)
    distractor_height: Range = (0.5, 0.62)
    three_objects: float = 0.4
    clutter_contrast: Range = (0.7, 1.1)
    teach_clutter: bool = True
    noise_sd: float = 3.0

    def __post_init__(self) -> None:
        if self.width_px < 64 or self.height_px < 64:
            raise ValueError("width_px and height_px must be >= 64")
        if self.n_neutral < 0 or self.n_two_valued < 0 or self.n_neutral + self.n_two_valued < 1:
            raise ValueError("n_neutral and n_two_valued must be >= 0, one of them >= 1")
        for name in ("learn_height", "target_height", "distractor_height", "clutter_contrast"):
            lo, hi = getattr(self, name)
            if not 0 < lo <= hi:
                raise ValueError(f"{name} must be 0 < low <= high, got {(lo, hi)}")
        for name in ("learn_height", "target_height", "distractor_height"):
            if getattr(self, name)[1] > 0.8:
                raise ValueError(f"{name} must stay <= 0.8 of the frame height")
        if not 0.0 <= self.three_objects <= 1.0:
            raise ValueError(f"three_objects must be in [0, 1], got {self.three_objects}")
        if self.noise_sd < 0:
            raise ValueError(f"noise_sd must be >= 0, got {self.noise_sd}")


@dataclass(frozen=True)
class _Item:
    name: str
    role: str  # "target", "neutral" or "two-valued"
    label: str  # the target's value; "neutral"; "positive+negative"
    source: str
    image: np.ndarray  # uint8 grey


def clutter(rng: np.random.Generator, shape: tuple[int, int], params: MultiParams) -> np.ndarray:
    """A heavily textured background: two bundled textures blended, with random shapes."""
    h, w = shape
    names = rng.choice(len(BUILTIN_TEXTURES), size=2, replace=False)
    a, b = (
        _texture_from(builtin_image(BUILTIN_TEXTURES[int(i)]), rng, shape,
                      contrast=params.clutter_contrast, zoom=(0.6, 1.4))
        for i in names
    )  # fmt: skip
    mix = cv2.resize(rng.uniform(0, 1, (3, 4)).astype(np.float32), (w, h), cv2.INTER_CUBIC)
    img = np.clip(mix, 0, 1) * a + (1 - np.clip(mix, 0, 1)) * b
    for _ in range(int(rng.integers(4, 9))):  # clutter: boxes and blobs of other greys
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        level = float(rng.uniform(20, 235))
        if rng.random() < 0.5:
            dx, dy = int(rng.integers(8, 40)), int(rng.integers(8, 40))
            cv2.rectangle(img, (x - dx, y - dy), (x + dx, y + dy), level, -1)
        else:
            axes = (int(rng.integers(6, 30)), int(rng.integers(6, 30)))
            cv2.ellipse(img, (x, y), axes, float(rng.uniform(0, 180)), 0, 360, level, -1)
    return img.astype(np.float32)


def _sized(item: _Item, height_px: float, rng: np.random.Generator) -> np.ndarray:
    """The framed artwork at ``height_px`` (width by its aspect, capped at 1.5 heights)."""
    src = item.image
    h = max(16, round(height_px))
    w = max(16, min(round(1.5 * h), round(h * src.shape[1] / src.shape[0])))
    art = cv2.resize(src.astype(np.float32), (w, h), interpolation=cv2.INTER_AREA)
    art = art * float(rng.uniform(0.85, 1.1))
    return frame_painting(art, frame_px=max(2, h // 20))


def _paste(img: np.ndarray, art: np.ndarray, centre: tuple[float, float]) -> np.ndarray:
    """Paste ``art`` with its centre at ``centre`` (clipped at the frame's border)."""
    h, w = art.shape
    x0, y0 = round(centre[0] - (w - 1) / 2), round(centre[1] - (h - 1) / 2)
    H, W = img.shape
    xa, ya, xb, yb = max(0, x0), max(0, y0), min(W, x0 + w), min(H, y0 + h)
    if xa < xb and ya < yb:
        img[ya:yb, xa:xb] = art[ya - y0 : yb - y0, xa - x0 : xb - x0]
    return img


def _finish(img: np.ndarray, rng: np.random.Generator, params: MultiParams) -> np.ndarray:
    if params.noise_sd > 0:
        img = img + rng.normal(0, params.noise_sd, img.shape).astype(np.float32)
    return np.clip(img, 0, 255).astype(np.uint8)


def _place(
    rng: np.random.Generator, sizes: Sequence[tuple[int, int]], shape: tuple[int, int]
) -> list[tuple[float, float]] | None:
    """Centres for boxes of ``sizes`` (w, h) inside ``shape``, overlapping by < 10 %."""
    H, W = shape
    out: list[tuple[float, float, int, int]] = []
    for w, h in sizes:
        for _ in range(60):
            lo_x, hi_x = min(w / 2, W / 2), max(W - w / 2, W / 2)
            lo_y, hi_y = min(h / 2, H / 2), max(H - h / 2, H / 2)
            cx, cy = float(rng.uniform(lo_x, hi_x)), float(rng.uniform(lo_y, hi_y))
            ok = True
            for ox, oy, ow, oh in out:
                ix = max(0.0, min(cx + w / 2, ox + ow / 2) - max(cx - w / 2, ox - ow / 2))
                iy = max(0.0, min(cy + h / 2, oy + oh / 2) - max(cy - h / 2, oy - oh / 2))
                if ix * iy > 0.1 * min(w * h, ow * oh):
                    ok = False
                    break
            if ok:
                out.append((cx, cy, w, h))
                break
        else:
            return None
    return [(x, y) for x, y, _, _ in out]


def _items(kind: str, source: Path | None, n_targets: int, params: MultiParams,
           rng: np.random.Generator) -> list[_Item]:  # fmt: skip
    from berenson.io import read_image

    if kind == "multi" and source is None:
        arts = _builtin_artworks()
    else:
        if source is None:
            from berenson.paths import dev_data_dir

            source = dev_data_dir() / "aic-paintings"
        arts = _folder_artworks(source, "--source")
    need = n_targets + params.n_neutral + params.n_two_valued
    if need > len(arts):
        raise BerensonError(
            f"asks for {need} objects ({n_targets} targets, {params.n_neutral} neutral, "
            f"{params.n_two_valued} two-valued) but the source has {len(arts)} images",
            path="--objects",
        )
    chosen = [arts[i] for i in sorted(rng.choice(len(arts), size=need, replace=False))]
    order = rng.permutation(need)
    labels = [TARGET_LABELS[i % len(TARGET_LABELS)] for i in rng.permutation(n_targets)]
    items = []
    for k, j in enumerate(order):
        a = chosen[int(j)]
        if k < n_targets:
            role, label = "target", labels[k]
        elif k < n_targets + params.n_neutral:
            role, label = "neutral", "neutral"
        else:
            role, label = "two-valued", "positive+negative"
        img = a.load()
        if not isinstance(img, np.ndarray):
            img = read_image(a.source)
        g = np.asarray(img)
        if g.ndim == 3:
            g = cv2.cvtColor(g[..., :3].astype(np.uint8), cv2.COLOR_RGB2GRAY)
        items.append(_Item(a.name, role, label, a.source, g.astype(np.uint8)))
    return items


def finish_scene_set(
    out: Path,
    json_path: Path,
    meta: dict,
    objects: tuple[SceneObject, ...],
    learn_rows: list[tuple],
    test_rows: list[tuple],
) -> SceneSet:
    """Write a multi-object set's two CSVs, then its metadata marked complete (last, so an
    interrupted build is never taken for a finished one); the :class:`SceneSet`."""
    write_text(out / "learn.csv", _csv(learn_rows, CSV_HEADER[:5]))
    write_text(out / "test.csv", _csv(test_rows, CSV_HEADER))
    meta.update({"complete": True, "n_learn": len(learn_rows), "n_test": len(test_rows)})
    write_json(json_path, meta)
    return SceneSet(out, out / "learn.csv", out / "test.csv", json_path, objects,
                    len(learn_rows), len(test_rows), LABELS)  # fmt: skip


def _csv(rows: list[tuple], header: Sequence[str]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([f"{v:.1f}" if isinstance(v, float) else v for v in r])
    return buf.getvalue()


def build_multi_scenes(
    out_dir: str | Path,
    *,
    kind: str = "multi",
    source: str | Path | None = None,
    n_objects: int = 6,
    learn_per_object: int = 10,
    test_per_object: int = 20,
    params: MultiParams | None = None,
    rng: RngLike = None,
    progress: bool = True,
    overwrite: bool = False,
) -> SceneSet:
    """Build a multi-object benchmark: images, ``learn.csv``, ``test.csv``, ``scenes.json``.

    ``n_objects`` targets get ``test_per_object`` test views each; every object (targets,
    neutral, two-valued) gets ``learn_per_object`` learning images, centred; the clutter
    gets as many bare neutral ones (``teach_clutter``). Same seed, same files.
    """
    if kind not in KINDS:
        raise BerensonError(
            f"unknown kind {kind!r} (choose from {', '.join(KINDS)})", path="--kind"
        )
    _check_counts(n_objects, learn_per_object, test_per_object)
    p = params or MultiParams()
    seed = int(rng) if isinstance(rng, int | np.integer) and not isinstance(rng, bool) else None
    g_items, g_learn, g_test = as_generator(rng).spawn(3)
    src = Path(source) if source is not None else None
    items = _items(kind, src, n_objects, p, g_items)
    targets = [i for i in items if i.role == "target"]
    shape = (p.height_px, p.width_px)

    out = Path(out_dir)
    _prepare_out(out, overwrite)
    objects = tuple(SceneObject(i.name, i.label, i.source) for i in items)
    meta = {
        "format_version": FORMAT_VERSION, "berenson_version": __version__, "complete": False,
        "kind": kind, "source": None if src is None and kind == "multi" else str(src),
        "n_objects": n_objects, "learn_per_object": learn_per_object,
        "test_per_object": test_per_object, "labels": list(LABELS), "seed": seed,
        "size_px": [p.width_px, p.height_px], "params": asdict(p),
        "objects": [{**asdict(o), "role": i.role} for o, i in zip(objects, items, strict=True)],
    }  # fmt: skip
    json_path = out / "scenes.json"
    write_json(json_path, meta)
    learn_rows: list[tuple] = []
    test_rows: list[tuple] = []
    n_clutter = learn_per_object if p.teach_clutter else 0
    total = len(items) * learn_per_object + n_clutter + n_objects * test_per_object
    cx, cy = (p.width_px - 1) / 2.0, (p.height_px - 1) / 2.0
    with _progress(progress, total, f"building {kind} scenes") as advance:
        for item, ig in zip(items, g_learn.spawn(len(items)), strict=True):
            for k, g in enumerate(ig.spawn(learn_per_object)):
                label = item.label
                reteach = item.role == "two-valued" and k % 2 == 1
                if item.role == "two-valued":
                    # re-teaching: the same image taught positive, then negative, so that the
                    # same neurons learn both values (a new image would recruit new neurons
                    # at the learning vigilance 0.98 and nothing would dissociate)
                    label = "negative" if reteach else "positive"
                if not reteach:
                    art = _sized(item, p.height_px * float(g.uniform(*p.learn_height)), g)
                    centre = (cx + float(g.uniform(-4, 4)), cy + float(g.uniform(-4, 4)))
                    img = _finish(_paste(clutter(g, shape, p), art, centre), g, p)
                rel = f"learn/{item.name}_{k:03d}.png"
                write_image(out / rel, img)
                learn_rows.append((rel, label, float(centre[0]), float(centre[1]), item.name))
                advance()
        for k, g in enumerate(g_learn.spawn(n_clutter)):
            rel = f"learn/clutter_{k:03d}.png"
            write_image(out / rel, _finish(clutter(g, shape, p), g, p))
            learn_rows.append((rel, "neutral", cx, cy, "clutter"))
            advance()
        for t, tg in zip(targets, g_test.spawn(len(targets)), strict=True):
            others_pool = [i for i in items if i is not t and i.label != t.label]
            for k, g in enumerate(tg.spawn(test_per_object)):
                n_d = 2 if g.random() < p.three_objects else 1
                idx = g.choice(len(others_pool), size=min(n_d, len(others_pool)), replace=False)
                distractors = [others_pool[int(i)] for i in idx]
                arts = [_sized(t, p.height_px * float(g.uniform(*p.target_height)), g)]
                arts += [_sized(d, p.height_px * float(g.uniform(*p.distractor_height)), g)
                         for d in distractors]  # fmt: skip
                centres = None
                while centres is None:
                    centres = _place(g, [(a.shape[1], a.shape[0]) for a in arts], shape)
                    if centres is None:  # too crowded: shrink the distractors and retry
                        arts = [arts[0]] + [cv2.resize(a, None, fx=0.85, fy=0.85) for a in arts[1:]]
                img = clutter(g, shape, p)
                for a, c in zip(arts, centres, strict=True):
                    _paste(img, a, c)
                rel = f"test/{t.name}_{k:03d}.png"
                write_image(out / rel, _finish(img, g, p))
                case = "+".join(
                    d.role if d.role != "target" else "other-value" for d in distractors
                )
                others = ";".join(f"{d.name}:{d.label}@{c[0]:.1f},{c[1]:.1f}"
                                  for d, c in zip(distractors, centres[1:], strict=True))  # fmt: skip
                test_rows.append((rel, t.label, float(centres[0][0]), float(centres[0][1]),
                                  t.name, t.name, case, others))  # fmt: skip
                advance()
    return finish_scene_set(out, json_path, meta, objects, learn_rows, test_rows)


__all__ = ["CSV_HEADER", "FORMAT_VERSION", "KINDS", "MultiParams", "build_multi_scenes", "clutter"]
