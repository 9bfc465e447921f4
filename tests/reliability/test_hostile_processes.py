"""Hostile cases that need a process of their own: files that would exhaust memory (run in
a child limited to 1 GB), kill -9 during a write, a closed pipe, population resume folders,
Dask schedulers, serial ports, and the library inside someone else's program."""

from __future__ import annotations

import io
import json
import signal
import subprocess
import sys
import textwrap
import threading
import time
import zipfile
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from _hostile import (
    assert_refused,
    png_header,
    refused_without_changes,
    run,
    run_limited,
    snapshot,
)
from berenson.brain import Brain
from berenson.cli import main


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> dict[str, Path]:
    d = IM.write_toy_set(tmp_path_factory.mktemp("toy"))
    brain = d["learn"].parent / "brain.npz"
    assert main(["learn", str(d["learn"]), "-o", str(brain), "--quiet"]) == 0
    return {**d, "brain": brain}


# -- memory: each would take gigabytes if read naively; the child has 1 GB ---------------------
def _bomb(d: Path) -> list[str]:
    lines = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]")
    (d / "bomb.yaml").write_text("\n".join(lines) + "\n")
    return ["world", "--museum", str(d / "bomb.yaml"), "--out", str(d / "out")]


def _huge_museum(d: Path) -> list[str]:
    (d / "big.yaml").write_text(
        "name: big\nsize_m: [2000, 2000]\nwalls:\n  - [0, 0, 2000, 0]\n  - [2000, 0, 2000, 2000]\n"
        "  - [2000, 2000, 0, 2000]\n  - [0, 2000, 0, 0]\nstart: {x_m: 10, y_m: 10}\n"
    )
    return ["world", "--museum", str(d / "big.yaml"), "--out", str(d / "out")]


def _huge_png(d: Path, toy: dict[str, Path]) -> list[str]:
    (d / "huge.png").write_bytes(png_header(32768, 32768))
    (d / "learn.csv").write_text(f"image,label,x,y\n{d / 'huge.png'},positive,,\n")
    return ["learn", str(d / "learn.csv"), "-o", str(d / "b.npz"), "--quiet"]


def _huge_array(d: Path, toy: dict[str, Path]) -> list[str]:
    with np.load(toy["brain"]) as z:
        arrays = {k: z[k] for k in z.files}
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    src = zipfile.ZipFile(io.BytesIO(buf.getvalue()))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as zf:
        for info in src.infolist():
            if info.filename == "saw_weights.npy":
                header = io.BytesIO()
                np.lib.format.write_array_header_1_0(
                    header, {"descr": "<f8", "fortran_order": False, "shape": (60000, 60000)}
                )
                zf.writestr(info.filename, header.getvalue())  # 29 GB claimed, no data
            else:
                zf.writestr(info, src.read(info))
    (d / "huge.npz").write_bytes(out.getvalue())
    return ["test", str(d / "huge.npz"), str(toy["test"]), "--quiet"]


def _zero_csv(d: Path, toy: dict[str, Path]) -> list[str]:
    (d / "zero.csv").symlink_to("/dev/zero")
    return ["learn", str(d / "zero.csv"), "-o", str(d / "b.npz"), "--quiet"]


MEMORY_CASES = {
    "yaml alias bomb": (lambda d, t: _bomb(d), "bomb.yaml", "aliases"),
    "museum of 2 km": (lambda d, t: _huge_museum(d), "big.yaml", "at most 200 m"),
    "png of 32768x32768": (_huge_png, "huge.png", "larger than the limit"),
    "brain array of 29 GB": (_huge_array, "huge.npz", "larger than"),
    "/dev/zero as a CSV": (_zero_csv, "zero.csv", "not a regular file"),
}


@pytest.mark.parametrize("case", sorted(MEMORY_CASES))
def test_memory_bound_cases_fail_fast_under_1_gb(toy, tmp_path, case):
    make, name, words = MEMORY_CASES[case]
    argv = make(tmp_path, toy)
    before = snapshot(tmp_path)
    t0 = time.perf_counter()
    r = run_limited(argv, tmp_path)
    assert time.perf_counter() - t0 < 60
    assert "MemoryError" not in r.stderr
    assert_refused(r.returncode, r.stderr, name, words)
    assert snapshot(tmp_path) == before


# -- kill -9 -------------------------------------------------------------------------------
def _spawn(argv: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "berenson", *argv], cwd=cwd,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip


def _temp_files(folder: Path) -> list[Path]:
    return [p for p in folder.rglob(".*.tmp")]


