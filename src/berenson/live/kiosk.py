"""The kiosk: a webcam (the page's, or a camera/video/folder on the server) is the robot's
eye, the page draws its face. Pluggable modes decide what a frame and a message do:
``teaching`` (show an object, press positive/negative), ``use`` (the face and the focus
points react, the preferred direction is an arrow), ``imitation`` (the robot shows random
expressions; the person imitates; face views are learned with the shown expression's value).

Framework-free: :mod:`berenson.live.server` passes it the page's bytes and messages.
"""

from __future__ import annotations

import base64
import logging
import re
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from berenson.errors import BerensonError
from berenson.live.messages import MessageError, choice
from berenson.live.panels import answer_labels, encode_jpeg

log = logging.getLogger(__name__)

LABELS = ("positive", "negative", "neutral", "surprise")
#: Largest webcam frame accepted (bytes of JPEG/PNG).
MAX_FRAME_BYTES = 512 * 1024
#: Largest frame side accepted after decoding (pixels).
MAX_FRAME_SIDE_PX = 2048
#: The camera's horizontal field of view, for the preferred-direction arrow.
FOV_DEG = 60.0
_BRAIN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}\.npz$")


@dataclass
class KioskSession:
    """One page (or the server's camera): its mode, face and last frame."""

    mode: str
    head: Any
    image: np.ndarray | None = None
    t_last: float | None = None
    frames: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


class KioskMode(Protocol):
    """A kiosk mode: what a frame does (``on_frame``) and the messages it takes."""

    name: str
    description: str

    def on_frame(
        self, kiosk: Kiosk, session: KioskSession, image: np.ndarray
    ) -> dict[str, Any]: ...

    def on_message(
        self, kiosk: Kiosk, session: KioskSession, msg: dict[str, Any]
    ) -> dict[str, Any]: ...


class UseMode:
    """The robot looks: focus points by value, the face reacts, the preferred direction."""

    name = "use"
    description = "the robot's face and focus points react to what it sees"

    def on_frame(self, kiosk: Kiosk, session: KioskSession, image: np.ndarray) -> dict[str, Any]:
        ans = kiosk.answer(image)
        dt = session.extra.pop("dt_s", 0.1)
        seen = ans.label is not None
        session.head.update(
            ans.feeling if seen else None, dt, ambiguity=ans.ambiguity if seen else None
        )
        return kiosk.answer_message(session, image, ans)

    def on_message(
        self, kiosk: Kiosk, session: KioskSession, msg: dict[str, Any]
    ) -> dict[str, Any]:
        raise MessageError(f"the {self.name} mode takes no {msg['type']!r} message")


class TeachingMode(UseMode):
    """Show an object, then press positive or negative, or make a face.

    ``teach``: the brain learns the last frame with the pressed value (the seeds' mouse).
    ``teach-face``: the last frame is held as the object; the next ``face_frames`` frames are
    the person's face, read by the kiosk's ISP group (learned in the imitation mode or given
    with ``--fer``) and integrated over those frames (:class:`berenson.social.isp.FaceReader`);
    the expression read is the value the object is learned with (the seeds' Cond. 2: the
    recognised facial expression is the unconditional stimulus).
    """

    name = "teaching"
    description = "show an object, then press positive or negative, or make a face"
    face_frames = 10

    def on_frame(self, kiosk: Kiosk, session: KioskSession, image: np.ndarray) -> dict[str, Any]:
        pending = session.extra.get("face_object")
        if pending is None:
            return super().on_frame(kiosk, session, image)
        with kiosk.lock:
            session.extra["face_reader"].observe(image)
        session.extra["face_left"] -= 1
        msg = super().on_frame(kiosk, session, image)
        if session.extra["face_left"] > 0:
            msg["face_teach"] = {"left": session.extra["face_left"]}
            return msg
        value = session.extra.pop("face_reader").value
        session.extra.pop("face_object")
        session.extra.pop("face_left")
        if value not in kiosk.brain.labels:
            msg["face_teach"] = {"left": 0, "value": value, "recruited": 0,
                                 "error": f"the brain has no {value!r} value"}  # fmt: skip
            return msg
        n = kiosk.learn(pending, value)
        msg["face_teach"] = {"left": 0, "value": value, "recruited": n}
        msg["neurons"] = kiosk.brain.n_neurons
        return msg

    def on_message(
        self, kiosk: Kiosk, session: KioskSession, msg: dict[str, Any]
    ) -> dict[str, Any]:
        if msg["type"] == "teach-face":
            from berenson.social.isp import FaceReader

            if session.image is None:
                raise MessageError("no camera frame yet: allow the camera, show the object")
            if kiosk.isp.n_neurons == 0:
                raise MessageError(
                    "the kiosk cannot read faces yet: play the imitation mode first "
                    "(or start with --fer FER.npz)"
                )
            session.extra.update(face_object=session.image.copy(), face_left=self.face_frames,
                                 face_reader=FaceReader(kiosk.isp))  # fmt: skip
            return {"type": "face-wait", "frames": self.face_frames}
        if msg["type"] != "teach":
            return super().on_message(kiosk, session, msg)
        label = choice(msg, "label", LABELS)
        if session.image is None:
            raise MessageError("no camera frame yet: allow the camera, then teach")
        n = kiosk.learn(session.image, label)
        return {"type": "taught", "label": label, "recruited": n, "neurons": kiosk.brain.n_neurons}


