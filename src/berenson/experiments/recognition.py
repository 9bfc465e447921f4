"""Recognition evaluation: learn from one annotated set, test on another (seeds' protocol).

Metrics per model: label accuracy, located accuracy (label right AND centre within
``tolerance_px`` in the 320 x 240 frame), position error (mean, sd; 2-D and on x alone, the
seeds' error "between 1 and 320 pixels, the width of our image") over the images whose label
is right (``recognised``), per object rates, and test speed. With the seeds' readout the label
is the what channel's for every model, so all models share one set of recognised images.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.brain import Brain, BrainParams
from berenson.experiments.annotations import (
    Row,
    check_labels,
    check_row_image,
    infer_labels,
    load_row_image,
    read_annotations,
)
from berenson.progress import track

# The seeds' numbers (Paladyn 2018 section 5; RO-MAN 2017 section III-A, Table II).
SEEDS = {
    "label_accuracy": 892 / 1300,  # 68 %
    "located_accuracy": 747 / 1300,  # 57 %
    "chance": 0.25,
    "nm_well_located_of_recognised": 696 / 870,  # 80 %
    "om_well_located_of_recognised": 604 / 870,  # 69.4 %
    "nm_position_error_mean_px": 25.0,
    "om_position_error_mean_px": 29.83,  # text also says 34.5
    "nm_position_error_sd_px": 37.4,
    "om_position_error_sd_px": 46.4,
    "recognised": 870,  # RO-MAN: "the object is well recognised in 870 images" (of 1300)
    "nm_well_located_count": 696,
    "om_well_located_count": 604,
}


@dataclass
class ImageResult:
    """One test image's outcome for one model."""

    image: str
    object: str
    truth_label: str
    truth_xy: tuple[float, float]
    label: str | None
    xy: tuple[float, float] | None
    error_px: float  # NaN when no position
    label_ok: bool
    located: bool
    error_x_px: float = float("nan")  # |x - true x| (NaN when no position)


@dataclass
class Evaluation:
    """Outcome of testing a brain on a set, for one or more models."""

    results: dict[str, list[ImageResult]]
    tolerance_px: float
    test_images_per_s: float
    examples: list[tuple[np.ndarray, Row, dict]] = field(default_factory=list)

    def summary(self, model: str) -> dict:
        """The JSON summary of one model (keys of the CLI contract)."""
        res = self.results[model]
        n = len(res)
        label_ok = np.array([r.label_ok for r in res], dtype=bool)
        located = np.array([r.located for r in res], dtype=bool)
        err = np.array([r.error_px for r in res if r.label_ok], dtype=float)
        err_x = np.array([r.error_x_px for r in res if r.label_ok], dtype=float)
        per: dict[str, dict] = {}
        for r in res:
            d = per.setdefault(r.object, {"n": 0, "label": 0, "located": 0})
            d["n"] += 1
            d["label"] += int(r.label_ok)
            d["located"] += int(r.located)
        per_object = {
            k: {"n": v["n"], "label": v["label"] / v["n"], "located": v["located"] / v["n"],
                "label_count": v["label"], "located_count": v["located"]}
            for k, v in per.items()
        }  # fmt: skip
        n_ok = int(label_ok.sum())
        return {
            "model": model,
            "n": n,
            "label_accuracy": float(label_ok.mean()) if n else 0.0,
            "located_accuracy": float(located.mean()) if n else 0.0,
            "label_count": n_ok,
            "located_count": int(located.sum()),
            "well_located_of_recognised": float(located.sum() / n_ok) if n_ok else 0.0,
            "position_error_mean_px": float(np.mean(err)) if len(err) else None,
            "position_error_sd_px": float(np.std(err, ddof=1)) if len(err) > 1 else None,
            "recognised": n_ok,
            "position_error_x_mean_px": float(np.mean(err_x)) if len(err_x) else None,
            "position_error_x_sd_px": float(np.std(err_x, ddof=1)) if len(err_x) > 1 else None,
            "tolerance_px": self.tolerance_px,
            "per_object": per_object,
            "test_images_per_s": self.test_images_per_s,
        }


