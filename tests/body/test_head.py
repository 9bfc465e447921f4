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


def test_doubt_cue_over_the_expression() -> None:
    from berenson.body.head import DOUBT

    joy = np.array([1.0, 0.0, 0.0, 0.0])
    shown, hidden = Head(HeadParams(show_doubt=True)), Head(HeadParams())
    changed = [shown.update(joy, 0.1, ambiguity=1.0) for _ in range(40)]
    for _ in range(40):
        hidden.update(joy, 0.1, ambiguity=1.0)
    assert shown.expression == hidden.expression == "joy"
    assert shown.doubtful and hidden.doubtful  # measured either way, shown only if asked
    assert any(changed)
    cue = shown.positions_us() - hidden.positions_us()
    assert np.allclose(cue, shown.params.doubt_us * DOUBT)
    cmd_s, cmd_h = shown.servo_command(), hidden.servo_command()
    assert [cmd_s[c] - cmd_h[c] for c in range(9)] == [250, 250, -250, -250, 0, 0, 0, 0, 0]
    # the cue fades out smoothly once the views are clear again
    shown.update(joy, 0.1, ambiguity=0.0)
    for _ in range(40):
        shown.update(joy, 0.1, ambiguity=0.0)
    assert not shown.doubtful
    assert np.allclose(shown.positions_us(), pose_us("joy"))


def test_doubt_cue_is_clamped_to_the_servo_limits() -> None:
    h = Head(HeadParams(show_doubt=True, doubt_us=500, max_us=1900))
    for _ in range(40):
        h.update(np.array([0.0, 0.0, 0.0, 1.0]), 0.1, ambiguity=1.0)  # surprise: brows 1950
    assert h.expression == "surprise" and max(h.servo_command().values()) <= 1900
    assert h.positions_us().max() <= 1900


@pytest.mark.parametrize(("kw", "msg"), [({"doubt_threshold": 0.0}, "doubt_threshold"),
                                         ({"doubt_us": 900}, "doubt_us")])  # fmt: skip
def test_doubt_params_validated(kw, msg) -> None:
    with pytest.raises(ValueError, match=msg):
        HeadParams(**kw)
