"""The visit's video: camera, heading field and map panels side by side, one frame every
``every_s`` simulated seconds, written as MP4 (OpenCV's VideoWriter) or GIF (Pillow) when
no MP4 encoder opens."""

from __future__ import annotations

import contextlib
import logging
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from berenson.live.observer import VisitObserver
from berenson.live.panels import MapView, answer_labels, camera_panel, field_panel, fit_height
from berenson.live.trace import MotorTrace

log = logging.getLogger(__name__)

PANEL_HEIGHT_PX = 240


class VisitRecorder(VisitObserver):
    """Keeps what the video needs while the visit runs; :meth:`write` makes the file.

    Parameters
    ----------
    every_s : simulated seconds between two video frames.
    fps : frames per second of the video (so it plays ``fps * every_s`` times faster).
    max_frames : frames kept at most (later ones are dropped, the visit goes on).
    """

    def __init__(self, *, every_s: float = 1.0, fps: float = 10.0, max_frames: int = 900) -> None:
        if not (math.isfinite(every_s) and every_s > 0 and fps > 0 and max_frames > 0):
            raise ValueError("every_s, fps and max_frames must be > 0")
        self.every_s = every_s
        self.fps = fps
        self.max_frames = max_frames
        self.frames: list[dict[str, Any]] = []
        self._next_t = 0.0
        self._trace = MotorTrace()
        self._map: MapView | None = None

    def on_start(self, museum: Any, learned: dict[str, str]) -> None:
        self._map = MapView(museum, learned, px_per_m=12.0)

    def on_motor(self, t_s: float, output: Any, robot: Any) -> None:
        self._trace.add(output, robot)

    def on_vision(self, t_s: float, image: Any, answer: Any, head: Any, robot: Any) -> tuple[()]:
        if t_s + 1e-9 < self._next_t or len(self.frames) >= self.max_frames:
            return ()
        self._next_t += self.every_s
        self.frames.append({
            "t_s": t_s, "image": np.array(image, copy=True),
            "points": np.asarray(answer.points, float).copy(), "labels": answer_labels(answer),
            "winner": answer.position, "label": answer.label,
            "activity": self._trace.activity.copy(),
            "headings": np.array(self._trace.headings[-300:]),
            "path_len": len(self._trace.path), "pose": robot.pose,
            "visitors": np.asarray(robot.visitors.circles(), float).copy(),
        })  # fmt: skip
        return ()

    def compose(self, k: int) -> np.ndarray:
        """Video frame ``k`` (RGB): camera | field | map, with the simulated time."""
        import cv2

        f = self.frames[k]
        cam = camera_panel(f["image"], points=f["points"], point_labels=f["labels"], winner=f["winner"], label=f["label"])  # fmt: skip
        cam = fit_height(cam, PANEL_HEIGHT_PX)
        heading = f["headings"][-1] if len(f["headings"]) else 0.0
        fld = field_panel(f["activity"], heading, f["headings"], height_px=PANEL_HEIGHT_PX)
        panels = [cam, fld]
        if self._map is not None:
            path = np.array(self._trace.path[: f["path_len"]]).reshape(-1, 2)
            panels.append(
                fit_height(self._map.draw(path, f["pose"], f["visitors"]), PANEL_HEIGHT_PX)
            )
        img = np.ascontiguousarray(np.concatenate(panels, axis=1))
        cv2.putText(img, f"t = {f['t_s']:.0f} s", (8, PANEL_HEIGHT_PX - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1, cv2.LINE_AA)  # fmt: skip
        return img

    def write(self, out_dir: str | Path, *, name: str = "visit") -> Path | None:
        """Write ``name.mp4`` (or ``name.gif``) under ``out_dir``; None when nothing was recorded."""
        if not self.frames:
            return None
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        frames = [self.compose(k) for k in range(len(self.frames))]
        h = max(f.shape[0] for f in frames)
        w = max(f.shape[1] for f in frames)
        w += w % 2
        h += h % 2
        frames = [np.pad(f, ((0, h - f.shape[0]), (0, w - f.shape[1]), (0, 0))) for f in frames]
        path = write_mp4(frames, out / f"{name}.mp4", fps=self.fps)
        if path is None:
            path = write_gif(frames, out / f"{name}.gif", fps=self.fps)
        return path


def write_mp4(frames: list[np.ndarray], path: Path, *, fps: float) -> Path | None:
    """MPEG-4 video of RGB frames through OpenCV, atomically; None when no encoder opens."""
    import cv2

    h, w = frames[0].shape[:2]
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".mp4", dir=path.parent)
    os.close(fd)
    try:
        wr = cv2.VideoWriter(tmp, cv2.VideoWriter_fourcc(*"mp4v"), float(fps), (w, h))
        if not wr.isOpened():
            log.info("no MP4 encoder in this OpenCV; writing a GIF instead")
            return None
        for f in frames:
            wr.write(np.ascontiguousarray(f[..., ::-1]))
        wr.release()
        if os.path.getsize(tmp) == 0:
            return None
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
        tmp = ""
        return path
    finally:
        if tmp:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def write_gif(frames: list[np.ndarray], path: Path, *, fps: float) -> Path:
    """Animated GIF of RGB frames through Pillow (halved in size), atomically."""
    from PIL import Image

    from berenson.io import atomic_open

    ims = [Image.fromarray(f[::2, ::2]) for f in frames]
    with atomic_open(path, "wb") as fh:
        ims[0].save(
            fh, format="GIF", save_all=True, append_images=ims[1:], duration=int(1000 / fps), loop=0
        )
    return path
