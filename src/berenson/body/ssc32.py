"""Driver for the Lynxmotion SSC-32 serial servo controller, and the head's servo outputs.

Protocol (SSC-32 manual): a grouped move is ``#<ch>P<pulse us>`` for each servo, then an
optional ``T<ms>`` (time for the whole group to arrive together), ended by a carriage return,
e.g. ``#0P1500#1P1650T600\\r``. Pulses are clamped to the limits before anything is written:
an out-of-range command is never sent. ``VER\\r`` asks the firmware version.

:class:`HeadOutput` sends the head's poses to an SSC-32 when one is given and reachable; a
missing or unplugged port gives one clear message and the visit goes on with the simulated
head (the servo positions are still recorded and drawn).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping

from berenson.errors import BerensonError

SSC32_MIN_US = 500
SSC32_MAX_US = 2500
DEFAULT_BAUD = 115200


def format_move(
    positions_us: Mapping[int, float],
    *,
    time_ms: int | None = None,
    min_us: int = SSC32_MIN_US,
    max_us: int = SSC32_MAX_US,
) -> bytes:
    """The bytes of one grouped move, pulses clamped to [min_us, max_us].

    Raises
    ------
    ValueError
        If a channel is not 0..31, the group is empty, or ``time_ms`` is negative.
    """
    if not positions_us:
        raise ValueError("a move needs at least one servo")
    if not SSC32_MIN_US <= min_us < max_us <= SSC32_MAX_US:
        raise ValueError("min_us/max_us must satisfy 500 <= min_us < max_us <= 2500")
    parts = []
    for ch, us in sorted(positions_us.items()):
        if not isinstance(ch, int) or not 0 <= ch <= 31:
            raise ValueError(f"SSC-32 channel must be 0..31, got {ch!r}")
        if us != us:  # NaN
            raise ValueError(f"pulse for channel {ch} is NaN")
        parts.append(f"#{ch}P{int(round(min(max(float(us), min_us), max_us)))}")
    if time_ms is not None:
        if time_ms < 0:
            raise ValueError("time_ms must be >= 0")
        parts.append(f"T{int(time_ms)}")
    return ("".join(parts) + "\r").encode("ascii")


class SSC32:
    """An SSC-32 on a serial port (pyserial). Errors become :class:`BerensonError`.

    ``port`` is a device (``/dev/ttyUSB0``) or any pyserial URL (``loop://``,
    ``socket://127.0.0.1:PORT``, ``rfc2217://...``), opened with ``serial.serial_for_url``.
    """

    def __init__(
        self,
        port: str,
        *,
        baudrate: int = DEFAULT_BAUD,
        min_us: int = 900,
        max_us: int = 2100,
        timeout_s: float = 0.2,
    ) -> None:
        import serial

        self.port = port
        self.min_us, self.max_us = min_us, max_us
        try:
            self._serial = serial.serial_for_url(
                port, baudrate=baudrate, timeout=timeout_s, write_timeout=timeout_s
            )
        except (serial.SerialException, OSError, ValueError) as exc:
            raise BerensonError(
                f"cannot open the SSC-32 serial port ({_reason(exc)})", path=port
            ) from None

    def move(self, positions_us: Mapping[int, float], *, time_ms: int | None = None) -> bytes:
        """Send one grouped move (clamped); return the bytes written."""
        import serial

        data = format_move(positions_us, time_ms=time_ms, min_us=self.min_us, max_us=self.max_us)
        try:
            n = self._serial.write(data)
            self._serial.flush()
        except (serial.SerialException, OSError) as exc:
            raise BerensonError(
                f"SSC-32 stopped answering ({_reason(exc)})", path=self.port
            ) from None
        if n is not None and n != len(data):
            raise BerensonError("SSC-32 write was cut short", path=self.port)
        return data

    def version(self) -> str:
        """The firmware's answer to ``VER`` (empty when it says nothing in time)."""
        import serial

        try:
            self._serial.write(b"VER\r")
            return self._serial.read_until(b"\r").decode("ascii", "replace").strip()
        except (serial.SerialException, OSError) as exc:
            raise BerensonError(
                f"SSC-32 stopped answering ({_reason(exc)})", path=self.port
            ) from None

    def close(self) -> None:
        """Close the port (safe to call twice)."""
        try:
            self._serial.close()
        except Exception:  # noqa: BLE001 - closing a dead port may fail in many ways
            pass


def _reason(exc: BaseException) -> str:
    msg = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
    return str(msg).splitlines()[0]


class HeadOutput:
    """Where the head's servo commands go: an SSC-32 if reachable, else the simulated head.

    ``warn`` (default: a logging warning) receives one line when the hardware is missing or
    lost; afterwards every move
    is only recorded (``log``) so the visit goes on.
    """

    def __init__(
        self,
        port: str | None = None,
        *,
        warn: Callable[[str], None] | None = None,
        min_us: int = 900,
        max_us: int = 2100,
        opener: Callable[..., SSC32] = SSC32,
    ) -> None:
        self.warn = warn or logging.getLogger(__name__).warning
        self.min_us, self.max_us = min_us, max_us
        self.device: SSC32 | None = None
        self.log: list[tuple[float, dict[int, int], int | None]] = []
        self.messages: list[str] = []
        self.moves_sent = 0
        self._closed = False
        if port is not None:
            try:
                self.device = opener(port, min_us=min_us, max_us=max_us)
            except BerensonError as exc:
                self._fallback(str(exc))

    @property
    def simulated(self) -> bool:
        """True when no hardware is driven (never opened, or lost); still right after close."""
        return self.device is None

    def _fallback(self, why: str) -> None:
        msg = f"{why}; using the simulated head"
        self.messages.append(msg)
        self.warn(msg)
        if self.device is not None:
            self.device.close()
        self.device = None

    def move(
        self, t_s: float, positions_us: Mapping[int, float], *, time_ms: int | None = None
    ) -> None:
        """Send (or simulate) one grouped move at time ``t_s``; pulses are clamped first."""
        clamped = {
            int(c): int(round(min(max(float(v), self.min_us), self.max_us)))
            for c, v in positions_us.items()
        }
        self.log.append((t_s, clamped, time_ms))
        if self.device is not None and not self._closed:
            try:
                self.device.move(clamped, time_ms=time_ms)
                self.moves_sent += 1
            except BerensonError as exc:
                self._fallback(str(exc))

    def close(self) -> None:
        """Release the hardware, if any (``simulated`` keeps telling what was driven)."""
        if self.device is not None and not self._closed:
            self.device.close()
        self._closed = True
