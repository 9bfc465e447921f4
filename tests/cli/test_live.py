"""``berenson demo --live``, ``berenson kiosk`` and the video of ``berenson demo`` end to end."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time

import pytest

from _cli import one_line_error
from _live import needs_web, receive_until
from berenson.cli import main


def test_demo_report_has_a_video(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--minutes", "0.1", "--vision-hz", "5", "--quiet", "--out", str(out)]) == 0
    videos = list(out.glob("visit.*"))
    assert (
        len(videos) == 1
        and videos[0].suffix in (".mp4", ".gif")
        and videos[0].stat().st_size > 1000
    )
    assert json.loads((out / "summary.json").read_text())["video"] == videos[0].name
    assert videos[0].name in (out / "index.html").read_text()


def test_demo_no_video(tmp_path, capsys):
    out = tmp_path / "demo"
    assert (
        main(
            [
                "demo",
                "--minutes",
                "0.05",
                "--vision-hz",
                "5",
                "--quiet",
                "--no-video",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert not list(out.glob("visit.*"))
    assert "<video" not in (out / "index.html").read_text()


def test_gif_when_no_mp4_encoder(tmp_path, monkeypatch):
    from berenson.live import recording

    monkeypatch.setattr(recording, "write_mp4", lambda *a, **k: None)
    rec = recording.VisitRecorder()
    from berenson.experiments.visit.run import VisitParams, run_visit

    run_visit(VisitParams(visit_s=3.0, snapshots=0, neutral_views=1), rng=1, observer=rec)
    path = rec.write(tmp_path)
    assert path.suffix == ".gif" and path.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    from PIL import Image

    with Image.open(path) as im:
        assert im.n_frames == len(rec.frames) == 3


def test_live_with_repeat_is_an_error(tmp_path, capsys):
    assert main(["demo", "--live", "--repeat", "2", "--out", str(tmp_path)]) == 2
    assert "--live" in one_line_error(capsys)


@pytest.mark.parametrize("cmd", [["demo", "--live"], ["kiosk"]])
def test_bad_port_is_an_error(tmp_path, capsys, cmd):
    assert (
        main([*cmd, "--port", "70000", "--out" if cmd[0] == "demo" else "--dir", str(tmp_path)])
        == 2
    )
    assert "--port" in one_line_error(capsys)


@pytest.mark.parametrize("cmd", [["demo", "--live"], ["kiosk"]])
def test_without_the_live_extra_a_one_line_hint(tmp_path, capsys, monkeypatch, cmd):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda n, *a: None if n == "uvicorn" else real(n, *a)
    )
    assert main([*cmd, "--out" if cmd[0] == "demo" else "--dir", str(tmp_path)]) == 2
    assert "berenson[live]" in one_line_error(capsys)


def _start(args: list[str]) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "berenson.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    t_end = time.monotonic() + 60
    while time.monotonic() < t_end:
        line = proc.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
        if m:
            return proc, m.group(1)
        if proc.poll() is not None:
            break
    proc.kill()
    raise AssertionError(f"no URL printed: {proc.stderr.read()}")


@needs_web
def test_demo_live_serves_the_visit_and_ends(tmp_path):
    from websockets.sync.client import connect

    out = tmp_path / "demo"
    proc, url = _start(
        [
            "demo",
            "--live",
            "--port",
            "0",
            "--minutes",
            "0.05",
            "--quiet",
            "--no-video",
            "--out",
            str(out),
        ]
    )
    try:
        with connect(url.replace("http", "ws") + "ws", max_size=8 << 20) as ws:
            assert receive_until(ws, "frame", timeout_s=60)
            end = receive_until(ws, "end", timeout_s=60)[0]
            assert end["report"].endswith("index.html")
        assert proc.wait(timeout=60) == 0
        assert (out / "index.html").is_file()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


@needs_web
def test_kiosk_serves_and_stops(tmp_path):
    from websockets.sync.client import connect

    proc, url = _start(["kiosk", "--port", "0", "--seconds", "4", "--dir", str(tmp_path / "b")])
    try:
        with connect(url.replace("http", "ws") + "ws") as ws:
            hello = receive_until(ws, "hello")[0]
            assert hello["mode"] == "teaching" and hello["source"] == "page"
        assert proc.wait(timeout=30) == 0
        assert "kiosk stopped" in proc.stdout.read()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


@needs_web
def test_kiosk_server_camera_from_a_folder(tmp_path):
    """``--camera DIR``: the server's frames go through the brain to every page."""
    from skimage import data
    from websockets.sync.client import connect

    from berenson.io import write_image

    frames = tmp_path / "frames"
    write_image(frames / "a.png", data.camera()[::2, ::2])
    proc, url = _start(
        [
            "kiosk",
            "--port",
            "0",
            "--seconds",
            "20",
            "--camera",
            str(frames),
            "--dir",
            str(tmp_path / "b"),
        ]
    )
    try:
        with connect(url.replace("http", "ws") + "ws", max_size=8 << 20) as ws:
            assert receive_until(ws, "hello")[0]["source"] == "server"
            ans = receive_until(ws, "answer", timeout_s=30)[0]
            assert ans["source"] == "server" and ans["image"]
    finally:
        proc.kill()
        proc.communicate()


def test_kiosk_missing_camera_is_an_error(tmp_path, capsys):
    assert main(["kiosk", "--camera", str(tmp_path / "none.mp4"), "--dir", str(tmp_path)]) == 2
    assert "none.mp4" in one_line_error(capsys)


@needs_web
def test_port_in_use_is_a_one_line_error(tmp_path, capsys):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert main(["kiosk", "--port", str(port), "--dir", str(tmp_path), "--seconds", "1"]) == 2
        err = one_line_error(capsys)
        assert f"127.0.0.1:{port}" in err and "in use" in err
