"""What the visit loop tells its observers, and a fan-out to several of them.

:func:`berenson.experiments.visit.run_visit` calls, when given an ``observer``:
``on_start(museum, learned)`` once after teaching; ``on_vision(t_s, image, answer, head,
robot)`` after every vision frame, which returns the values to learn on that image now;
``joystick()`` before every motor tick (a :class:`~berenson.motor.behaviours.JoystickCommand`
or None); ``on_motor(t_s, output, robot)`` after it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any


class VisitObserver:
    """An observer that does nothing (subclass and override what you need)."""

    def on_start(self, museum: Any, learned: dict[str, str]) -> None:
        """Called once, after teaching, before the visit's first step."""

    def on_vision(
        self, t_s: float, image: Any, answer: Any, head: Any, robot: Any
    ) -> Iterable[str]:
        """Called after each vision frame; return the values to teach on ``image`` now."""
        return ()

    def joystick(self) -> Any:
        """The manual-control command for the next motor tick (None: released)."""
        return None

    def on_motor(self, t_s: float, output: Any, robot: Any) -> None:
        """Called after each motor tick."""


class Observers(VisitObserver):
    """Several observers as one: every call goes to each; the first joystick held wins."""

    def __init__(self, observers: Sequence[VisitObserver]) -> None:
        self.observers = [o for o in observers if o is not None]

    def on_start(self, museum: Any, learned: dict[str, str]) -> None:
        for o in self.observers:
            o.on_start(museum, learned)

    def on_vision(self, t_s: float, image: Any, answer: Any, head: Any, robot: Any) -> list[str]:
        out: list[str] = []
        for o in self.observers:
            out.extend(o.on_vision(t_s, image, answer, head, robot))
        return out

    def joystick(self) -> Any:
        for o in self.observers:
            j = o.joystick()
            if j is not None:
                return j
        return None

    def on_motor(self, t_s: float, output: Any, robot: Any) -> None:
        for o in self.observers:
            o.on_motor(t_s, output, robot)
