"""The visit's observer hook: watching changes nothing, teaching and the joystick act."""

from __future__ import annotations

import math

import numpy as np

from berenson.experiments.visit.run import VisitParams, run_visit
from berenson.live.observer import Observers, VisitObserver
from berenson.motor.behaviours import JoystickCommand

PARAMS = VisitParams(visit_s=4.0, snapshots=0, neutral_views=2)


class Counting(VisitObserver):
    def __init__(self) -> None:
        self.started = self.vision = self.motor = 0

    def on_start(self, museum, learned):
        self.started += 1
        assert set(learned) == {a.id for a in museum.artworks}

    def on_vision(self, t_s, image, answer, head, robot):
        self.vision += 1
        assert image.ndim == 2
        return ()

    def on_motor(self, t_s, output, robot):
        self.motor += 1


def test_a_watching_observer_changes_nothing():
    plain = run_visit(PARAMS, rng=3)
    obs = Counting()
    watched = run_visit(PARAMS, rng=3, observer=Observers([obs, VisitObserver()]))
    np.testing.assert_array_equal(plain.trajectory, watched.trajectory)
    assert obs.started == 1
    assert obs.vision == plain.summary["vision_frames"] == 60
    assert obs.motor == 40


class Steer(VisitObserver):
    """Holds the joystick west and teaches 'negative' on the third frame."""

    def __init__(self) -> None:
        self.k = 0

    def joystick(self):
        return JoystickCommand(math.pi)

    def on_vision(self, t_s, image, answer, head, robot):
        self.k += 1
        return ["negative"] if self.k == 3 else []


def test_joystick_and_teaching_reach_the_loop(monkeypatch):
    from berenson.brain import Brain

    plain = run_visit(PARAMS, rng=3)
    steer = Steer()
    learned_in_visit = []
    real_learn = Brain.learn

    def learn(self, image, label, *a, **k):
        if steer.k:  # the visit has begun
            learned_in_visit.append(label)
        return real_learn(self, image, label, *a, **k)

    monkeypatch.setattr(Brain, "learn", learn)
    steered = run_visit(PARAMS, rng=3, observer=steer)
    assert learned_in_visit == ["negative"]
    # The joystick's heading wins the field: the robot ends up heading west.
    th = steered.trajectory[-1, 2]
    assert abs(math.remainder(th - math.pi, 2 * math.pi)) < math.radians(30)
    assert not np.allclose(plain.trajectory[-1], steered.trajectory[-1])


def test_observers_first_joystick_wins():
    assert Observers([VisitObserver(), Steer()]).joystick().heading_rad == math.pi
    assert Observers([VisitObserver()]).joystick() is None
    assert Observers([Steer(), Steer()]).on_vision(0, None, None, None, None) == []