class ImitationMode(UseMode):
    """The seeds' imitation game (Cond. 1) at the kiosk, played with :mod:`berenson.social`.

    The robot's internal state IS follows the game's schedule (random expressions held a
    few seconds each, :class:`berenson.social.game.ImitationGame`); its face shows IS; the
    person imitates and the frames are learned by the kiosk's ISP group (face view -> IS),
    a group of its own, apart from the object brain. Frames in the first ``delay_s`` after a
    change of expression are not learned (the person has not reacted yet), and then only
    every ``learn_every``-th. A ``save-fer`` message saves the ISP as a fer file for
    ``berenson faces`` and ``berenson demo --teacher face --fer``.
    """

    name = "imitation"
    description = "imitate the robot's face; it learns to read your expressions"
    learn_every = 3
    delay_s = 0.5

    def __init__(self, rng: np.random.Generator | int | None = None) -> None:
        self.rng = np.random.default_rng(rng)

    def on_frame(self, kiosk: Kiosk, session: KioskSession, image: np.ndarray) -> dict[str, Any]:
        from berenson.body.head import VALUE_TO_EXPRESSION
        from berenson.social.game import GameParams, ImitationGame
        from berenson.social.isp import FaceReader

        now = kiosk.clock()
        game = session.extra.get("game")
        if game is None or now - session.extra["t0"] >= game.duration_s:  # a new round
            game = ImitationGame(kiosk.isp, GameParams(), rng=self.rng)
            session.extra.update(game=game, t0=now, seen=0)
            session.extra["reader"] = FaceReader(kiosk.isp, tau_frames=5.0)
        t = now - session.extra["t0"]
        value = game.expression_at(t)
        head = session.head
        head.set_expression(VALUE_TO_EXPRESSION.get(value, "neutral"))
        # The face shows IS, not the feeling: hold the feeling at that value.
        shown = np.array([lab == value for lab in head.labels], float)
        head.feeling = shown.copy()
        head.update(shown, session.extra.pop("dt_s", 0.1))
        settled = not game.changes_between(t - self.delay_s + 1e-9, t + 1e-9)  # reacted by now
        learned = 0
        if settled:
            session.extra["seen"] += 1
            if session.extra["seen"] % self.learn_every == 0:
                with kiosk.lock:
                    before = kiosk.isp.n_neurons
                    game.observe(image, t)
                    learned = kiosk.isp.n_neurons - before
                kiosk.taught.append(value)
        with kiosk.lock:
            reading = session.extra["reader"].observe(image) if kiosk.isp.n_neurons else None
        msg = kiosk.answer_message(session, image, kiosk.answer(image))
        msg["imitate"] = {
            "value": value, "learned": learned, "frames": game.frames,
            "isp_neurons": kiosk.isp.n_neurons, "reading": reading,
            "round_left_s": round(game.duration_s - t, 1),
        }  # fmt: skip
        return msg

    def on_message(
        self, kiosk: Kiosk, session: KioskSession, msg: dict[str, Any]
    ) -> dict[str, Any]:
        if msg["type"] == "save-fer":
            path = kiosk.brain_path(msg.get("name"))
            with kiosk.lock:
                kiosk.isp.save(path)
            return {"type": "saved", "name": path.name, "neurons": kiosk.isp.n_neurons}
        return super().on_message(kiosk, session, msg)


#: The modes a kiosk offers, by name (add one to plug a new mode in).
MODES: dict[str, Callable[[], Any]] = {
    "teaching": TeachingMode,
    "use": UseMode,
    "imitation": ImitationMode,
}


def decode_frame(data: bytes, *, max_bytes: int = MAX_FRAME_BYTES) -> np.ndarray:
    """A webcam frame (JPEG/PNG bytes) as a grayscale image; MessageError if unusable."""
    import cv2

    if not isinstance(data, bytes | bytearray):
        raise MessageError(f"a frame is binary image data, got {type(data).__name__}")
    if len(data) > max_bytes:
        raise MessageError(f"frame too large ({len(data)} bytes, at most {max_bytes})")
    if len(data) < 16:
        raise MessageError("frame too small to be an image")
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise MessageError("frame is not a JPEG or PNG image")
    if max(img.shape) > MAX_FRAME_SIDE_PX or min(img.shape) < 16:
        raise MessageError(
            f"frame is {img.shape[1]}x{img.shape[0]} px; sides must be 16..{MAX_FRAME_SIDE_PX}"
        )
    return img


