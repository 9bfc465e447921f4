"""Recognition evaluation: metrics (known answers), learn/test on built-in images, plots."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.brain import BrainParams
from berenson.errors import BerensonError
from berenson.experiments.annotations import read_annotations
from berenson.experiments.recognition import (
    SEEDS,
    Evaluation,
    ImageResult,
    eval_sets,
    evaluate,
    learn_brain,
)


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    return IM.write_toy_set(tmp_path_factory.mktemp("toy"))


@pytest.fixture(scope="module")
def learned(toy):
    rows = read_annotations(toy["learn"])
    return learn_brain(rows, toy["learn"], rng=0, progress=False)


def _r(obj, label_ok, err, tol=30.0, err_x=float("nan")):
    return ImageResult(image=f"{obj}.png", object=obj, truth_label="positive", truth_xy=(0.0, 0.0),
                       label="positive" if label_ok else "negative", xy=(0.0, 0.0), error_px=err,
                       label_ok=label_ok, located=bool(label_ok and err <= tol),
                       error_x_px=err_x)  # fmt: skip


def test_summary_known_answer():
    res = [
        _r("vase", True, 10.0),
        _r("vase", True, 40.0),
        _r("cat", False, 5.0),
        _r("cat", True, 20.0),
    ]
    s = Evaluation({"nm": res}, 30.0, 12.5).summary("nm")
    assert s["n"] == 4 and s["label_accuracy"] == 0.75 and s["located_accuracy"] == 0.5
    assert s["label_count"] == 3 and s["located_count"] == 2
    assert s["well_located_of_recognised"] == pytest.approx(2 / 3)
    # errors over the images whose label is right only: 10, 40, 20
    assert s["position_error_mean_px"] == pytest.approx(70 / 3)
    assert s["position_error_sd_px"] == pytest.approx(np.std([10, 40, 20], ddof=1))
    assert s["recognised"] == 3
    assert s["per_object"]["vase"] == {
        "n": 2,
        "label": 1.0,
        "located": 0.5,
        "label_count": 2,
        "located_count": 1,
    }
    assert s["per_object"]["cat"]["label"] == 0.5 and s["per_object"]["cat"]["located"] == 0.5
    assert s["test_images_per_s"] == 12.5 and s["tolerance_px"] == 30.0


def test_summary_x_error_over_the_recognised():
    res = [_r("vase", True, 10.0, err_x=6.0), _r("vase", True, 40.0, err_x=0.0),
           _r("cat", False, 5.0, err_x=100.0), _r("cat", True, 20.0, err_x=12.0)]  # fmt: skip
    s = Evaluation({"pi": res}, 30.0, 1.0).summary("pi")
    assert s["position_error_x_mean_px"] == pytest.approx(6.0)
    assert s["position_error_x_sd_px"] == pytest.approx(6.0)
    assert s["recognised"] == 3 and s["well_located_of_recognised"] == pytest.approx(2 / 3)


def test_summary_with_nothing_recognised():
    s = Evaluation({"om": [_r("a", False, 3.0)]}, 30.0, 1.0).summary("om")
    assert s["label_accuracy"] == 0.0 and s["position_error_mean_px"] is None
    assert s["position_error_sd_px"] is None and s["well_located_of_recognised"] == 0.0


def test_seed_numbers():
    assert SEEDS["label_accuracy"] == pytest.approx(0.686, abs=1e-3)
    assert SEEDS["located_accuracy"] == pytest.approx(0.575, abs=1e-3)
    assert SEEDS["nm_well_located_of_recognised"] == pytest.approx(0.80, abs=1e-3)
    assert SEEDS["om_well_located_of_recognised"] == pytest.approx(0.694, abs=1e-3)


def test_learn_and_test_on_built_in_images(learned, toy):
    assert learned.labels == ("positive", "negative", "neutral", "surprise")
    assert learned.n_learned_ == 6
    rows = read_annotations(toy["test"], require_centre=True)
    models = ("nm", "npvi", "pvi", "pi", "om-valence", "nm/where-winner")
    ev = evaluate(learned, rows, toy["test"], models=models, progress=False)
    # one label for every model of the seeds' readout: one set of recognised images
    for m in ("npvi", "pvi", "pi"):
        assert [r.label for r in ev.results[m]] == [r.label for r in ev.results["nm"]]
    for m in models:
        s = ev.summary(m)
        assert s["n"] == 10
        assert s["label_accuracy"] == 1.0
        assert s["located_accuracy"] == 1.0  # within 30 px of the true centre
        assert s["position_error_mean_px"] < 10.0
        assert set(s["per_object"]) == {"cameraman", "coins"}
    # the 640x480 test image: the truth is reported in the 320x240 frame
    big = [r for r in ev.results["nm"] if r.image.endswith("_t_big.png")]
    assert {r.truth_xy for r in big} == {(210.0, 100.0)}


def test_tolerance_is_monotonic(learned, toy):
    rows = read_annotations(toy["test"], require_centre=True)
    counts = []
    for tol in (0.0, 2.0, 4.0, 8.0, 30.0, 1000.0):
        ev = evaluate(learned, rows, toy["test"], tolerance_px=tol, progress=False)
        s = ev.summary("nm")
        counts.append(s["located_count"])
        errs = [r.error_px for r in ev.results["nm"] if r.label_ok]
        assert s["located_count"] == sum(e <= tol for e in errs)
    assert counts == sorted(counts) and counts[-1] == 10 and counts[0] < counts[-1]


def test_learning_order_follows_the_seed(toy):
    rows = read_annotations(toy["learn"])
    a = learn_brain(rows, toy["learn"], rng=3, progress=False)
    b = learn_brain(rows, toy["learn"], rng=3, progress=False)
    np.testing.assert_array_equal(a.saw.weights_, b.saw.weights_)
    np.testing.assert_array_equal(a.values.weights_, b.values.weights_)
    np.testing.assert_array_equal(a.theta_lx.weights_, b.theta_lx.weights_)
    c = learn_brain(rows, toy["learn"], rng=np.random.default_rng(3), progress=False)
    np.testing.assert_array_equal(a.saw.weights_, c.saw.weights_)  # Generator or int: same


def test_test_label_unknown_to_the_brain(learned, toy, tmp_path):
    p = tmp_path / "t.csv"
    p.write_text(f"image,label,x,y\n{toy['test'].parent / 'img' / 'coins_t0.png'},joyful,160,120\n")
    with pytest.raises(BerensonError, match="line 2: label 'joyful'"):
        evaluate(learned, read_annotations(p), p, progress=False)


def test_bad_learning_image_stops_before_learning(toy, tmp_path):
    p = tmp_path / "l.csv"
    img = toy["learn"].parent / "img"
    p.write_text(
        f"image,label,x,y\n{img / 'coins_l0.png'},negative,,\n{tmp_path / 'gone.png'},positive,,\n"
    )
    with pytest.raises(BerensonError, match=r"l\.csv: line 3: .*gone\.png"):
        learn_brain(read_annotations(p), p, progress=False)


def test_eval_sets_with_custom_labels_and_examples(toy, tmp_path):
    brain, ev = eval_sets(toy["learn"], toy["test"], labels=("positive", "negative"),
                          params=BrainParams(model="om"), progress=False, n_examples=3)  # fmt: skip
    assert brain.labels == ("positive", "negative") and brain.params.model == "pi"  # om = pi
    assert set(ev.results) == {"nm", "pi"} and len(ev.examples) == 3
    img, row, answers = ev.examples[0]
    assert img.ndim == 2 and set(answers) == {"nm", "pi"}

    from berenson.experiments.recognition_plots import write_plots

    paths = write_plots(ev, tmp_path / "plots")
    names = sorted(p.name for p in paths)
    assert "figure8_position_error.png" in names
    assert {"figure9_per_object_nm.png", "figure9_per_object_pi.png"} <= set(names)
    assert sum(n.startswith("example_") for n in names) == 3
    for p in paths:
        assert p.read_bytes()[:4] == b"\x89PNG"


def test_value_colours_are_the_seeds():
    from berenson.plotting import value_colour

    def rgb(c: str) -> tuple[int, int, int]:
        return tuple(int(c[i : i + 2], 16) for i in (1, 3, 5))

    r, g, b = rgb(value_colour("positive"))
    assert r > 200 and g < 80 and b < 80  # red
    r, g, b = rgb(value_colour("negative"))
    assert b > 200 and r < 80  # blue
    r, g, b = rgb(value_colour("neutral"))
    assert r > 200 and g > 200 and b < 80  # yellow
    r, g, b = rgb(value_colour("surprise"))
    assert r > 200 and b > 150 and g < 150  # pink
