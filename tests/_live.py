"""Helpers of the live tests (tests/ is on pythonpath): a visit with its dashboard running,
receiving websocket messages of a kind, and the skip marks."""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

import pytest

HAVE_WEB = all(importlib.util.find_spec(m) for m in ("starlette", "uvicorn", "websockets"))
needs_web = pytest.mark.skipif(
    not HAVE_WEB, reason="the [live] extra (starlette, uvicorn, websockets) is not installed"
)

SCREENSHOTS = Path(os.environ.get("BERENSON_SCREENSHOTS", "out/screenshots"))


def chromium_path() -> str | None:
    """The system Chromium (Debian's package), or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


class RunningVisit:
    """A short visit in a thread with the dashboard on a free local port."""

    def __init__(
        self, visit_s: float = 30.0, speed: float = 1.0, video: bool = False, rng: int = 0
    ) -> None:
        import threading

        from berenson.experiments.visit.run import VisitParams
        from berenson.live.session import VisitSession

        self.params = VisitParams(visit_s=visit_s, snapshots=0, neutral_views=4)
        self.session = VisitSession(live=True, video=video, port=0, speed=speed, say=lambda s: None)
        self.result = None
        self.error: BaseException | None = None
        self.rng = rng
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        from berenson.experiments.visit.run import run_visit
        from berenson.live.dashboard import VisitAborted

        try:
            self.result = run_visit(self.params, rng=self.rng, observer=self.session.observer)
        except VisitAborted:
            pass
        except BaseException as exc:  # noqa: BLE001 - reported by the test
            self.error = exc

    @property
    def live(self):
        return self.session.live

    @property
    def url(self) -> str:
        return self.session.server.url

    @property
    def ws_url(self) -> str:
        return self.url.replace("http://", "ws://") + "ws"

    def __enter__(self) -> RunningVisit:
        self.session.__enter__()
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.session.live.abort()
        self.thread.join(timeout=60)
        self.session.__exit__(*exc)


def receive_until(ws, kind: str, *, timeout_s: float = 30.0, n: int = 1) -> list[dict]:
    """Messages of type ``kind`` received on a websockets sync connection (``n`` of them)."""
    import json
    import time

    got = []
    t_end = time.monotonic() + timeout_s
    while len(got) < n:
        left = t_end - time.monotonic()
        if left <= 0:
            raise AssertionError(f"no {kind!r} message within {timeout_s} s")
        m = json.loads(ws.recv(timeout=left))
        if m["type"] == kind:
            got.append(m)
    return got
