"""The dashboard's observer and messages, without a browser: controls, pacing, bad input."""

from __future__ import annotations

import json
import threading

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.live.dashboard import JOYSTICK_HOLD_S, LiveVisit
from berenson.live.messages import MessageError, parse


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def make(**kw):
    sent: list[str] = []
    clock = FakeClock()
    return LiveVisit(sent.append, clock=clock, **kw), sent, clock


@pytest.mark.parametrize(
    "text, problem",
    [
        ("{not json", "not JSON"),
        ("[1, 2]", "JSON object"),
        ('{"type": 3}', "string 'type'"),
        ("x" * 5000, "too long"),
    ],
)
def test_parse_rejects_with_a_clear_message(text, problem):
    with pytest.raises(MessageError, match=problem):
        parse(text)


@pytest.mark.parametrize(
    "msg, problem",
    [
        ({"type": "speed", "value": "fast"}, "must be a number"),
        ({"type": "speed", "value": 3.0}, "one of"),
        ({"type": "speed", "value": float("nan")}, "must be a number"),
        ({"type": "speed", "value": True}, "must be a number"),
        ({"type": "joystick", "heading_deg": 1e9}, r"\[-360, 360\]"),
        ({"type": "teach", "label": "surprise"}, "positive, negative"),
        ({"type": "teach"}, "positive, negative"),
        ({"type": "step"}, "while paused"),
        ({"type": "explode"}, "unknown message type"),
    ],
)
def test_bad_controls_are_refused(msg, problem):
    live, _, _ = make()
    with pytest.raises(MessageError, match=problem):
        live.handle(msg)


def test_controls_change_the_state():
    live, _, clock = make(clients=lambda: 0)
    assert live.handle({"type": "pause"})["paused"] is True
    live.handle({"type": "step"})
    assert live._steps == 1
    assert live.handle({"type": "speed", "value": 4})["speed"] == 4.0
    live.handle({"type": "teach", "label": "positive"})
    assert live.on_vision(1.0, None, None, None, None) == ["positive"]
    live.handle({"type": "joystick", "heading_deg": 90})
    j = live.joystick()
    assert j is not None and abs(j.heading_rad - 1.5707963) < 1e-6
    clock.t += JOYSTICK_HOLD_S + 0.1  # released when the page stops repeating it
    assert live.joystick() is None
    live.handle({"type": "joystick", "heading_deg": 0})
    live.handle({"type": "joystick", "heading_deg": None})
    assert live.joystick() is None


def test_teaching_goes_to_the_next_frame_only():
    live, _, _ = make(clients=lambda: 0)
    live.handle({"type": "teach", "label": "negative"})
    live.handle({"type": "teach", "label": "positive"})
    assert live.on_vision(2.0, None, None, None, None) == ["negative", "positive"]
    assert live.on_vision(2.1, None, None, None, None) == []
    assert [lab for _, lab in live.taught] == ["negative", "positive"]


class _Out:
    activity = [0.0] * 10


class _Pose:
    x_m, y_m, theta_rad = 1.0, 2.0, 0.0


class _Robot:
    pose = _Pose()


def test_pause_blocks_the_loop_until_step_or_resume():
    live, _, _ = make(speed=0.0)
    live.handle({"type": "pause"})
    done = threading.Event()

    def tick():
        live.on_motor(0.0, _Out(), _Robot())
        done.set()

    th = threading.Thread(target=tick)
    th.start()
    assert not done.wait(0.3)  # paused: the tick waits
    live.handle({"type": "step"})
    assert done.wait(2.0)  # one step lets one tick through
    th.join()
    done.clear()
    th = threading.Thread(target=tick)
    th.start()
    assert not done.wait(0.3)
    live.stop()  # the end of the command never hangs on a paused loop
    assert done.wait(2.0)
    th.join()


def test_no_frames_are_built_without_pages():
    live, sent, _ = make(clients=lambda: 0)
    live.on_vision(0.5, None, None, None, None)
    assert sent == [] and live.frames_built == 0


def test_hello_before_the_visit_says_teaching():
    live, _, _ = make()
    assert json.loads(json.dumps(live.hello))["state"] == "teaching"


_json = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=8),
    lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=6), c, max_size=3),
    max_leaves=6,
)


@settings(max_examples=200, deadline=None)
@given(
    kind=st.sampled_from(["pause", "resume", "step", "speed", "joystick", "teach", "other"]),
    fields=st.dictionaries(
        st.sampled_from(["value", "heading_deg", "label", "x"]), _json, max_size=3
    ),
)
def test_any_control_message_is_applied_or_refused_cleanly(kind, fields):
    live, _, _ = make(clients=lambda: 0)
    try:
        reply = live.handle({"type": kind, **fields})
    except MessageError:
        return
    assert reply["type"] == "ack" and live.speed in (0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
