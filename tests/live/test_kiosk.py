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


def test_imitation_shows_a_value_and_learns_the_views_with_it(tmp_path):
    k = Kiosk(brain_dir=tmp_path, mode="imitation", clock=Clock())
    s = k.new_session()
    k.modes["imitation"].rng = np.random.default_rng(1)
    for _ in range(6):
        msg = k.image(s, _img())
        value = msg["imitate"]["value"]
        assert msg["expression"] == VALUE_TO_EXPRESSION[value]
    assert k.taught == [value, value]  # every third frame of the face shown
    assert k.brain.n_neurons > 0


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
