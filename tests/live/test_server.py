"""The dashboard and kiosk servers over real local websockets: frames arrive, controls act,
bad messages get an error back and do not stop the visit or the kiosk."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from _live import needs_web, receive_until

pytestmark = needs_web


def _connect(url: str):
    from websockets.sync.client import connect

    return connect(url, max_size=8 << 20, open_timeout=10)


@pytest.fixture(scope="module")
def visit():
    """One long visit paced to real time, shared by the tests of this module."""
    from _live import RunningVisit

    with RunningVisit(visit_s=600.0, speed=1.0) as v:
        yield v


def test_server_binds_to_localhost_by_default(visit):
    assert visit.session.server.host == "127.0.0.1"
    assert visit.url.startswith("http://127.0.0.1:")


def test_frames_arrive_and_controls_act(visit):
    v = visit
    with _connect(v.ws_url) as ws:
        hello = receive_until(ws, "hello")[0]
        assert hello["type"] == "hello"
        frames = receive_until(ws, "frame", n=3, timeout_s=60)
        f = frames[-1]
        assert f["camera"] and f["face"] and len(f["field"]) == 72 and f["pose"]
        assert {"label", "position", "ambiguity"} <= set(f["answer"])
        assert f["t_s"] > frames[0]["t_s"]
        ws.send(json.dumps({"type": "pause"}))
        assert receive_until(ws, "ack")[0]["paused"] is True
        t_paused = v.live.t_s
        time.sleep(0.5)
        assert v.live.t_s - t_paused < 0.2  # at most the tick in progress
        ws.send(json.dumps({"type": "teach", "label": "positive"}))
        receive_until(ws, "ack")
        ws.send(json.dumps({"type": "resume"}))
        receive_until(ws, "ack")
        t0 = time.monotonic()
        while not v.live.taught and time.monotonic() - t0 < 20:
            time.sleep(0.05)
        assert [lab for _, lab in v.live.taught] == ["positive"]


@pytest.mark.parametrize(
    "send, problem",
    [
        ("{oops", "not JSON"),
        ('"pause"', "JSON object"),
        ('{"type": "speed", "value": "x"}', "must be a number"),
        ('{"type": "teach", "label": 7}', "positive, negative"),
        ("x" * 100_000, "too long"),
        (b"\x00" * 1000, "no binary"),
    ],
)
def test_bad_messages_get_an_error_and_the_visit_goes_on(visit, send, problem):
    v = visit
    with _connect(v.ws_url) as ws:
        receive_until(ws, "frame", timeout_s=60)
        ws.send(send)
        err = receive_until(ws, "error")[0]
        assert problem in err["message"]
        t = v.live.t_s
        receive_until(ws, "frame", n=2)
        assert v.live.t_s > t and v.thread.is_alive() and v.error is None


def test_a_page_that_leaves_does_not_stop_the_visit(visit):
    v = visit
    for _ in range(3):
        with _connect(v.ws_url) as ws:
            receive_until(ws, "frame", timeout_s=60)
    with _connect(v.ws_url) as ws:
        receive_until(ws, "frame", n=2)
    assert v.thread.is_alive() and v.error is None


def test_a_slow_page_never_slows_the_visit(running_visit):
    """A page that never reads: frames are dropped for it, the visit runs at full speed."""
    with running_visit(visit_s=6.0, speed=0.0) as v, _connect(v.ws_url):
        v.thread.join(timeout=120)
        assert not v.thread.is_alive() and v.error is None
        assert v.result.summary["visit_s"] == 6.0


# ------------------------------------------------------------------------------ kiosk


def _jpeg(img: np.ndarray) -> bytes:
    from berenson.live.panels import encode_jpeg

    return encode_jpeg(img)


@pytest.fixture
def kiosk_server(tmp_path):
    from berenson.live.kiosk import Kiosk
    from berenson.live.server import ServerThread, kiosk_app

    kiosk = Kiosk(brain_dir=tmp_path / "brains")
    (tmp_path / "brains").mkdir()
    with ServerThread(kiosk_app(kiosk), port=0) as server:
        yield kiosk, server.url.replace("http://", "ws://") + "ws"


def _object() -> np.ndarray:
    from skimage import data

    return np.ascontiguousarray(np.asarray(data.camera())[::2, ::2][:240, :320])


def test_kiosk_learns_a_frame_and_refuses_bad_ones(kiosk_server):
    kiosk, url = kiosk_server
    with _connect(url) as ws:
        assert receive_until(ws, "hello")[0]["mode"] == "teaching"
        ws.send(json.dumps({"type": "teach", "label": "positive"}))
        assert "no camera frame" in receive_until(ws, "error")[0]["message"]
        ws.send(_jpeg(_object()))
        assert receive_until(ws, "answer")[0]["label"] is None
        ws.send(json.dumps({"type": "teach", "label": "positive"}))
        taught = receive_until(ws, "taught")[0]
        assert taught["neurons"] > 0
        for bad, problem in [
            (b"\xff" * (600 * 1024), "too large"),
            (b"\xff" * (4 << 20), "too large"),
            (b"not an image at all, really", "not a JPEG or PNG"),
            (b"x", "too small"),
            ('{"type": "mode", "mode": "dance"}', "teaching, use, imitation"),
            ('{"type": "save", "name": "../escape.npz"}', "plain file name"),
            ('{"type": "save", "name": "/tmp/abs.npz"}', "plain file name"),
            ('{"type": "load", "name": "missing.npz"}', "no such brain file"),
            ("[]", "JSON object"),
        ]:
            ws.send(bad)
            assert problem in receive_until(ws, "error")[0]["message"], bad[:40]
        ws.send(json.dumps({"type": "mode", "mode": "use"}))
        receive_until(ws, "mode")
        ws.send(_jpeg(_object()))
        assert receive_until(ws, "answer")[0]["label"] == "positive"
        ws.send(json.dumps({"type": "save", "name": "mine.npz"}))
        assert receive_until(ws, "saved")[0]["name"] == "mine.npz"
        assert (kiosk.brain_dir / "mine.npz").is_file()
        assert not list(kiosk.brain_dir.parent.glob("*.npz"))
        ws.send(json.dumps({"type": "load", "name": "mine.npz"}))
        assert receive_until(ws, "loaded")[0]["neurons"] == taught["neurons"]


def test_broadcast_keeps_only_the_latest_for_a_slow_page():
    """Latest message wins: a page stuck in a send does not hold the publisher up, and when
    it can read again it gets the newest message, never a backlog."""
    import asyncio
    import threading

    from berenson.live.server import Broadcast

    class StuckPage:
        def __init__(self) -> None:
            self.got: list[str] = []
            self.gate = asyncio.Event()

        async def send_text(self, m: str) -> None:
            await self.gate.wait()
            self.got.append(m)

    async def main() -> tuple[list[str], bool]:
        bc = Broadcast()
        bc.loop = asyncio.get_running_loop()
        page = StuckPage()
        task = asyncio.create_task(bc.feed(page))
        await asyncio.sleep(0.01)
        bc.publish("first")
        await asyncio.sleep(0.05)  # the page is now stuck sending "first"
        th = threading.Thread(target=lambda: [bc.publish(str(k)) for k in range(200)])
        th.start()
        await asyncio.to_thread(th.join, 10.0)
        finished_while_stuck = not th.is_alive()
        page.gate.set()
        await asyncio.sleep(0.1)
        task.cancel()
        return page.got, finished_while_stuck

    got, finished_while_stuck = asyncio.run(main())
    assert finished_while_stuck
    assert got == ["first", "199"]