def test_kill_9_during_learn_keeps_the_previous_brain(toy, tmp_path):
    out = tmp_path / "brain.npz"
    out.write_bytes(toy["brain"].read_bytes())
    for delay in (0.5, 1.0, 1.5, 2.0, 2.5):
        proc = _spawn(["learn", str(toy["learn"]), "-o", str(out), "--seed", "3", "--quiet"],
                      tmp_path)  # fmt: skip
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        Brain.load(out)  # the previous brain, or the finished new one: never a broken file
    # A temporary file of a killed writer (its process is gone) is removed by the next run.
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip
    (tmp_path / f".brain.npz.{dead}.x1y2z3.tmp").write_bytes(b"half a brain")
    assert main(["learn", str(toy["learn"]), "-o", str(out), "--quiet"]) == 0
    Brain.load(out)
    assert _temp_files(tmp_path) == []


def test_kill_9_during_demo_keeps_the_previous_report(tmp_path):
    out = tmp_path / "demo"
    argv = ["demo", "--minutes", "0.1", "--vision-hz", "3", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    for delay in (2.0, 4.0):
        proc = _spawn([*argv, "--force", "--seed", "1"], tmp_path)
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        assert json.loads((out / "summary.json").read_text())["visit_s"] == 6.0
        assert (out / "index.html").read_text().strip().endswith("</html>")
    assert main([*argv, "--force"]) == 0
    assert _temp_files(out) == []


def test_kill_9_during_population_resumes_cleanly(tmp_path, capsys):
    out = tmp_path / "pop"
    argv = ["population", "--robots", "8", "--no-checks", "--points", "5", "--quiet",
            "--out", str(out)]  # fmt: skip
    for delay in (2.0, 3.0):
        proc = _spawn(argv, tmp_path)
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        for f in (out / "robots").glob("*.json") if (out / "robots").is_dir() else ():
            json.loads(f.read_text())  # every finished robot's file is whole
    rc, text, err = run(argv, capsys)
    assert rc == 0, err
    assert "recomputed" not in err  # nothing half-written was found
    assert _temp_files(out) == []
    assert len(list((out / "robots").glob("robot_*.json"))) == 8


# -- pipes and python -m -----------------------------------------------------------------
def test_closed_stdout_stops_printing_not_the_work(tmp_path):
    with subprocess.Popen([sys.executable, "-m", "berenson", "survey", "--out", str(tmp_path)],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE) as proc:  # fmt: skip
        proc.stdout.close()  # like `berenson survey | head -0`
        err = proc.stderr.read().decode()
        assert proc.wait(timeout=60) == 0, err
    assert "Traceback" not in err and "BrokenPipe" not in err
    assert (tmp_path / "table4.csv").exists()


def test_python_dash_m_berenson():
    r = subprocess.run([sys.executable, "-m", "berenson", "--version"], capture_output=True,
                       text=True, check=False)  # fmt: skip
    assert r.returncode == 0 and r.stdout.startswith("berenson ")


# -- population run folders ----------------------------------------------------------------
POP = ["population", "--robots", "2", "--no-checks", "--points", "5", "--quiet"]


def _robot(out: Path) -> Path:
    return out / "robots" / "robot_000000.json"


def _tamper(case: str, path: Path) -> None:
    rec = json.loads(path.read_text())
    if case == "not utf-8":
        path.write_bytes(b"\xff\xfe{not json")
        return
    if case == "edited iterations":
        rec["iterations_t2"][0] += 5
    elif case == "nan value":
        rec["seconds"] = float("nan")
    elif case == "not an object":
        rec = [1, 2, 3]
    elif case == "another robot":
        rec["robot"] = 1
    path.write_text(json.dumps(rec))


@pytest.mark.parametrize(
    "case", ["not utf-8", "edited iterations", "nan value", "not an object", "another robot"]
)
def test_bad_resume_file_is_recomputed(tmp_path, capsys, case):
    out = tmp_path / "pop"
    assert run([*POP, "--out", str(out)], capsys)[0] == 0
    original = json.loads(_robot(out).read_text())
    _tamper(case, _robot(out))
    rc, text, err = run([*POP, "--out", str(out)], capsys)
    assert rc == 0, err
    assert "1 resumed" in text and "robot_000000.json" in err and "recomputed" in err
    again = json.loads(_robot(out).read_text())
    assert again["iterations_t2"] == original["iterations_t2"]
    assert again["digest"] != original["digest"] or again == original


@pytest.mark.parametrize(("case", "words"), [("not utf-8", "unreadable manifest"),
                                              ("a list", "not a JSON object")])  # fmt: skip
def test_bad_manifest_is_refused(tmp_path, capsys, case, words):
    out = tmp_path / "pop"
    assert run([*POP, "--out", str(out)], capsys)[0] == 0
    m = out / "manifest.json"
    m.write_bytes(b"\xff\xfe" if case == "not utf-8" else b"[1, 2]")
    refused_without_changes([*POP, "--out", str(out)], capsys, tmp_path, m, words)


def test_resume_folder_of_another_run_is_refused(tmp_path, capsys):
    out = tmp_path / "pop"
    assert run([*POP, "--out", str(out)], capsys)[0] == 0
    refused_without_changes([*POP, "--out", str(out), "--seed", "5"], capsys, tmp_path, out,
                            "different run")  # fmt: skip


# -- Dask schedulers (local ports only) -----------------------------------------------------
def _closed_port() -> int:
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class _Quiet(BaseHTTPRequestHandler):
    def do_GET(self) -> None:  # noqa: N802 - the http.server API
        self.send_response(200)
        self.end_headers()
        self.wfile.write(b"hello")

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def http_port():
    server = HTTPServer(("127.0.0.1", 0), _Quiet)
    t = threading.Thread(target=server.serve_forever, daemon=True)
    t.start()
    yield server.server_address[1]
    server.shutdown()
    server.server_close()


def test_scheduler_on_a_closed_port(tmp_path, capsys):
    addr = f"tcp://127.0.0.1:{_closed_port()}"
    refused_without_changes([*POP, "--scheduler", addr], capsys, tmp_path, addr,
                            "cannot reach the Dask scheduler")  # fmt: skip


def test_scheduler_on_an_http_port(tmp_path, capsys, http_port):
    addr = f"tcp://127.0.0.1:{http_port}"
    t0 = time.perf_counter()
    refused_without_changes([*POP, "--scheduler", addr], capsys, tmp_path, addr,
                            "not a Dask scheduler")  # fmt: skip
    assert time.perf_counter() - t0 < 30


def test_scheduler_address_without_a_port(tmp_path, capsys):
    refused_without_changes([*POP, "--scheduler", "tcp://127.0.0.1"], capsys, tmp_path,
                            "tcp://HOST:PORT")  # fmt: skip


# -- serial ports --------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["missing", "regular file", "unknown scheme"])
def test_bad_head_port_is_an_error(tmp_path, capsys, case):
    port = {
        "missing": str(tmp_path / "ttyUSB9"),
        "regular file": str(tmp_path / "notes.txt"),
        "unknown scheme": "nosuch://127.0.0.1:1",
    }[case]
    if case == "regular file":
        Path(port).write_text("not a serial port\n")
    argv = ["demo", "--minutes", "0.05", "--quiet", "--head-port", port, "--out",
            str(tmp_path / "out")]  # fmt: skip
    refused_without_changes(argv, capsys, tmp_path, port, "SSC-32")
    assert not (tmp_path / "out").exists()


def test_ssc32_opens_a_loop_url():
    from berenson.body.ssc32 import SSC32

    dev = SSC32("loop://")
    assert dev.move({0: 1500}, time_ms=100) == b"#0P1500T100\r"
    assert dev._serial.read(64) == b"#0P1500T100\r"  # loop:// echoes what was written
    dev.close()


# -- the library inside someone else's program ---------------------------------------------
NOTEBOOK = textwrap.dedent(
    """
    import contextlib, io, logging, sys
    import matplotlib
    matplotlib.use("svg")  # the caller's choice (a notebook's inline backend, say)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        import berenson, berenson.cli, berenson.io, berenson.plotting
        import berenson.experiments.survey as sv
        import berenson.experiments.recognition_plots, berenson.experiments.visit.report
        import berenson.experiments.population.report
        from matplotlib.figure import Figure
        res = sv.analyse_survey(sv.read_answers(sv.EXAMPLE))
        fig = sv.plot_table4(res)
        mine = Figure()
        ax = mine.subplots()
        assert sv.plot_table4(res, ax=ax) is mine and ax.has_data()
        sv.table4_figure(res, sys.argv[1])
        import numpy as np
        from berenson.social.evaluate import plot_confusion
        from berenson.experiments.population.report import plot_mad
        assert plot_confusion(np.eye(4), ax=mine.subplots()) is mine
        assert isinstance(plot_mad({p: np.eye(3) for p in ("P", "P1", "P2")}, 5), Figure)
    assert "matplotlib.pyplot" not in sys.modules
    assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
    assert out.getvalue() == "" and err.getvalue() == "", (out.getvalue(), err.getvalue())
    assert logging.getLogger().handlers == []
    assert isinstance(fig, Figure)
    print("ok")
    """
)


def test_library_keeps_the_callers_backend_and_is_silent(tmp_path):
    r = subprocess.run([sys.executable, "-c", NOTEBOOK, str(tmp_path / "t.png")],
                       capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0 and r.stdout == "ok\n" and r.stderr == "", r.stderr
    assert (tmp_path / "t.png").read_bytes()[:4] == b"\x89PNG"


def test_no_backend_switch_anywhere_in_the_package():
    src = Path(__file__).resolve().parents[2] / "src" / "berenson"
    offenders = [p.name for p in src.rglob("*.py") if "matplotlib.use(" in p.read_text()]
    offenders += [p.name for p in src.rglob("*.py") if "import matplotlib.pyplot" in p.read_text()]
    assert offenders == []
