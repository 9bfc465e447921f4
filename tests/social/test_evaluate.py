"""Scores, the confusion plot, leave-subjects-out and the anchor on built-in faces."""

from __future__ import annotations

import numpy as np
import pytest

from _plots import check_plot_api
from berenson.errors import BerensonError
from berenson.social.evaluate import (
    confusion,
    hog_svm,
    leave_subjects_out,
    plot_confusion,
    scores,
)
from berenson.social.faces import builtin_faces
from berenson.social.game import GameParams


def test_confusion_and_scores_known_answer() -> None:
    c = confusion(["positive", "positive", "negative", "surprise"], ["positive", "neutral", "negative", "positive"])  # fmt: skip
    assert c[0, 0] == 1 and c[0, 2] == 1 and c[1, 1] == 1 and c[3, 0] == 1 and c.sum() == 4
    s = scores(c)
    assert (
        s["accuracy"] == 0.5 and s["recall"]["positive"] == 0.5 and s["recall"]["neutral"] is None
    )
    assert s["chance"] == 0.25


def test_plot_confusion(tmp_path) -> None:
    check_plot_api(lambda **kw: plot_confusion(np.eye(4, dtype=int) * 3, title="t", **kw),
                   tmp_path, extra_axes=1)  # fmt: skip
    fig = plot_confusion(np.eye(4, dtype=int) * 3, title="t")
    ax = fig.axes[0]  # the other axes is the colour bar
    assert ax.get_title() == "t" and [t.get_text() for t in ax.texts].count("3") == 4


def test_leave_subjects_out_small() -> None:
    res = leave_subjects_out(builtin_faces(4, rng=0), folds=2, game=GameParams(minutes=0.2),
                             shows=1, frames=(1, 2), anchor=False, play="fold", rng=0)  # fmt: skip
    assert len(res["folds"]) == 2
    for row in res["folds"]:
        assert len(row["game"]) == 2 and len(row["new"]) == 2
    pooled = res["pooled"]
    assert set(pooled) == {f"isp_{w}_{n}f" for w in ("partner", "new") for n in (1, 2)}
    assert pooled["isp_partner_1f"]["n"] == 2 * 2 * 4  # folds x persons x expressions
    with pytest.raises(ValueError):
        leave_subjects_out(builtin_faces(4, rng=0), folds=2, play="all")


def test_leave_subjects_out_max_folds_runs_the_first_folds_of_the_complete_run() -> None:
    kw = {"folds": 4, "game": GameParams(minutes=0.1), "shows": 1, "frames": (1,),
          "anchor": False, "play": "fold", "rng": 3}  # fmt: skip
    full = leave_subjects_out(builtin_faces(4, rng=0), **kw)
    part = leave_subjects_out(builtin_faces(4, rng=0), max_folds=2, **kw)
    assert part["folds_run"] == 2 and full["folds_run"] == 4
    assert part["folds"] == full["folds"][:2]
    assert part["pooled"]["isp_partner_1f"]["n"] == 2 * 4  # 2 folds x 1 person x 4 expressions
    with pytest.raises(ValueError, match="max_folds"):
        leave_subjects_out(builtin_faces(4, rng=0), max_folds=0, **kw)


def test_anchor_learns_the_labels() -> None:
    pytest.importorskip("sklearn", reason="the HOG + SVM anchor needs the [anchor] extra")
    fs = builtin_faces(2, rng=0)
    train = [(f.image, f.value) for f in fs.faces]
    read = hog_svm(train)
    assert all(read(img) == v for img, v in train)


def test_anchor_without_sklearn(monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "sklearn.svm", None)
    with pytest.raises(BerensonError, match=r"\[anchor\]"):
        hog_svm([(np.zeros((240, 320), np.uint8), "positive")])
