"""What ``berenson demo`` attaches to a visit: the live dashboard (``--live``) and the video
recorder (unless ``--no-video``), as one context manager."""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from berenson.live import DEFAULT_HOST, DEFAULT_PORT, require_live
from berenson.live.observer import Observers, VisitObserver
from berenson.live.recording import VisitRecorder

log = logging.getLogger(__name__)

LOOPBACK = ("127.0.0.1", "localhost", "::1")


class VisitSession:
    """Dashboard and/or recorder around one visit.

    Parameters
    ----------
    live : serve the dashboard on ``host:port`` while the visit runs.
    video : record the video written by :meth:`write_video`.
    say : prints the dashboard's URL (and the warning for a non-local host).
    """

    def __init__(
        self,
        *,
        live: bool = False,
        video: bool = True,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        speed: float = 1.0,
        say: Callable[[str], None] = print,
    ) -> None:
        self.live_requested = live
        self.host, self.port, self.speed, self.say = host, port, speed, say
        self.recorder = VisitRecorder() if video else None
        self.live: Any = None
        self.server: Any = None
        self.broadcast: Any = None

    def __enter__(self) -> VisitSession:
        if self.live_requested:
            require_live("berenson demo --live")
            from berenson.live.dashboard import LiveVisit
            from berenson.live.server import Broadcast, ServerThread, dashboard_app

            self.broadcast = Broadcast()
            bc = self.broadcast
            self.live = LiveVisit(bc.publish, clients=lambda: bc.clients, speed=self.speed)
            self.server = ServerThread(
                dashboard_app(self.live, bc), host=self.host, port=self.port
            ).start()
            if self.host not in LOOPBACK:
                self.say(
                    f"berenson: warning: listening on {self.host}: anyone who reaches it can watch and steer the robot"
                )
            self.say(f"Berenson live: {self.server.url}  (Ctrl-C to stop)")
        return self

    @property
    def observer(self) -> VisitObserver | None:
        """The observer to pass to ``run_visit`` (None when nothing watches)."""
        parts = [o for o in (self.live, self.recorder) if o is not None]
        return Observers(parts) if parts else None

    def write_video(self, out_dir: str | Path) -> Path | None:
        """The recorded video under ``out_dir`` (None without a recorder or frames)."""
        return None if self.recorder is None else self.recorder.write(out_dir)

    def finished(self, report: str | Path) -> None:
        """Tell the pages the visit is over and where the report is."""
        if self.broadcast is not None:
            self.broadcast.publish(json.dumps({"type": "end", "report": str(report)}))
            time.sleep(0.3)  # the senders wake and send it before the server stops

    def __exit__(self, *exc: object) -> None:
        if self.live is not None:
            self.live.stop()
        if self.server is not None:
            self.server.stop()
