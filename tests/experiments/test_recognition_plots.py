"""Figures 8 and 9 and the example images follow the plotting API (``tests/_plots.py``)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from _plots import check_plot_api
from berenson.experiments.recognition import Evaluation, ImageResult
from berenson.experiments.recognition_plots import example_image, figure8, figure9


def _result(i: int, label_ok: bool) -> ImageResult:
    err = 5.0 * i if label_ok else float("nan")
    return ImageResult(image=f"i{i}.png", object=f"obj{i % 3}", truth_label="positive",
                       truth_xy=(10.0, 10.0), label="positive" if label_ok else "negative",
                       xy=(10.0 + err, 10.0) if label_ok else None, error_px=err,
                       label_ok=label_ok, located=label_ok and err < 20)  # fmt: skip


@pytest.fixture(scope="module")
def ev() -> Evaluation:
    res = [_result(i, i % 4 != 0) for i in range(12)]
    return Evaluation(results={"pi": res, "nm": res[::-1]}, tolerance_px=20.0,
                      test_images_per_s=1.0)  # fmt: skip


def test_figure8_api(ev, tmp_path) -> None:
    check_plot_api(lambda **kw: figure8(ev, **kw), tmp_path, into="fig")
    assert len(figure8(ev).axes) == 2  # one panel per model


def test_figure9_api(ev, tmp_path) -> None:
    check_plot_api(lambda **kw: figure9(ev, model="pi", **kw), tmp_path)
    ax = figure9(ev).axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["obj0", "obj1", "obj2"]


def test_example_image_api(tmp_path) -> None:
    answer = SimpleNamespace(points=np.array([[50.0, 60.0], [100.0, 80.0]]),
                             point_label_names=lambda: ["positive", None], labels=("positive",),
                             position=(50.0, 60.0), label="positive")  # fmt: skip
    img = np.full((120, 160), 128, np.uint8)
    check_plot_api(lambda **kw: example_image(img, answer, (52.0, 61.0), "positive", **kw),
                   tmp_path)  # fmt: skip
