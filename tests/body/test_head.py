"""The expressive head: poses, smooth timed transitions, feeling integration."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.body.head import DOFS, EXPRESSIONS, POSES, Head, HeadParams, pose_us, smoothstep


def test_nine_dofs_and_four_poses() -> None:
    assert len(DOFS) == 9
    assert set(POSES) == set(EXPRESSIONS)
    for e in EXPRESSIONS:
        assert pose_us(e).shape == (9,)
    with pytest.raises(ValueError, match="unknown expression"):
        pose_us("anger")


def test_smoothstep_profile() -> None:
    assert smoothstep(0) == 0 and smoothstep(1) == 1 and smoothstep(0.5) == pytest.approx(0.5)
    s = [smoothstep(x) for x in np.linspace(0, 1, 21)]
    assert np.all(np.diff(s) >= 0)


def test_transition_is_smooth_and_timed() -> None:
    h = Head(HeadParams(transition_s=0.5))
    assert h.set_expression("joy")
    start = pose_us("neutral")
    traj = []
    for _ in range(10):
        h._t += 0.05
        traj.append(h.positions_us())
    traj = np.array(traj)
    np.testing.assert_allclose(traj[-1], np.clip(pose_us("joy"), 900, 2100))
    steps = np.abs(np.diff(np.vstack([start, traj]), axis=0)).max(axis=1)
    assert steps.max() < 0.25 * np.abs(pose_us("joy") - start).max()  # no jump


def test_feeling_integration_needs_persistence() -> None:
    h = Head(HeadParams(feeling_tau_s=1.0, threshold=0.35))
    pos = np.array([1.0, 0, 0, 0])
    h.update(pos, 1 / 15)  # one view is not enough
    assert h.expression == "neutral"
    for _ in range(15):
        h.update(pos, 1 / 15)
    assert h.expression == "joy" and h.value == "positive"
    for _ in range(60):
        h.update(np.array([0, 1.0, 0, 0]), 1 / 15)
    assert h.expression == "sadness"
    for _ in range(90):
        h.update(None, 1 / 15)
    assert h.expression == "neutral"


def test_servo_command_clamped_to_limits() -> None:
    h = Head(HeadParams(min_us=1000, max_us=2000))
    h.set_expression("surprise")
    cmd = h.servo_command()
    assert set(cmd) == set(range(9))
    assert all(1000 <= v <= 2000 for v in cmd.values())


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"channels": (0, 1)}, "channels"),
        ({"min_us": 100}, "min_us"),
        ({"transition_s": 0}, "transition_s"),
    ],
)
def test_params_validated(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        HeadParams(**kw)
