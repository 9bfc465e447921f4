"""The web side: Starlette apps for the dashboard and the kiosk, served by uvicorn in a
background thread (needs the ``[live]`` extra).

Starlette rather than FastAPI: the pages talk over one websocket each, with messages the
server checks itself (:mod:`berenson.live.messages`); FastAPI's request models and OpenAPI
pages would add pydantic and nothing these two pages use.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import threading
import time
from collections.abc import Callable
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.responses import HTMLResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from berenson.errors import BerensonError
from berenson.live import DEFAULT_HOST
from berenson.live.messages import MessageError, parse

log = logging.getLogger(__name__)


def _page(name: str) -> str:
    return resources.files("berenson.live").joinpath("static", name).read_text(encoding="utf-8")


class Broadcast:
    """Latest-message-wins fan-out from any thread to the pages' websockets.

    :meth:`publish` stores the message and wakes the senders; a page that is slow to read
    simply gets the newest message when it is ready again (older ones are dropped), so the
    publisher never waits.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._latest: str | None = None
        self._version = 0
        self._events: set[asyncio.Event] = set()
        self.loop: asyncio.AbstractEventLoop | None = None
        self.sent = 0
        self.dropped = 0

    @property
    def clients(self) -> int:
        """Pages connected now."""
        return len(self._events)

    def publish(self, message: str) -> None:
        """Keep ``message`` as the latest and wake every page's sender (thread-safe, no wait)."""
        with self._lock:
            self._latest = message
            self._version += 1
        loop = self.loop
        if loop is not None and self._events:
            with contextlib.suppress(RuntimeError):  # loop closing
                loop.call_soon_threadsafe(self._wake)

    def _wake(self) -> None:
        for e in list(self._events):
            e.set()

    async def feed(self, ws: WebSocket, first: Callable[[], str | None] | None = None) -> None:
        """Send the latest messages to ``ws`` until it goes away."""
        event = asyncio.Event()
        self._events.add(event)
        seen = -1
        try:
            if first is not None and (m := first()) is not None:
                await ws.send_text(m)
            with self._lock:
                if self._latest is not None:
                    event.set()
            while True:
                await event.wait()
                event.clear()
                with self._lock:
                    msg, version = self._latest, self._version
                if msg is None or version == seen:
                    continue
                self.dropped += max(0, version - seen - 1) if seen >= 0 else 0
                seen = version
                await ws.send_text(msg)
                self.sent += 1
        finally:
            self._events.discard(event)


async def _receive_loop(
    ws: WebSocket,
    on_text: Callable[[dict[str, Any]], Any],
    on_bytes: Callable[[bytes], Any] | None = None,
) -> None:
    """Read the page's messages; bad ones get an error message back, the loop goes on."""
    while True:
        m = await ws.receive()
        if m["type"] == "websocket.disconnect":
            return
        try:
            if m.get("bytes") is not None:
                if on_bytes is None:
                    raise MessageError("this page takes no binary messages")
                reply = await on_bytes(m["bytes"])
            else:
                reply = on_text(parse(m.get("text") or ""))
                if asyncio.iscoroutine(reply):
                    reply = await reply
        except MessageError as exc:
            reply = {"type": "error", "message": str(exc)}
        except BerensonError as exc:
            reply = {"type": "error", "message": str(exc)}
        if reply is not None:
            await ws.send_text(json.dumps(reply))


def dashboard_app(live: Any, broadcast: Broadcast) -> Starlette:
    """The dashboard of a running visit: ``/`` the page, ``/ws`` its stream and controls."""

    async def index(request: Any) -> Response:
        return HTMLResponse(_page("dashboard.html"))

    async def stream(ws: WebSocket) -> None:
        await ws.accept()
        broadcast.loop = asyncio.get_running_loop()
        sender = asyncio.create_task(broadcast.feed(ws, lambda: json.dumps(live.hello)))
        try:
            await _receive_loop(ws, live.handle)
        except WebSocketDisconnect:
            pass
        finally:
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender

    return Starlette(routes=[Route("/", index), WebSocketRoute("/ws", stream)])


def kiosk_app(kiosk: Any, broadcast: Broadcast | None = None) -> Starlette:
    """The kiosk: ``/`` the page, ``/ws`` frames in (binary JPEG), answers out."""

    async def index(request: Any) -> Response:
        return HTMLResponse(_page("kiosk.html"))

    async def stream(ws: WebSocket) -> None:
        await ws.accept()
        session = kiosk.new_session()
        await ws.send_text(json.dumps(kiosk.hello(session)))
        sender = None
        if broadcast is not None:
            broadcast.loop = asyncio.get_running_loop()
            sender = asyncio.create_task(broadcast.feed(ws))

        async def on_bytes(data: bytes) -> dict[str, Any]:
            return await asyncio.to_thread(kiosk.frame, session, data)

        def on_text(msg: dict[str, Any]) -> Any:
            return asyncio.to_thread(kiosk.handle, session, msg)

        try:
            await _receive_loop(ws, on_text, on_bytes)
        except WebSocketDisconnect:
            pass
        finally:
            if sender is not None:
                sender.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await sender

    return Starlette(routes=[Route("/", index), WebSocketRoute("/ws", stream)])


class ServerThread:
    """uvicorn serving ``app`` on ``host:port`` in a daemon thread; use as a context manager.

    ``max_message_bytes`` is the websocket layer's limit: a larger message closes that page's
    connection (code 1009); below it the apps' own limits answer with an error message.
    """

    def __init__(
        self,
        app: Starlette,
        *,
        host: str = DEFAULT_HOST,
        port: int = 8765,
        max_message_bytes: int = 16 << 20,
    ) -> None:
        import uvicorn

        self.host = host
        config = uvicorn.Config(
            app, host=host, port=port, log_level="warning", lifespan="off", ws="websockets-sansio",
            ws_max_size=max_message_bytes,
        )  # fmt: skip
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, name="berenson-live", daemon=True)

    @property
    def port(self) -> int:
        """The port listened on (the real one when 0 was asked)."""
        for s in self.server.servers:
            for sock in s.sockets:
                return int(sock.getsockname()[1])
        return int(self.server.config.port)

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/"

    def start(self, timeout_s: float = 10.0) -> ServerThread:
        self._check_free()
        self.thread.start()
        t0 = time.monotonic()
        while not self.server.started:
            if not self.thread.is_alive():
                raise BerensonError(
                    f"cannot listen on {self.host}:{self.server.config.port} (in use or not allowed)"
                )
            if time.monotonic() - t0 > timeout_s:
                raise BerensonError(
                    f"the server on {self.host}:{self.server.config.port} did not start"
                )
            time.sleep(0.02)
        return self

    def _check_free(self) -> None:
        """A one-line error now for a port in use or an address not of this machine."""
        import socket

        port = int(self.server.config.port)
        if port == 0:
            return
        family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
        with socket.socket(family, socket.SOCK_STREAM) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                s.bind((self.host, port))
            except OSError as exc:
                raise BerensonError(
                    f"cannot listen on {self.host}:{port} ({exc.strerror})"
                ) from None

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)

    def __enter__(self) -> ServerThread:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
