"""The imitation game's schedule and its step-by-step API."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.social.expressions import VALUES
from berenson.social.game import GameParams, ImitationGame, schedule
from berenson.social.isp import ISP


def test_schedule_holds_and_changes() -> None:
    p = GameParams(minutes=3, hold_min_s=2, hold_max_s=5)
    s = schedule(p, 7)
    times = np.array([t for t, _ in s])
    assert times[0] == 0 and times[-1] < p.duration_s
    holds = np.diff(np.append(times, times[-1] + 2))
    assert np.all(holds[:-1] >= 2) and np.all(holds[:-1] <= 5)
    assert times[-1] + 5 >= p.duration_s  # the last hold covers the end
    values = [v for _, v in s]
    assert all(a != b for a, b in zip(values, values[1:], strict=False))
    assert set(values) == set(VALUES)
    assert 180 / 5 <= len(s) <= 180 / 2 + 1


def test_schedule_seeded() -> None:
    p = GameParams(minutes=2)
    assert schedule(p, 1) == schedule(p, 1)
    assert schedule(p, 1) != schedule(p, 2)


def test_schedule_known_answer() -> None:
    # pinned: the same seed gives this very schedule on every machine
    s = schedule(GameParams(minutes=0.2, hold_min_s=2, hold_max_s=2), 0)
    assert [t for t, _ in s] == [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    assert all(a != b for (_, a), (_, b) in zip(s, s[1:], strict=False))


def test_game_api_step_by_step() -> None:
    game = ImitationGame(ISP(), GameParams(minutes=0.2, hold_min_s=2, hold_max_s=2), rng=0)
    assert game.expression_at(0.0) == game.schedule[0][1]
    assert game.expression_at(1.999) == game.schedule[0][1]
    assert game.expression_at(2.0) == game.schedule[1][1]
    assert game.changes_between(0.5, 4.5) == game.schedule[1:3]
    pose = game.head_pose_at(0.0)
    assert len(pose) == 9
    frame = np.zeros((240, 320), np.uint8)
    frame[100:140, 140:180] = 255
    assert game.observe(frame, 2.5) == game.schedule[1][1]
    assert game.frames == 1 and game.isp.n_frames_ == 1
    assert len(game.frame_times()) == 120  # 12 s at 10 Hz


def test_game_params_validated() -> None:
    with pytest.raises(ValueError):
        GameParams(minutes=0)
    with pytest.raises(ValueError):
        GameParams(hold_min_s=3, hold_max_s=2)