def learn_brain(
    rows: Sequence[Row],
    csv_path: str | Path,
    *,
    params: BrainParams | None = None,
    labels: Sequence[str] | None = None,
    rng: RngLike = 0,
    shuffle: bool = True,
    progress: bool = True,
) -> Brain:
    """Learn a new brain from annotated rows (presentation order shuffled by ``rng``)."""
    labs = tuple(labels) if labels else infer_labels(list(rows))
    check_labels(list(rows), labs, csv_path)
    brain = Brain(params, labs)
    order = np.arange(len(rows))
    if shuffle:
        as_generator(rng).shuffle(order)
    # Check every image's file and header first (a bad one stops the run before anything is
    # learned), then decode them one at a time: memory does not grow with the CSV.
    for r in track(rows, "checking", enabled=progress):
        check_row_image(r, csv_path)
    for i in track(order, "learning", enabled=progress):
        r = rows[i]
        brain.learn(load_row_image(r, csv_path), r.label, r.centre)
    return brain


def evaluate(
    brain: Brain,
    rows: Sequence[Row],
    csv_path: str | Path,
    *,
    models: Sequence[str] = ("nm",),
    tolerance_px: float = 30.0,
    progress: bool = True,
    n_examples: int = 0,
) -> Evaluation:
    """Test ``brain`` on annotated rows (all with a centre) for each model in ``models``
    (``"MODEL"`` or ``"MODEL/READOUT"``, see :meth:`Brain.answer_models`), all from one
    perception per image."""
    rows = list(rows)
    check_labels(rows, brain.labels, csv_path)
    for r in rows:
        if r.centre is None:
            raise ValueError(f"{csv_path}: line {r.line}: test rows need x and y")
    for r in track(rows, "checking", enabled=progress):
        check_row_image(r, csv_path)
    images = (load_row_image(r, csv_path) for r in rows)  # one decoded image at a time
    fp = brain.params.frontend
    results: dict[str, list[ImageResult]] = {m: [] for m in models}
    examples: list[tuple[np.ndarray, Row, dict]] = []
    ex_idx = (
        set(np.linspace(0, len(rows) - 1, n_examples).astype(int).tolist()) if n_examples else set()
    )
    dt = 0.0  # answering time only (decoding the files is not the brain's speed)
    for k, (r, img) in enumerate(
        zip(track(rows, "testing", enabled=progress), images, strict=True)
    ):
        t0 = time.perf_counter()
        answers = brain.answer_models(img, models=models)
        dt += time.perf_counter() - t0
        h, w = img.shape[:2]
        sx, sy = fp.width_px / w, fp.height_px / h
        assert r.x is not None and r.y is not None
        tx, ty = r.x * sx, r.y * sy
        for m, a in answers.items():
            if a.position is None:
                err = err_x = float("nan")
            else:
                err = float(np.hypot(a.position[0] - tx, a.position[1] - ty))
                err_x = float(abs(a.position[0] - tx))
            label_ok = a.label == r.label
            results[m].append(
                ImageResult(
                    image=str(r.image), object=r.object, truth_label=r.label, truth_xy=(tx, ty),
                    label=a.label, xy=a.position, error_px=err, label_ok=label_ok,
                    located=bool(label_ok and err <= tolerance_px), error_x_px=err_x,
                )
            )  # fmt: skip
        if k in ex_idx:
            examples.append((img, r, answers))
    rate = len(rows) / dt if dt > 0 else float("inf")
    return Evaluation(results, tolerance_px, rate, examples)


def eval_sets(
    learn_csv: str | Path,
    test_csv: str | Path,
    *,
    params: BrainParams | None = None,
    labels: Sequence[str] | None = None,
    models: Sequence[str] = ("nm", "pi"),
    tolerance_px: float = 30.0,
    rng: RngLike = 0,
    progress: bool = True,
    n_examples: int = 0,
) -> tuple[Brain, Evaluation]:
    """Learn from ``learn_csv`` then test on ``test_csv`` (both read and checked first)."""
    learn_rows = read_annotations(learn_csv)
    test_rows = read_annotations(test_csv, require_centre=True)
    labs = tuple(labels) if labels else infer_labels(learn_rows)
    check_labels(test_rows, labs, test_csv)
    brain = learn_brain(
        learn_rows, learn_csv, params=params, labels=labs, rng=rng, progress=progress
    )
    ev = evaluate(brain, test_rows, test_csv, models=models, tolerance_px=tolerance_px,
                  progress=progress, n_examples=n_examples)  # fmt: skip
    return brain, ev
