"""SSC-32 protocol over a pseudo-terminal; missing or unplugged port -> simulated head."""

from __future__ import annotations

import os
import select

import pytest

from berenson.body.ssc32 import SSC32, HeadOutput, format_move
from berenson.errors import BerensonError


def test_format_move_protocol() -> None:
    assert format_move({0: 1500, 3: 1650}, time_ms=600) == b"#0P1500#3P1650T600\r"
    assert format_move({5: 1200}) == b"#5P1200\r"


def test_out_of_range_is_clamped_never_sent() -> None:
    data = format_move({0: 100, 1: 9000, 2: float("1500.6")}, min_us=900, max_us=2100)
    assert data == b"#0P900#1P2100#2P1501\r"
    with pytest.raises(ValueError, match="channel"):
        format_move({32: 1500})
    with pytest.raises(ValueError, match="at least one"):
        format_move({})


def _read_all(fd: int, timeout_s: float = 1.0) -> bytes:
    out = b""
    while True:
        r, _, _ = select.select([fd], [], [], timeout_s)
        if not r:
            return out
        chunk = os.read(fd, 4096)
        out += chunk
        if out.endswith(b"\r"):
            return out


@pytest.fixture
def pty_pair():
    master, slave = os.openpty()
    name = os.ttyname(slave)
    yield master, slave, name
    for fd in (master, slave):
        try:
            os.close(fd)
        except OSError:
            pass


def test_driver_speaks_to_a_pseudo_terminal(pty_pair) -> None:
    master, _, name = pty_pair
    dev = SSC32(name, min_us=900, max_us=2100)
    sent = dev.move({0: 1500, 1: 3000}, time_ms=500)
    assert sent == b"#0P1500#1P2100T500\r"
    assert _read_all(master) == sent
    dev.close()
    dev.close()  # twice is fine


def test_version_query(pty_pair) -> None:
    master, _, name = pty_pair
    dev = SSC32(name)
    os.write(master, b"SSC32-V2.50USB\r")
    assert dev.version() == "SSC32-V2.50USB"
    assert _read_all(master) == b"VER\r"
    dev.close()


def test_missing_port_gives_clear_message_and_simulated_head(tmp_path) -> None:
    with pytest.raises(BerensonError, match="cannot open the SSC-32"):
        SSC32(str(tmp_path / "ttyNOPE"))
    msgs: list[str] = []
    out = HeadOutput(str(tmp_path / "ttyNOPE"), warn=msgs.append)
    assert out.simulated and len(msgs) == 1 and "simulated head" in msgs[0] and "ttyNOPE" in msgs[0]
    out.move(0.0, {0: 5000}, time_ms=100)
    assert out.log[-1][1] == {0: 2100}  # recorded, clamped


class _Unplugged:
    """Stands in for a port that dies after the first move."""

    def __init__(self, port: str, **kw) -> None:
        self.n = 0

    def move(self, positions, *, time_ms=None) -> bytes:
        self.n += 1
        if self.n > 1:
            raise BerensonError(
                "SSC-32 stopped answering (Input/output error)", path="/dev/ttyUSB0"
            )
        return format_move(positions, time_ms=time_ms)

    def close(self) -> None:
        pass


def test_unplugged_mid_run_falls_back_once() -> None:
    msgs: list[str] = []
    out = HeadOutput("/dev/ttyUSB0", warn=msgs.append, opener=_Unplugged)
    assert not out.simulated
    out.move(0.0, {0: 1500})
    assert not out.simulated
    out.move(0.1, {0: 1600})
    out.move(0.2, {0: 1700})
    assert out.simulated and len(msgs) == 1 and "stopped answering" in msgs[0]
    assert [e[1][0] for e in out.log] == [1500, 1600, 1700]  # the visit goes on


def test_unplugged_real_pty(pty_pair) -> None:
    master, slave, name = pty_pair
    msgs: list[str] = []
    out = HeadOutput(name, warn=msgs.append)
    out.move(0.0, {0: 1500})
    _read_all(master, 0.2)
    out.device._serial.close()  # the cable is pulled: the port handle is gone
    out.move(0.1, {0: 1600})
    assert out.simulated and len(msgs) == 1