class Kiosk:
    """The brain, the modes and the brain folder of one kiosk (thread-safe).

    Parameters
    ----------
    brain : the Brain to teach and use (a fresh one when None).
    isp : the face reader (:class:`berenson.social.isp.ISP`, e.g. from a fer file); a fresh
        one, learned in the imitation mode, when None.
    brain_dir : the only folder the page may save brains to and load them from.
    mode : the mode new pages start in.
    clock : wall clock in seconds (the face integrates over it; tests pass a fake).
    """

    def __init__(
        self,
        brain: Any = None,
        *,
        brain_dir: str | Path,
        isp: Any = None,
        mode: str = "teaching",
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        from berenson.brain import Brain, BrainParams

        self.brain = brain if brain is not None else Brain(BrainParams(model="nm"), labels=LABELS)
        missing = [v for v in ("positive", "negative") if v not in self.brain.labels]
        if missing:
            raise BerensonError(
                f"the brain has no {', '.join(missing)} value; the kiosk teaches those"
            )
        self.brain_dir = Path(brain_dir).resolve()
        self.modes = {name: make() for name, make in MODES.items()}
        if mode not in self.modes:
            raise BerensonError(f"unknown kiosk mode {mode!r}; known: {', '.join(self.modes)}")
        self.default_mode = mode
        self.clock = clock
        self.lock = threading.Lock()
        self.taught: list[str] = []
        self.shared: KioskSession | None = None  # the server camera's session, when there is one
        self._isp: Any = isp

    @property
    def isp(self) -> Any:
        """The kiosk's ISP group (face view -> expression), learned in the imitation mode."""
        if self._isp is None:
            from berenson.social.isp import ISP

            self._isp = ISP()
        return self._isp

    # -- sessions --------------------------------------------------------------------------
    def new_session(self) -> KioskSession:
        """A page's session (the server camera's one, shared, when frames come from there)."""
        from berenson.body.head import Head

        if self.shared is not None:
            return self.shared
        return KioskSession(mode=self.default_mode, head=Head(labels=self.brain.labels))

    def hello(self, session: KioskSession) -> dict[str, Any]:
        return {
            "type": "hello", "mode": session.mode, "labels": list(self.brain.labels),
            "modes": {n: m.description for n, m in self.modes.items()},
            "max_frame_bytes": MAX_FRAME_BYTES, "brain_dir": str(self.brain_dir),
            "neurons": self.brain.n_neurons, "face": self.face_b64(session),
            "source": "server" if session is self.shared and self.shared is not None else "page",
        }  # fmt: skip

    # -- the brain ---------------------------------------------------------------------------
    def answer(self, image: np.ndarray) -> Any:
        with self.lock:
            return self.brain.answer(image)

    def learn(self, image: np.ndarray, label: str) -> int:
        with self.lock:
            n = int(self.brain.learn(image, label))
        self.taught.append(label)
        return n

    # -- what a page sends -------------------------------------------------------------------
    def frame(self, session: KioskSession, data: bytes) -> dict[str, Any]:
        """One webcam frame from the page: the mode's answer (MessageError if unusable)."""
        return self.image(session, decode_frame(data))

    def image(self, session: KioskSession, image: np.ndarray) -> dict[str, Any]:
        """One decoded grayscale frame through the session's mode."""
        now = self.clock()
        session.extra["dt_s"] = 0.1 if session.t_last is None else min(1.0, now - session.t_last)
        session.t_last = now
        session.image = image
        session.frames += 1
        return self.modes[session.mode].on_frame(self, session, image)

    def handle(self, session: KioskSession, msg: dict[str, Any]) -> dict[str, Any]:
        """One control message: mode, save, load, or the mode's own (teach ...)."""
        kind = msg["type"]
        if kind == "mode":
            session.mode = choice(msg, "mode", tuple(self.modes))
            session.extra.clear()
            return {"type": "mode", "mode": session.mode}
        if kind in ("save", "load"):
            path = self.brain_path(msg.get("name"))
            if kind == "save":
                with self.lock:
                    self.brain.save(path)
                return {"type": "saved", "name": path.name, "neurons": self.brain.n_neurons}
            from berenson.brain import Brain

            brain = Brain.load(path)
            if any(v not in brain.labels for v in ("positive", "negative")):
                raise MessageError(f"{path.name}: the brain has no positive/negative value")
            with self.lock:
                self.brain = brain
            return {"type": "loaded", "name": path.name, "neurons": brain.n_neurons}
        return self.modes[session.mode].on_message(self, session, msg)

    def brain_path(self, name: Any) -> Path:
        """``name`` inside the brain folder (a plain ``*.npz`` file name, nothing else)."""
        if not isinstance(name, str) or not _BRAIN_NAME.match(name):
            raise MessageError(
                "'name' must be a plain file name ending in .npz (letters, digits, _ . -)"
            )
        path = (self.brain_dir / name).resolve()
        if path.parent != self.brain_dir:
            raise MessageError("brains are saved only in the kiosk's folder")
        return path

    # -- what the page gets back -------------------------------------------------------------
    def face_b64(self, session: KioskSession) -> str:
        from berenson.body.face import draw_face

        return base64.b64encode(
            encode_jpeg(draw_face(session.head.dof_positions(), size_px=200), quality=85)
        ).decode()

    def answer_message(
        self, session: KioskSession, image: np.ndarray, ans: Any, *, with_image: bool = False
    ) -> dict[str, Any]:
        """The answer the page draws: points in [0, 1] of the frame, value, face, arrow."""
        from berenson.vision.frontend import FrontEndParams

        fp = FrontEndParams() if not hasattr(self.brain, "params") else self.brain.params.frontend
        w, h = float(fp.width_px), float(fp.height_px)
        pts = np.asarray(ans.points, float).reshape(-1, 2)
        arrow = None
        if ans.position is not None:
            arrow = round((ans.position[0] / w - 0.5) * FOV_DEG, 1)  # + : to the right
        msg = {
            "type": "answer", "mode": session.mode, "label": ans.label,
            "position": None if ans.position is None else [round(ans.position[0] / w, 3), round(ans.position[1] / h, 3)],
            "ambiguity": round(float(ans.ambiguity), 3),
            "points": [[round(x / w, 3), round(y / h, 3), lab] for (x, y), lab in zip(pts, answer_labels(ans), strict=False)],
            "arrow_deg": arrow, "expression": session.head.expression,
            "face": self.face_b64(session), "neurons": self.brain.n_neurons, "frames": session.frames,
        }  # fmt: skip
        if with_image:
            msg["image"] = base64.b64encode(encode_jpeg(image, quality=70)).decode()
        return msg


class CameraSource:
    """Frames from the server's side: an OpenCV camera index, a video file or a folder of
    images (looped), through the kiosk, each answer (with its image) published to the pages."""

    def __init__(
        self, spec: str, kiosk: Kiosk, publish: Callable[[str], None], *, fps: float = 10.0
    ) -> None:
        import cv2

        self.kiosk, self.publish, self.fps = kiosk, publish, fps
        self.session = kiosk.new_session()
        kiosk.shared = self.session
        self._stop = threading.Event()
        self._files: list[Path] = []
        self._cap = None
        p = Path(spec)
        if spec.isdigit():
            self._cap = cv2.VideoCapture(int(spec))
            if not self._cap.isOpened():
                raise BerensonError(f"camera {spec} cannot be opened", path="--camera")
        elif p.is_dir():
            from berenson.io import is_image_path

            self._files = sorted(f for f in p.iterdir() if is_image_path(f))
            if not self._files:
                raise BerensonError("no images in this folder", path=p)
        elif p.is_file():
            self._cap = cv2.VideoCapture(str(p))
            if not self._cap.isOpened():
                raise BerensonError("not a video OpenCV can read", path=p)
        else:
            raise BerensonError("no such camera index, video or folder", path=p)
        self._k = 0
        self.thread = threading.Thread(target=self._run, name="berenson-kiosk-camera", daemon=True)

    def read(self) -> np.ndarray | None:
        """The next frame as grayscale (video and folders loop)."""
        import cv2

        if self._files:
            from berenson.io import read_image

            f = self._files[self._k % len(self._files)]
            self._k += 1
            return read_image(f)
        ok, frame = self._cap.read()
        if not ok and self._cap.get(cv2.CAP_PROP_FRAME_COUNT) > 0:
            self._cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
            ok, frame = self._cap.read()
        return cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY) if ok else None

    def _run(self) -> None:
        import json

        while not self._stop.is_set():
            t0 = time.monotonic()
            try:
                img = self.read()
                if img is not None:
                    msg = self.kiosk.image(self.session, img)
                    msg["image"] = base64.b64encode(encode_jpeg(img, quality=70)).decode()
                    msg["source"] = "server"
                    self.publish(json.dumps(msg))
            except (BerensonError, MessageError) as exc:
                log.warning("camera: %s", exc)
            self._stop.wait(max(0.0, 1.0 / self.fps - (time.monotonic() - t0)))

    def start(self) -> CameraSource:
        self.thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self.thread.join(timeout=5)
        if self._cap is not None:
            self._cap.release()
