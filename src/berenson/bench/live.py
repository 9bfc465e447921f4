"""Benchmarks of the live pages (registered as "live"): frames per second delivered to the
dashboard's pages, the kiosk's round trip from a webcam frame to its answer, each with one
and with four pages connected, and the visit's real-time factor with the dashboard connected
against without it (same process, same seed). Pages are local websocket clients.
"""

from __future__ import annotations

import json
import statistics
import threading
import time

from berenson.bench import register


def _visit_params(visit_s: float):
    from berenson.experiments.visit.run import VisitParams

    return VisitParams(visit_s=visit_s, snapshots=0, neutral_views=4)


def _pages_fps(url: str, n_pages: int, window_s: float) -> tuple[float, float]:
    """(frames/s per page, mean) with ``n_pages`` pages reading the stream for ``window_s``."""
    from websockets.sync.client import connect

    counts = [0] * n_pages
    ready = threading.Barrier(n_pages + 1)

    def page(k: int) -> None:
        with connect(url, max_size=8 << 20) as ws:
            while json.loads(ws.recv(timeout=60))["type"] != "frame":
                pass
            ready.wait()
            t_end = time.monotonic() + window_s
            while (left := t_end - time.monotonic()) > 0:
                try:
                    if json.loads(ws.recv(timeout=left))["type"] == "frame":
                        counts[k] += 1
                except TimeoutError:
                    break

    threads = [threading.Thread(target=page, args=(k,)) for k in range(n_pages)]
    for t in threads:
        t.start()
    ready.wait()
    for t in threads:
        t.join()
    per = [c / window_s for c in counts]
    return min(per), statistics.fmean(per)


def _dashboard(visit_s: float, window_s: float) -> dict[str, float]:
    from berenson.experiments.visit.run import run_visit
    from berenson.live.dashboard import VisitAborted
    from berenson.live.session import VisitSession

    out: dict[str, float] = {}
    with VisitSession(live=True, video=False, port=0, speed=1.0, say=lambda s: None) as s:
        url = s.server.url.replace("http://", "ws://") + "ws"

        def run() -> None:
            try:
                run_visit(_visit_params(visit_s), rng=0, observer=s.observer)
            except VisitAborted:
                pass

        th = threading.Thread(target=run, daemon=True)
        th.start()
        for n in (1, 4):
            lo, mean = _pages_fps(url, n, window_s)
            out[f"dashboard_frames_per_s_{n}_page{'s' if n > 1 else ''}"] = mean
            if n > 1:
                out["dashboard_frames_per_s_4_pages_slowest"] = lo
        s.live.abort()
        th.join(timeout=60)
    return out


def _realtime(visit_s: float, pairs: int) -> dict[str, float]:
    """Real-time factor (wall, visiting phase) of the same visit unpaced, alone and with one
    page reading the dashboard, alternated ``pairs`` times (the machine is shared: medians)."""
    from websockets.sync.client import connect

    from berenson.experiments.visit.run import run_visit
    from berenson.live.session import VisitSession

    alone, watched, got = [], [], [0]
    for _ in range(pairs):
        alone.append(run_visit(_visit_params(visit_s), rng=0).summary["realtime_factor"])
        with VisitSession(live=True, video=False, port=0, speed=0.0, say=lambda s: None) as s:
            url = s.server.url.replace("http://", "ws://") + "ws"
            stop = threading.Event()

            def page(url: str = url, stop: threading.Event = stop) -> None:
                with connect(url, max_size=8 << 20) as ws:
                    while not stop.is_set():
                        try:
                            ws.recv(timeout=0.2)
                            got[0] += 1
                        except TimeoutError:
                            continue

            th = threading.Thread(target=page)
            th.start()
            try:
                watched.append(
                    run_visit(_visit_params(visit_s), rng=0, observer=s.observer).summary[
                        "realtime_factor"
                    ]
                )
            finally:
                stop.set()
                th.join()
    ratios = [w / a for w, a in zip(watched, alone, strict=True)]
    return {
        "visit_realtime_factor_alone": statistics.median(alone),
        "visit_realtime_factor_dashboard": statistics.median(watched),
        "visit_realtime_factor_ratio": statistics.median(ratios),
        "visit_realtime_factor_pairs": pairs,
        "dashboard_messages_received": got[0],
    }


_TAUGHT = ("camera", "astronaut", "coffee", "chelsea", "rocket", "coins", "moon", "page")


def _gray(img):
    import cv2
    import numpy as np

    img = np.asarray(img)
    img = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY) if img.ndim == 3 else img
    return cv2.resize(img, (320, 240), interpolation=cv2.INTER_AREA)


def _kiosk(n_pages: int, frames: int) -> dict[str, float]:
    import tempfile

    import numpy as np
    from skimage import data
    from websockets.sync.client import connect

    from berenson.live.kiosk import Kiosk
    from berenson.live.panels import encode_jpeg
    from berenson.live.server import ServerThread, kiosk_app

    jpeg = encode_jpeg(_gray(data.camera()))
    with tempfile.TemporaryDirectory() as tmp:
        kiosk = Kiosk(brain_dir=tmp)
        for k, name in enumerate(_TAUGHT):  # a kiosk after a few minutes of teaching
            kiosk.learn(_gray(getattr(data, name)()), ("positive", "negative")[k % 2])
        rtts: list[list[float]] = [[] for _ in range(n_pages)]
        with ServerThread(kiosk_app(kiosk), port=0) as server:
            url = server.url.replace("http://", "ws://") + "ws"
            ready = threading.Barrier(n_pages + 1)

            def page(k: int) -> None:
                with connect(url, max_size=8 << 20) as ws:
                    json.loads(ws.recv(timeout=30))  # hello
                    ws.send(json.dumps({"type": "mode", "mode": "use"}))
                    json.loads(ws.recv(timeout=30))
                    ready.wait()
                    for _ in range(frames):
                        t0 = time.perf_counter()
                        ws.send(jpeg)
                        while json.loads(ws.recv(timeout=30))["type"] != "answer":
                            pass
                        rtts[k].append(time.perf_counter() - t0)

            threads = [threading.Thread(target=page, args=(k,)) for k in range(n_pages)]
            for t in threads:
                t.start()
            ready.wait()
            t0 = time.perf_counter()
            for t in threads:
                t.join()
            wall = time.perf_counter() - t0
    flat = [r for rs in rtts for r in rs]
    sfx = f"{n_pages}_page{'s' if n_pages > 1 else ''}"
    return {
        f"kiosk_round_trip_ms_median_{sfx}": 1000 * statistics.median(flat),
        f"kiosk_round_trip_ms_p90_{sfx}": 1000 * float(np.percentile(flat, 90)),
        f"kiosk_answers_per_s_{sfx}": len(flat) / wall,
        "kiosk_brain_neurons": kiosk.brain.n_neurons,
    }


@register("live")
def bench_live(quick: bool) -> dict[str, float | int | str]:
    """Live pages: dashboard frames/s per page (1 and 4 pages, the visit paced to real time),
    kiosk round trip frame -> answer (median and 90th percentile, 1 and 4 pages), and the
    visit's real-time factor unpaced with a page connected over without (ratio: 1 = no cost)."""
    from berenson.live import require_live

    require_live("berenson bench --only live")
    out: dict[str, float | int | str] = {}
    out.update(_dashboard(visit_s=600.0, window_s=1.5 if quick else 5.0))
    out.update(_kiosk(1, 5 if quick else 40))
    out.update(_kiosk(4, 3 if quick else 20))
    out.update(_realtime(visit_s=4.0 if quick else 20.0, pairs=1 if quick else 3))
    return out
