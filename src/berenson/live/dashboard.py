"""The live dashboard's side of a visit: an observer that publishes what the robot sees and
does, paces the loop (pause, step, speed) and passes the page's joystick and teaching on.

Publishing never waits for a page: each frame goes to a ``publish`` callback that keeps only
the latest one (see :class:`berenson.live.server.Broadcast`), and frames are built at most
``max_fps`` times per wall-clock second and only while a page is connected.
"""

from __future__ import annotations

import base64
import json
import math
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from berenson.live.messages import MessageError, choice, number
from berenson.live.observer import VisitObserver
from berenson.live.panels import MapView, answer_labels, camera_panel, encode_jpeg, encode_png
from berenson.live.trace import MotorTrace

#: Speeds the page offers (multiples of real time; 0 = as fast as the machine goes).
SPEEDS = (0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
#: A held arrow key must be repeated within this wall-clock time, or the joystick is released.
JOYSTICK_HOLD_S = 0.6
TEACH_LABELS = ("positive", "negative")


class VisitAborted(RuntimeError):
    """Raised in the visit's thread by :meth:`LiveVisit.abort` to end the visit early."""


def _b64(data: bytes) -> str:
    return base64.b64encode(data).decode("ascii")


class LiveVisit(VisitObserver):
    """Observer of a visit for the dashboard.

    Parameters
    ----------
    publish : called with each message (a JSON string) from the visit's thread; must not block.
    clients : how many pages are connected now (frames are built only when > 0).
    speed : multiple of real time the visit is paced to (0: not paced).
    max_fps : frames built per wall-clock second at most.
    clock, sleep : wall clock and sleep (tests pass fakes).
    """

    def __init__(
        self,
        publish: Callable[[str], None],
        *,
        clients: Callable[[], int] = lambda: 1,
        speed: float = 1.0,
        max_fps: float = 15.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if speed not in SPEEDS:
            raise ValueError(f"speed must be one of {SPEEDS}")
        self.publish = publish
        self.clients = clients
        self.max_fps = max_fps
        self.clock = clock
        self._cv = threading.Condition()
        self.speed = speed
        self.paused = False
        self.stopped = False
        self.aborted = False
        self._steps = 0
        self._teach: list[str] = []
        self._joystick: tuple[float, float] | None = None  # (heading_rad, expires at)
        self._anchor: tuple[float, float] | None = None  # (wall, sim t) the pacing counts from
        self.taught: list[tuple[float, str]] = []
        self.frames_built = 0
        self._last_build = -math.inf
        self._map: MapView | None = None
        self.hello: dict[str, Any] = {"type": "hello", "state": "teaching"}
        self._trace = MotorTrace()
        self._face_key: tuple[int, ...] | None = None
        self._face_b64 = ""
        self.t_s = 0.0
        self._wall0 = clock()
        self._t_wall_start: float | None = None

    # -- the visit's side ----------------------------------------------------------------
    def on_start(self, museum: Any, learned: dict[str, str]) -> None:
        self._map = MapView(museum, learned)
        self.hello = {
            "type": "hello", "state": "visiting", "map": _b64(encode_png(self._map.base)),
            "map_transform": self._map.transform(), "speeds": list(SPEEDS),
            "learned": learned,
        }  # fmt: skip
        self._t_wall_start = self.clock()
        self.publish(json.dumps(self.hello))

    def on_vision(self, t_s: float, image: Any, answer: Any, head: Any, robot: Any) -> list[str]:
        self.t_s = t_s
        self._pace(t_s, hold=False)  # vision frames fall between motor ticks: pace them too
        now = self.clock()
        # 0.9: frames due at exactly max_fps are not skipped for a jitter of the clock
        if self.clients() > 0 and now - self._last_build >= 0.9 / self.max_fps:
            self._last_build = now
            self.publish(json.dumps(self.frame_message(t_s, image, answer, head, robot)))
            self.frames_built += 1
        with self._cv:
            labels, self._teach = self._teach, []
        self.taught.extend((t_s, lab) for lab in labels)
        return labels

    def joystick(self) -> Any:
        from berenson.motor.behaviours import JoystickCommand

        with self._cv:
            j = self._joystick
            if j is None:
                return None
            if self.clock() > j[1]:
                self._joystick = None
                return None
            return JoystickCommand(j[0])

    def on_motor(self, t_s: float, output: Any, robot: Any) -> None:
        self._trace.add(output, robot)
        self._pace(t_s, hold=True)
        if self.aborted:
            raise VisitAborted("the visit was stopped")

    def _pace(self, t_s: float, *, hold: bool) -> None:
        """Wait until wall time catches up with ``t_s`` at the speed asked; ``hold``: the
        motor tick, where a pause holds the loop (one step = one motor tick)."""
        with self._cv:
            if hold and self.paused and not self.stopped:
                if self._steps > 0:
                    self._steps -= 1
                else:
                    while self.paused and self._steps == 0 and not self.stopped:
                        self._cv.wait(0.2)
                    if self._steps > 0:
                        self._steps -= 1
                self._anchor = None
            speed = self.speed
        if speed <= 0 or self.stopped:
            self._anchor = None
            return
        now = self.clock()
        if self._anchor is None:
            self._anchor = (now, t_s)
            return
        target = self._anchor[0] + (t_s - self._anchor[1]) / speed
        if target - now > 0:
            with self._cv:  # a wait that pause/speed/stop cut short
                self._cv.wait(target - now)
        elif now - target > 0.5:  # the loop is slower than asked: no catching up in a burst
            self._anchor = (now, t_s)

    def frame_message(
        self, t_s: float, image: Any, answer: Any, head: Any, robot: Any
    ) -> dict[str, Any]:
        """What the page draws for this instant (camera, field, map, face, answer)."""
        from berenson.body.face import draw_face

        cam = camera_panel(image, points=answer.points, point_labels=answer_labels(answer), winner=answer.position, label=answer.label)  # fmt: skip
        dofs = head.dof_positions()
        key = tuple(int(v) for v in dofs.values())
        if key != self._face_key:
            self._face_key = key
            self._face_b64 = _b64(encode_jpeg(draw_face(dofs, size_px=160), quality=85))
        pose = robot.pose
        path = np.asarray(self._trace.path[-2000:], float).reshape(-1, 2)
        if len(path) > 500:
            path = path[:: int(math.ceil(len(path) / 500))]
        wall = self.clock() - (self._t_wall_start or self._wall0)
        return {
            "type": "frame", "t_s": round(t_s, 2), "camera": _b64(encode_jpeg(cam, quality=75)),
            "face": self._face_b64, "expression": head.expression,
            "answer": {
                "label": answer.label,
                "position": None if answer.position is None else [round(float(v), 1) for v in answer.position],
                "ambiguity": round(float(answer.ambiguity), 3),
                "feeling": [round(float(v), 3) for v in np.asarray(answer.feeling)],
            },
            "field": [round(float(v), 3) for v in self._trace.activity],
            "heading_deg": round(math.degrees(pose.theta_rad), 1),
            "headings": [round(v, 1) for v in self._trace.headings[-300:]],
            "pose": [round(pose.x_m, 2), round(pose.y_m, 2), round(pose.theta_rad, 3)],
            "path": np.round(path, 2).tolist(),
            "visitors": np.round(np.asarray(robot.visitors.circles())[:, :2], 2).tolist(),
            "paused": self.paused, "speed": self.speed, "taught": len(self.taught),
            "realtime_factor": round(t_s / wall, 2) if wall > 0 else None,
            "joystick": self._joystick is not None,
        }  # fmt: skip

    # -- the page's side -----------------------------------------------------------------
    def handle(self, msg: dict[str, Any]) -> dict[str, Any]:
        """Apply one control message from a page; return the reply (MessageError if bad)."""
        kind = msg["type"]
        with self._cv:
            if kind == "pause":
                self.paused = True
            elif kind == "resume":
                self.paused = False
            elif kind == "step":
                if not self.paused:
                    raise MessageError("step works while paused")
                self._steps += 1
            elif kind == "speed":
                v = number(msg, "value", 0.0, max(SPEEDS))
                if v not in SPEEDS:
                    raise MessageError(
                        f"'value' must be one of {', '.join(f'{s:g}' for s in SPEEDS)}"
                    )
                self.speed = v
                self._anchor = None
            elif kind == "joystick":
                if msg.get("heading_deg") is None:
                    self._joystick = None
                else:
                    h = number(msg, "heading_deg", -360.0, 360.0)
                    self._joystick = (math.radians(h), self.clock() + JOYSTICK_HOLD_S)
            elif kind == "teach":
                self._teach.append(choice(msg, "label", TEACH_LABELS))
            else:
                raise MessageError(f"unknown message type {json.dumps(kind)}")
            self._cv.notify_all()
            return {"type": "ack", "for": kind, "paused": self.paused, "speed": self.speed}

    def abort(self) -> None:
        """End the visit at its next motor tick (it raises :class:`VisitAborted` there)."""
        self.aborted = True
        self.stop()

    def stop(self) -> None:
        """Let a paused or paced loop run to its end without waiting."""
        with self._cv:
            self.stopped = True
            self.paused = False
            self._cv.notify_all()
