"""Far teaching (issue 13, fifth pass): the robot is also centred on each artwork from
further away and learns only the focus points on it; the habituation switch keeps the
stop's other settings."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.experiments.visit import run as V
from berenson.motor.controller import HabituationParams, MotorParams
from berenson.vision.frontend import Views


def test_points_on_reads_the_index_image_at_each_point_in_original_pixels() -> None:
    index = np.full((40, 60), -1, dtype=np.int16)
    index[10:20, 30:50] = 3  # artwork 3 covers x 30..49, y 10..19 of the original image
    # frame pixels are half the original's (scale 0.5): point (20, 7) is original (40, 14)
    pts = np.array([[20.0, 7.0], [5.0, 7.0], [14.6, 4.6], [24.6, 9.6], [30.0, 30.0]])
    views = Views(pts, np.ones(5), np.zeros((5, 4), np.float32), np.array([0.5, 0.5]))
    on = V._points_on(views, index, 3)
    # (40, 14) on; (10, 14) off; (29.2 -> 29, 9.2 -> 9) just outside; (49.2, 19.2) -> (49, 19)
    # the last pixel on; (60, 60) clipped to the border, off
    assert on.tolist() == [True, False, False, True, False]
    assert not V._points_on(views, index, 2).any()


def test_views_subset_keeps_the_chosen_points_in_order() -> None:
    views = Views(np.arange(6.0).reshape(3, 2), np.array([3.0, 2.0, 1.0]),
                  np.eye(3, dtype=np.float32), np.array([0.5, 0.25]))  # fmt: skip
    sub = views.subset(np.array([True, False, True]))
    assert sub.points.tolist() == [[0.0, 1.0], [4.0, 5.0]]
    assert sub.saliency.tolist() == [3.0, 1.0] and sub.views.shape == (2, 3)
    assert sub.scale.tolist() == [0.5, 0.25] and len(sub) == 2


class _Brain:
    """Records what is taught; extracts views with the real front end."""

    def __init__(self) -> None:
        from berenson.brain import Brain, BrainParams

        real = Brain(BrainParams(), labels=V.LABELS)
        self.frontend = real.frontend
        self.label_index = real.label_index
        self.whole: list[str] = []
        self.parts: list[tuple[Views, int]] = []

    def learn(self, image, label, centre=None) -> None:
        self.whole.append(label)

    def learn_views(self, views, label_index, centre=None) -> None:
        self.parts.append((views, label_index))


@pytest.fixture(scope="module")
def museum():
    from berenson.world.museum import default_museum

    return default_museum()


def test_far_views_teach_only_the_points_on_their_artwork(museum, monkeypatch) -> None:
    import berenson.world.camera as camera

    frames = []
    real_get = camera.get_camera

    class _Cam:
        def __init__(self, cam) -> None:
            self.cam = cam

        def frame(self, pose, **kw):
            f = self.cam.frame(pose, **kw)
            frames.append(f)
            return f

    monkeypatch.setattr(camera, "get_camera", lambda *a, **k: _Cam(real_get(*a, **k)))
    arts = museum.artworks[:2]
    judged = {arts[0].id: "positive", arts[1].id: "negative"}
    params = V.VisitParams(teach_distances_m=(2.0,), teach_offsets_m=(0.0,),
                           far_teach_distances_m=(5.0,), neutral_views=0)  # fmt: skip
    brain = _Brain()
    n = V.teach(brain, museum, judged, params, rng=0)
    assert brain.whole == ["positive", "negative"]  # the 2 m views: the whole image
    assert n == 2 + len(brain.parts) and len(brain.parts) == 2
    far_frames = [frames[1], frames[3]]  # near, far for each artwork in turn
    for (views, label), frame, art, value in zip(
        brain.parts, far_frames, arts, ("positive", "negative"), strict=True
    ):
        k = museum.artworks.index(art)
        full = brain.frontend.extract(frame.image, learning=True)
        xy = np.rint(full.points / full.scale).astype(int)
        on = frame.artwork_index[xy[:, 1], xy[:, 0]] == k
        assert on.any()
        assert views.points.tolist() == full.points[on].tolist()
        assert label == V.LABELS.index(value)


def test_a_point_off_the_artwork_is_not_taught(museum) -> None:
    """A stand-in front end gives three points: the artwork's centre, the frame's corner
    (ceiling) and its bottom centre (floor); only the first is taught."""
    art = museum.artworks[0]

    class _FrontEnd:
        def extract(self, image, learning=False):
            h, w = image.shape[:2]
            pts = np.array([[w / 2, h / 2], [0.0, 0.0], [w / 2, h - 1.0]])
            return Views(pts, np.ones(3), np.eye(3, 4, dtype=np.float32), np.ones(2))

    brain = _Brain()
    brain.frontend = _FrontEnd()
    params = V.VisitParams(teach_distances_m=(2.0,), teach_offsets_m=(0.0,),
                           far_teach_distances_m=(5.0,), neutral_views=0)  # fmt: skip
    V.teach(brain, museum, {art.id: "positive"}, params, rng=0)
    ((views, label),) = brain.parts
    assert len(views) == 1 and views.points[0].tolist() == [160.0, 120.0]


def test_far_teaching_is_the_default_and_empty_is_the_teaching_before(museum) -> None:
    assert V.VisitParams().far_teach_distances_m == (4.5, 6.0)
    arts = museum.artworks[:1]
    params = V.VisitParams(teach_distances_m=(2.0,), teach_offsets_m=(0.0,), neutral_views=0,
                           far_teach_distances_m=())  # fmt: skip
    brain = _Brain()
    assert V.teach(brain, museum, {arts[0].id: "positive"}, params, rng=0) == 1
    assert brain.parts == []


def test_the_habituation_switch_keeps_the_stops_other_settings() -> None:
    hab = HabituationParams(stop_s=3.0, release_attraction=0.1, memory_s=30.0)
    on = V.VisitParams(motor=MotorParams(habituation=hab), habituation=True).motor_params()
    assert on.habituation == HabituationParams(
        enabled=True, stop_s=3.0, release_attraction=0.1, memory_s=30.0
    )
    off = V.VisitParams(habituation=False).motor_params()
    assert off.habituation.enabled is False
