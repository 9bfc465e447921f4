"""The pages in a real browser (Debian's Chromium driven by Playwright): frames arrive, the
panels update, the buttons act on the server; the kiosk learns from a fake webcam.

Screenshots of each page go to out/screenshots (BERENSON_SCREENSHOTS to change it).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from _live import needs_web

pytestmark = needs_web


def wait_for(cond, timeout_s: float = 30.0, what: str = "condition") -> None:
    t_end = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > t_end:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def test_dashboard_shows_the_visit_and_its_controls_act(chromium, running_visit, screenshots):
    with running_visit(visit_s=600.0, speed=1.0) as v:
        page = chromium().new_page(viewport={"width": 1280, "height": 860})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(v.url)
        page.wait_for_function(
            "window.berenson.frames >= 5 && window.berenson.map !== null", timeout=60_000
        )
        assert page.get_attribute("#camera", "src").startswith("data:image/jpeg;base64,")
        assert page.get_attribute("#face", "src").startswith("data:image/jpeg;base64,")
        t0 = float(page.inner_text("#t"))
        page.wait_for_function(
            f"Number(document.getElementById('t').textContent) > {t0}", timeout=20_000
        )
        assert float(page.inner_text("#fps")) > 0
        assert page.inner_text("#label") != "-" and page.inner_text("#ambiguity") != "-"
        # the map canvas got the museum and the robot drawn on it (not blank)
        ink = page.evaluate(
            "(() => { const c = document.getElementById('map'); const d = c.getContext('2d')"
            ".getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4)"
            " if (d[i] < 100) n++; return n; })()"
        )
        assert ink > 100
        # a few seconds of heading history for the screenshot
        page.wait_for_function(
            "Number(document.getElementById('t').textContent) >= 4", timeout=30_000
        )
        page.screenshot(path=str(screenshots / "dashboard.png"))

        page.click("#pause")
        wait_for(lambda: v.live.paused, what="pause")
        page.wait_for_function("document.getElementById('pause').textContent === 'resume'")
        time.sleep(0.3)
        t_paused = v.live.t_s
        page.click("#step")
        wait_for(lambda: v.live.t_s > t_paused and v.live._steps == 0, what="one step")
        assert v.live.t_s - t_paused < 0.5
        page.click("#teach-negative")
        page.click("#pause")  # resume
        wait_for(lambda: not v.live.paused, what="resume")
        wait_for(lambda: [lab for _, lab in v.live.taught] == ["negative"], what="teaching")
        page.select_option("#speed", "2")
        wait_for(lambda: v.live.speed == 2.0, what="speed")
        page.keyboard.down("ArrowLeft")
        wait_for(lambda: v.live.joystick() is not None, what="joystick")
        assert abs(math.degrees(v.live.joystick().heading_rad)) == pytest.approx(180.0)
        page.keyboard.up("ArrowLeft")
        wait_for(lambda: v.live.joystick() is None, what="joystick released")
        assert errors == []
        assert v.error is None


def _fake_webcam(path, image: np.ndarray, frames: int = 10) -> None:
    """A Y4M video (what Chromium's fake camera reads) of ``image`` (RGB, 320x240)."""
    import cv2

    yuv = cv2.cvtColor(np.ascontiguousarray(image[..., ::-1]), cv2.COLOR_BGR2YUV_I420)
    h, w = image.shape[:2]
    with open(path, "wb") as fh:
        fh.write(f"YUV4MPEG2 W{w} H{h} F10:1 Ip A1:1 C420jpeg\n".encode())
        for _ in range(frames):
            fh.write(b"FRAME\n" + yuv.tobytes())


def _object() -> np.ndarray:
    import cv2
    from skimage import data

    return cv2.resize(np.asarray(data.chelsea()), (320, 240), interpolation=cv2.INTER_AREA)


def test_kiosk_learns_an_object_from_the_webcam(chromium, tmp_path, screenshots):
    import cv2

    from berenson.live.kiosk import Kiosk
    from berenson.live.server import ServerThread, kiosk_app

    obj = _object()
    y4m = tmp_path / "webcam.y4m"
    _fake_webcam(y4m, obj)
    kiosk = Kiosk(brain_dir=tmp_path / "brains")
    (tmp_path / "brains").mkdir()
    gray = cv2.cvtColor(obj, cv2.COLOR_RGB2GRAY)
    assert kiosk.answer(gray).label is None  # a new brain knows nothing
    browser = chromium(
        "--use-fake-device-for-media-stream",
        "--use-fake-ui-for-media-stream",
        f"--use-file-for-fake-video-capture={y4m}",
    )
    with ServerThread(kiosk_app(kiosk), port=0) as server:
        page = browser.new_page(viewport={"width": 1000, "height": 600})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(server.url)
        page.wait_for_function("window.berenson.answers >= 3", timeout=60_000)
        assert page.inner_text("#status") == "connected, camera on"
        for _ in range(3):
            page.click("#teach-positive")
        page.wait_for_function("window.berenson.taught >= 3", timeout=30_000)
        assert kiosk.taught == ["positive"] * 3 and kiosk.brain.n_neurons > 0
        assert kiosk.answer(gray).label == "positive"  # the brain learned the object
        page.screenshot(path=str(screenshots / "kiosk_teaching.png"))

        page.click("#mode-use")
        page.wait_for_function(
            "document.getElementById('label').textContent === 'positive'", timeout=30_000
        )
        page.wait_for_function(
            "window.berenson.last.arrow_deg !== null && window.berenson.last.expression === 'joy'",
            timeout=30_000,
        )
        assert float(page.inner_text("#rtt")) > 0
        page.screenshot(path=str(screenshots / "kiosk_use.png"))

        page.fill("#brainname", "taught.npz")
        page.click("#save")
        page.wait_for_function(
            "window.berenson.lastFile && window.berenson.lastFile.type === 'saved'"
        )
        assert (tmp_path / "brains" / "taught.npz").is_file()

        page.click("#mode-imitation")
        page.wait_for_function(
            "document.getElementById('imitate').textContent.startsWith('make this face')",
            timeout=30_000,
        )
        page.screenshot(path=str(screenshots / "kiosk_imitation.png"))
        assert errors == []
