"""Museum scenes: the simulated camera's own views, several artworks in the frame.

Learning follows the visit's teaching (``experiments/visit/run.py``): one visitor's judgement
(positive or negative) of every artwork of the museum, the robot centred on each artwork from
the teaching poses, and views of walls, floor and benches along the route taught neutral.
Test views are taken from random poses in front of an artwork (1.5-4.5 m, up to 1.5 m aside,
the camera turned up to 20 degrees off it); only views in which at least two artworks show
(each covering ``min_fraction`` of the frame) are kept. The artwork the camera was turned to
is the target: its judgement and its visible centre (the camera's ground truth) are the row's
``label``, ``x``, ``y``; ``target`` names it, ``case`` gives how many artworks show and
whether one of another value is among them, and ``others`` lists them as ``id:value@x,y``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from berenson import __version__
from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.experiments.scenes.build import _prepare_out, _progress
from berenson.experiments.scenes.multi import LABELS, finish_scene_set
from berenson.experiments.scenes.params import SceneObject, SceneSet
from berenson.io import write_image, write_json

FORMAT_VERSION = 1


def build_museum_scenes(
    out_dir: str | Path,
    *,
    test_views: int = 200,
    min_fraction: float = 0.01,
    rng: RngLike = None,
    progress: bool = True,
    overwrite: bool = False,
) -> SceneSet:
    """Render the built-in museum's teaching and test views (see the module doc)."""
    from berenson.body.robot import Pose
    from berenson.experiments.visit.run import VisitParams, _teaching_poses, teaching_judgements
    from berenson.world.camera import get_camera
    from berenson.world.museum import default_museum
    from berenson.world.sim import SimParams

    if isinstance(test_views, bool) or not isinstance(test_views, int) or test_views < 1:
        raise BerensonError(
            f"must be a positive whole number, got {test_views!r}", path="--test-views"
        )
    if not 0.0 < min_fraction < 0.5:
        raise BerensonError(f"min_fraction must be in (0, 0.5), got {min_fraction}")
    seed = int(rng) if isinstance(rng, int | np.integer) and not isinstance(rng, bool) else None
    g_judge, g_teach, g_test = as_generator(rng).spawn(3)
    museum = default_museum()
    judgements = teaching_judgements(museum, g_judge)
    cam = get_camera(museum, SimParams().camera)
    vp = VisitParams()
    out = Path(out_dir)
    _prepare_out(out, overwrite)
    objects = tuple(SceneObject(a.id, judgements[a.id], "built-in museum") for a in museum.artworks)
    meta = {"format_version": FORMAT_VERSION, "berenson_version": __version__, "complete": False,
            "kind": "museum", "source": None, "seed": seed, "test_views": test_views,
            "min_fraction": min_fraction, "labels": list(LABELS), "size_px": [320, 240],
            "objects": [{"name": o.name, "label": o.label} for o in objects]}  # fmt: skip
    json_path = out / "scenes.json"
    write_json(json_path, meta)
    learn_rows: list[tuple] = []
    test_rows: list[tuple] = []
    with _progress(progress, test_views, "rendering museum views") as advance:
        for a in museum.artworks:
            for k, pose in enumerate(_teaching_poses(museum, a, vp)):
                frame = cam.frame(pose, rng=g_teach)
                truth = [t for t in frame.truth if t.artwork_id == a.id]
                if not truth:
                    continue
                rel = f"learn/{a.id}_{k:03d}.png"
                write_image(out / rel, frame.image)
                c = truth[0].centre_px
                learn_rows.append((rel, judgements[a.id], float(c[0]), float(c[1]), a.id))
        route = np.asarray(museum.route, dtype=float).reshape(-1, 2)
        n_neutral, tries = 0, 0
        while n_neutral < vp.neutral_views and len(route) and tries < 20 * vp.neutral_views:
            tries += 1
            x, y = route[int(g_teach.integers(len(route)))] + g_teach.normal(0.0, 0.5, 2)
            pose = Pose(float(x), float(y), float(g_teach.uniform(-math.pi, math.pi)))
            try:
                museum.check_pose(pose)
            except Exception:  # noqa: BLE001 - a pose inside a wall is just skipped
                continue
            frame = cam.frame(pose, rng=g_teach)
            if any(t.fraction_of_view > 0.002 for t in frame.truth):
                continue
            rel = f"learn/wall_{n_neutral:03d}.png"
            write_image(out / rel, frame.image)
            learn_rows.append((rel, "neutral", 159.5, 119.5, "wall"))
            n_neutral += 1
        tries = 0
        while len(test_rows) < test_views:
            tries += 1
            if tries > 200 * test_views:
                raise BerensonError("the museum gives too few views with two artworks in them")
            a = museum.artworks[int(g_test.integers(len(museum.artworks)))]
            side = np.array([-a.normal[1], a.normal[0]])
            p = a.centre_xy + float(g_test.uniform(1.5, 4.5)) * a.normal
            p = p + float(g_test.uniform(-1.5, 1.5)) * side
            c = a.centre_xy - p
            yaw = math.atan2(c[1], c[0]) + math.radians(float(g_test.uniform(-20, 20)))
            pose = Pose(float(p[0]), float(p[1]), yaw)
            try:
                museum.check_pose(pose)
            except Exception:  # noqa: BLE001
                continue
            frame = cam.frame(pose, rng=g_test)
            shown = [t for t in frame.truth if t.fraction_of_view >= min_fraction]
            target = [t for t in shown if t.artwork_id == a.id]
            if len(shown) < 2 or not target:
                continue
            others = [t for t in shown if t.artwork_id != a.id]
            value = judgements[a.id]
            mixed = any(judgements[t.artwork_id] != value for t in others)
            case = f"{len(shown)} artworks, {'other value' if mixed else 'same value'}"
            rel = f"test/{a.id}_{len(test_rows):04d}.png"
            write_image(out / rel, frame.image)
            tx, ty = target[0].centre_px
            listed = ";".join(f"{t.artwork_id}:{judgements[t.artwork_id]}@{t.centre_px[0]:.1f},"
                              f"{t.centre_px[1]:.1f}" for t in others)  # fmt: skip
            test_rows.append((rel, value, float(tx), float(ty), a.id, a.id, case, listed))
            advance()
    return finish_scene_set(out, json_path, meta, objects, learn_rows, test_rows)


__all__ = ["FORMAT_VERSION", "build_museum_scenes"]
