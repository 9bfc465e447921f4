"""The kiosk's logic without a server: modes, frames, the brain folder."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.body.head import VALUE_TO_EXPRESSION
from berenson.live.kiosk import MODES, Kiosk, decode_frame
from berenson.live.messages import MessageError
from berenson.live.panels import encode_jpeg


def _img() -> np.ndarray:
    from skimage import data

    return np.ascontiguousarray(np.asarray(data.camera())[::2, ::2][:240, :320])


def test_modes_are_pluggable():
    assert {"teaching", "use", "imitation"} <= set(MODES)


def test_imitation_shows_is_and_its_isp_learns_the_settled_views(tmp_path):
    k = Kiosk(brain_dir=tmp_path, mode="imitation", clock=Clock())
    s = k.new_session()
    k.modes["imitation"].rng = np.random.default_rng(1)
    msgs = [k.image(s, _img()) for _ in range(9)]  # 0.2 s a frame: t = 0 .. 1.6 s
    game = s.extra["game"]
    for m in msgs:
        value = m["imitate"]["value"]
        assert m["expression"] == VALUE_TO_EXPRESSION[value]
    first_change = game.schedule[1][0]
    assert first_change > 1.6  # holds last at least 2 s: one expression over these frames
    # t = 0.6 .. 1.6 are past the 0.5 s reaction delay: 6 frames, every third learned
    assert k.taught == [msgs[0]["imitate"]["value"]] * 2 and game.frames == 2
    assert k.isp.n_neurons > 0 and k.brain.n_neurons == 0  # the object brain is left alone
    assert msgs[-1]["imitate"]["isp_neurons"] == k.isp.n_neurons


def test_imitation_saves_the_isp_as_a_fer_file(tmp_path):
    from berenson.social.isp import ISP

    k = Kiosk(brain_dir=tmp_path, mode="imitation", clock=Clock())
    s = k.new_session()
    for _ in range(9):
        k.image(s, _img())
    reply = k.handle(s, {"type": "save-fer", "name": "fer.npz"})
    assert reply == {"type": "saved", "name": "fer.npz", "neurons": k.isp.n_neurons}
    assert ISP.load(tmp_path / "fer.npz").n_neurons == k.isp.n_neurons


class Clock:
    """A wall clock that advances 0.1 s each time it is read (frames at 10 Hz)."""

    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        self.t += 0.1
        return self.t


def test_use_mode_face_follows_what_was_taught(tmp_path):
    k = Kiosk(brain_dir=tmp_path, mode="use", clock=Clock())
    k.learn(_img(), "negative")
    s = k.new_session()
    for _ in range(15):
        msg = k.image(s, _img())
    assert msg["label"] == "negative" and msg["expression"] == "sadness"
    assert msg["arrow_deg"] is not None and -30 <= msg["arrow_deg"] <= 30
    with pytest.raises(MessageError, match="takes no 'teach'"):
        k.handle(s, {"type": "teach", "label": "positive"})


def test_decode_frame_reads_jpeg_and_refuses_oversized():
    assert decode_frame(encode_jpeg(_img())).shape == _img().shape
    big = np.zeros((3000, 40), np.uint8)
    with pytest.raises(MessageError, match="sides must be"):
        decode_frame(encode_jpeg(big))


def test_brain_names_stay_in_the_folder(tmp_path):
    k = Kiosk(brain_dir=tmp_path)
    assert k.brain_path("ok.npz") == (tmp_path / "ok.npz").resolve()
    for bad in ("../x.npz", "a/b.npz", "x.pkl", ".hidden.npz", "", None, 3, "x" * 80 + ".npz"):
        with pytest.raises(MessageError):
            k.brain_path(bad)


def test_a_brain_without_the_kiosk_values_is_refused(tmp_path):
    from berenson.brain import Brain
    from berenson.errors import BerensonError

    with pytest.raises(BerensonError, match="positive, negative"):
        Kiosk(Brain(labels=("cat", "dog")), brain_dir=tmp_path)


def test_teaching_by_face_learns_the_object_with_the_expression_read(tmp_path):
    """The kiosk's Cond. 2: the object is held, the next frames are the face, read by the
    ISP; the object is learned with that expression (here an ISP taught one face as
    negative, so the face reads negative)."""
    from berenson.social.isp import ISP

    face, obj = _img(), np.ascontiguousarray(_img()[::-1, ::-1])
    isp = ISP()
    for _ in range(3):
        isp.learn_frame(face, "negative")
    k = Kiosk(brain_dir=tmp_path, mode="teaching", clock=Clock(), isp=isp)
    s = k.new_session()
    k.image(s, obj)
    assert k.handle(s, {"type": "teach-face"}) == {"type": "face-wait", "frames": 10}
    msgs = [k.image(s, face) for _ in range(10)]
    assert [m["face_teach"]["left"] for m in msgs[:-1]] == list(range(9, 0, -1))
    assert msgs[-1]["face_teach"]["value"] == "negative" and k.taught == ["negative"]
    assert k.brain.answer(obj).label == "negative"  # the object, not the face, was learned
    assert "face_teach" not in k.image(s, obj)  # back to plain teaching


def test_teaching_by_face_needs_a_face_reader(tmp_path):
    from berenson.live.messages import MessageError

    k = Kiosk(brain_dir=tmp_path, mode="teaching", clock=Clock())
    s = k.new_session()
    k.image(s, _img())
    with pytest.raises(MessageError, match="imitation mode first"):
        k.handle(s, {"type": "teach-face"})
