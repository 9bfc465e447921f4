"""End to end on built-in faces: the game teaches ISP, which then reads its partners."""

from __future__ import annotations

import numpy as np

from berenson.social.evaluate import read_shown, shown_frames
from berenson.social.faces import builtin_faces
from berenson.social.game import GameParams
from berenson.social.teacher import FaceTeacher, play_game


def test_game_teaches_the_partners_expressions() -> None:
    faces = builtin_faces(4, rng=0)
    persons = ("builtin01", "builtin02")
    isp = play_game(faces, persons, game=GameParams(minutes=1.0), rng=0)
    assert isp.n_frames_ == 600 and isp.info["persons"] == list(persons)
    shown = shown_frames(faces, persons, shows=3, frames=1, rng=5)
    s = read_shown(isp, shown, 1)
    assert s["n"] == 24
    assert s["accuracy"] >= 0.5  # chance is 0.25
    # same seed, same robot
    again = play_game(faces, persons, game=GameParams(minutes=1.0), rng=0)
    assert np.array_equal(again.lms.weights_, isp.lms.weights_)


def test_face_teacher_reads_visitors() -> None:
    faces = builtin_faces(2, rng=0)
    isp = play_game(faces, ("builtin01",), game=GameParams(minutes=0.5), rng=1)
    t = FaceTeacher(isp, faces, ("builtin01",), rng=0)
    read = t.readings({"a1": "positive", "a2": "negative", "a3": "positive"})
    assert set(read) == {"a1", "a2", "a3"}
    s = t.summary()
    assert s["face_readings"] == 3 and s["face_visitors"] == ["builtin01"]
    assert 0 <= s["face_readings_right"] <= 1
