"""Building a scene set: checks, the output folder, labels, ``build_scenes`` and ``preview``."""

from __future__ import annotations

import contextlib
import csv
import io
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict
from pathlib import Path

import cv2
import numpy as np

from berenson import __version__
from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.experiments.scenes.builders import _CoilBuilder, _WallBuilder
from berenson.experiments.scenes.params import (
    CSV_HEADER,
    FORMAT_VERSION,
    KINDS,
    LABELS,
    SceneObject,
    SceneParams,
    SceneSet,
)
from berenson.experiments.scenes.sources import (
    _builtin_artworks,
    _coil_objects,
    _default_source,
    _folder_artworks,
)
from berenson.io import read_image, write_image, write_json, write_text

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
