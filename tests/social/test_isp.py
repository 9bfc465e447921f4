"""The ISP group: the seeds' LMS towards IS, use-mode reading, the fer file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from berenson.brain import Brain
from berenson.errors import BerensonError
from berenson.social.expressions import VALUES, one_hot
from berenson.social.isp import ISP, FaceReader, ISPParams, isp_update
from berenson.vision.frontend import FrontEndParams, Views


def _views(*patterns: np.ndarray) -> Views:
    v = np.stack(patterns).astype(np.float32)
    return Views(points=np.zeros((len(v), 2)), saliency=np.ones(len(v)), views=v, scale=np.ones(2))


def test_isp_update_known_answer() -> None:
    w = np.zeros((2, 4))
    is_ = one_hot("surprise")
    w1 = isp_update(w, np.array([0.0, 1.0]), is_, 0.3)
    assert np.allclose(w1[1], [0, 0, 0, 0.3]) and np.allclose(w1[0], 0)
    w2 = isp_update(w1, np.array([0.0, 1.0]), is_, 0.3)
    assert np.allclose(w2[1], [0, 0, 0, 0.3 + 0.3 * 0.7])  # 0.51: LMS closes 30 % of the gap
    # a view active at 0.5 moves by eps1 * VF * (IS - ISP)
    w3 = isp_update(w2, np.array([0.0, 0.5]), one_hot("positive"), 0.3)
    out = 0.5 * w2[1]
    assert np.allclose(w3[1], w2[1] + 0.3 * 0.5 * (one_hot("positive") - out))


def test_isp_learns_views_towards_is_like_the_dense_rule() -> None:
    isp = ISP(ISPParams(eps1=0.3))
    a = np.linspace(0, 1, 400)
    b = a[::-1].copy()
    isp.learn_views(_views(a), VALUES.index("positive"))
    isp.learn_views(_views(a, b), VALUES.index("negative"))
    # neuron 0 (a): 0.3 towards positive, then one step towards negative
    w0 = isp_update(
        isp_update(np.zeros((1, 4)), [1.0], one_hot("positive"), 0.3),
        [1.0],
        one_hot("negative"),
        0.3,
    )
    assert np.allclose(isp.lms.weights_[0], w0[0])
    assert np.allclose(isp.lms.weights_[1], 0.3 * one_hot("negative"))
    assert isp.n_neurons == 2 and isp.n_frames_ == 2
    # use mode: the b view reads negative; a frame of both sums their ISP
    assert VALUES[int(np.argmax(isp.frame_votes(_views(b))))] == "negative"
    assert np.allclose(isp.frame_votes(_views(a, b)), w0[0] + 0.3 * one_hot("negative"))


def test_reader_integrates_frames_and_wta_vote() -> None:
    isp = ISP()
    a = np.linspace(0, 1, 400)
    b = a[::-1].copy()
    isp.learn_views(_views(a), VALUES.index("surprise"))
    isp.learn_views(_views(b), VALUES.index("positive"))
    r = FaceReader(isp)
    assert r.value == "neutral"  # nothing seen yet
    r.observe(_views(a))
    assert r.value == "surprise"
    r.observe(_views(b))
    r.observe(_views(b))
    assert r.value == "positive" and r.n_frames == 3
    wta = ISP(ISPParams(vote="wta"))
    wta.saw, wta.lms = isp.saw, isp.lms
    assert np.array_equal(wta.frame_votes(_views(a, b, b)), [2, 0, 0, 1])


def test_params_validated() -> None:
    with pytest.raises(ValueError):
        ISPParams(eps1=0)
    with pytest.raises(ValueError):
        ISPParams(vote="max")  # type: ignore[arg-type]


def test_isp_front_end_is_on_centre_and_the_museum_default_unchanged() -> None:
    from dataclasses import replace

    assert ISPParams().frontend.saliency_filter == "on-centre"
    assert ISPParams().frontend == replace(FrontEndParams(), saliency_filter="on-centre")
    assert FrontEndParams().saliency_filter == "off-centre"  # the museum's, the seeds'
    off = ISPParams(frontend=FrontEndParams())
    assert ISPParams.from_dict(off.to_dict()) == off  # the other filter stays selectable
    # a fer file written before the filter was recorded (on-centre front end then)
    d = ISPParams().to_dict()
    del d["frontend"]["saliency_filter"]
    assert ISPParams.from_dict(d).frontend.saliency_filter == "on-centre"


def test_isp_on_centre_front_end_gives_other_focus_points_than_off_centre() -> None:
    from berenson.social.faces import builtin_faces

    img = builtin_faces(1, rng=0).faces[0].image
    on = ISP().views(img, learning=False).points
    off = ISP(ISPParams(frontend=FrontEndParams())).views(img, learning=False).points
    assert len(on) == len(off) == ISPParams().n_test
    assert not np.array_equal(on, off)


def test_fer_file_round_trip(tmp_path) -> None:
    isp = ISP()
    isp.learn_views(_views(np.linspace(0, 1, 400)), 1)
    isp.info = {"persons": ["a"]}
    path = tmp_path / "fer.npz"
    isp.save(path)
    back = ISP.load(path)
    assert back.n_neurons == 1 and back.info == {"persons": ["a"]}
    assert np.array_equal(back.lms.weights_[:1], isp.lms.weights_[:1])
    assert back.params == isp.params


def _rewrite_meta(src, dst, **changes) -> None:
    with np.load(src) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays["meta_json"].tobytes())
    meta.update(changes)
    arrays["meta_json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    np.savez(dst, **arrays)


def test_fer_file_bad_inputs(tmp_path) -> None:
    isp = ISP()
    isp.learn_views(_views(np.linspace(0, 1, 400)), 0)
    good = tmp_path / "fer.npz"
    isp.save(good)
    brain = tmp_path / "brain.npz"
    Brain().save(brain)
    with pytest.raises(BerensonError, match="is a brain file"):
        ISP.load(brain)
    with pytest.raises(BerensonError, match="not a berenson brain"):
        Brain.load(good)  # and the other way round
    _rewrite_meta(good, tmp_path / "v9.npz", format_version=9)
    with pytest.raises(BerensonError, match="version 9"):
        ISP.load(tmp_path / "v9.npz")
    _rewrite_meta(good, tmp_path / "kind.npz", kind="brain")
    with pytest.raises(BerensonError, match="kind"):
        ISP.load(tmp_path / "kind.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(BerensonError, match=r"junk.npz: not a fer file \(not an .npz archive\)"):
        ISP.load(tmp_path / "junk.npz")  # a text file is not called "pickled"
    np.save(tmp_path / "one.npy", np.zeros(3))
    with pytest.raises(BerensonError, match="single .npy array, not a fer file"):
        ISP.load(tmp_path / "one.npy")
    with np.load(good) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["isp_weights"] = np.full_like(arrays["isp_weights"], np.nan)
    np.savez(tmp_path / "nan.npz", **arrays)
    with pytest.raises(BerensonError, match="NaN"):
        ISP.load(tmp_path / "nan.npz")
    np.savez(tmp_path / "pickled.npz", meta_json=np.array([{"a": 1}], dtype=object))
    with pytest.raises(BerensonError, match="pickled"):
        ISP.load(tmp_path / "pickled.npz")
    with pytest.raises(BerensonError, match="no such"):
        ISP.load(tmp_path / "none.npz")
