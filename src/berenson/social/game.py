"""The imitation game (Cond.1): the robot shows random expressions, the partner imitates.

"The robot makes random facial expressions according to its internal state and the human
imitates it during the learning phase (2-3 minutes)" (Paladyn seed, section 4). The schedule
holds each expression a few seconds (``hold_min_s`` to ``hold_max_s``, uniform) and the next
one is drawn uniformly among the three others, so every hold is a change the partner can
follow. The game is driven frame by frame (:meth:`ImitationGame.expression_at`,
:meth:`ImitationGame.observe`), so a live kiosk can play it with a webcam; :func:`play`
plays it with a simulated :class:`~berenson.social.partner.Partner`.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.social.expressions import VALUES
from berenson.social.isp import ISP


@dataclass(frozen=True)
class GameParams:
    """Length and pace of the game.

    Attributes
    ----------
    minutes : length of the game (the seeds: 2-3 minutes).
    hold_min_s, hold_max_s : how long each expression is held.
    frame_hz : camera frames learned per second (the seeds' vision runs at 15-20 Hz).
    """

    minutes: float = 3.0
    hold_min_s: float = 2.0
    hold_max_s: float = 5.0
    frame_hz: float = 10.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.minutes) and 0 < self.minutes <= 600):
            raise ValueError(f"minutes must be in (0, 600], got {self.minutes}")
        if not 0 < self.hold_min_s <= self.hold_max_s:
            raise ValueError("need 0 < hold_min_s <= hold_max_s")
        if not (math.isfinite(self.frame_hz) and 0 < self.frame_hz <= 60):
            raise ValueError(f"frame_hz must be in (0, 60], got {self.frame_hz}")

    @property
    def duration_s(self) -> float:
        """Length of the game in seconds."""
        return self.minutes * 60.0


def schedule(params: GameParams, rng: RngLike = None) -> list[tuple[float, str]]:
    """The robot's expressions: ``(start time s, value)``, the first at 0, covering the game."""
    g = as_generator(rng)
    out: list[tuple[float, str]] = []
    t, current = 0.0, None
    while t < params.duration_s:
        choices = [v for v in VALUES if v != current]
        current = choices[int(g.integers(len(choices)))]
        out.append((t, current))
        t += float(g.uniform(params.hold_min_s, params.hold_max_s))
    return out


class ImitationGame:
    """The robot's side of the game: its expression schedule and the ISP learning.

    Parameters
    ----------
    isp : ISP
        The group that learns (a fresh one, or one to go on teaching).
    params : GameParams
    rng : seed or Generator of the schedule.
    """

    def __init__(self, isp: ISP, params: GameParams | None = None, rng: RngLike = None) -> None:
        self.isp = isp
        self.params = params or GameParams()
        self.schedule = schedule(self.params, rng)
        self._starts = [t for t, _ in self.schedule]
        self.frames = 0
        self.recruited = 0

    @property
    def duration_s(self) -> float:
        """Length of the game in seconds."""
        return self.params.duration_s

    def expression_at(self, t_s: float) -> str:
        """The robot's internal state IS (the expression its head shows) at ``t_s``."""
        i = bisect.bisect_right(self._starts, t_s) - 1
        return self.schedule[max(i, 0)][1]

    def head_pose_at(self, t_s: float) -> dict[str, float]:
        """Servo pulses (us) of the head's expression at ``t_s`` (for drawing or the SSC-32)."""
        from berenson.body.head import DOFS, POSES, VALUE_TO_EXPRESSION

        pose = POSES[VALUE_TO_EXPRESSION[self.expression_at(t_s)]]
        return dict(zip(DOFS, (float(u) for u in pose), strict=True))

    def changes_between(self, t0_s: float, t1_s: float) -> list[tuple[float, str]]:
        """Expression changes with ``t0_s <= t < t1_s`` (for a partner to react to)."""
        i0 = bisect.bisect_left(self._starts, t0_s)
        i1 = bisect.bisect_left(self._starts, t1_s)
        return self.schedule[i0:i1]

    def observe(self, frame: np.ndarray, t_s: float) -> str:
        """Learn one camera frame of the partner taken at ``t_s``; returns IS then."""
        value = self.expression_at(t_s)
        self.recruited += self.isp.learn_frame(frame, value)
        self.frames += 1
        return value

    def frame_times(self) -> np.ndarray:
        """The times of the frames of the whole game (``frame_hz``)."""
        n = int(math.floor(self.duration_s * self.params.frame_hz + 1e-9))
        return np.arange(n) / self.params.frame_hz


def play(
    game: ImitationGame,
    partners: Sequence,
    *,
    progress: Callable[[float], None] | None = None,
) -> ImitationGame:
    """Play the whole game with simulated partners, who take turns (equal shares of it).

    Each partner reacts to the robot's changes during its turn; the robot learns every frame.
    """
    if not partners:
        raise ValueError("at least one partner")
    times = game.frame_times()
    turn_s = game.duration_s / len(partners)
    for k, who in enumerate(partners):
        t_a, t_b = k * turn_s, (k + 1) * turn_s
        who.react(t_a, game.expression_at(t_a))  # what the robot shows as the turn starts
        for tc, value in game.changes_between(t_a, t_b):
            if tc > t_a:
                who.react(tc, value)
    for t in times:
        who = partners[min(int(t // turn_s), len(partners) - 1)]
        game.observe(who.frame(float(t)), float(t))
        if progress is not None:
            progress(float(t))
    return game
