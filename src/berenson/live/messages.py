"""Checking what a page sends: one-line errors for bad JSON, wrong types, unknown messages."""

from __future__ import annotations

import json
import math
from typing import Any

#: Largest text message a page may send (controls are tiny).
MAX_TEXT_BYTES = 4096


class MessageError(ValueError):
    """A page sent something the server cannot use; the text goes back to the page."""


def parse(text: str | bytes, *, max_bytes: int = MAX_TEXT_BYTES) -> dict[str, Any]:
    """One control message: a JSON object with a string ``type``."""
    if len(text) > max_bytes:
        raise MessageError(f"message too long ({len(text)} bytes, at most {max_bytes})")
    try:
        msg = json.loads(text)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise MessageError(f"not JSON ({exc.msg if hasattr(exc, 'msg') else exc})") from None
    if not isinstance(msg, dict):
        raise MessageError(f"a message is a JSON object, got {type(msg).__name__}")
    if not isinstance(msg.get("type"), str):
        raise MessageError("a message needs a string 'type'")
    return msg


def number(msg: dict[str, Any], key: str, lo: float, hi: float) -> float:
    """``msg[key]`` as a finite number in [lo, hi]."""
    v = msg.get(key)
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise MessageError(f"'{key}' must be a number, got {json.dumps(v)}")
    if not lo <= v <= hi:
        raise MessageError(f"'{key}' must be in [{lo:g}, {hi:g}], got {v:g}")
    return float(v)


def choice(msg: dict[str, Any], key: str, options: tuple[str, ...]) -> str:
    """``msg[key]`` as one of ``options``."""
    v = msg.get(key)
    if not isinstance(v, str) or v not in options:
        raise MessageError(f"'{key}' must be one of {', '.join(options)}, got {json.dumps(v)}")
    return v
