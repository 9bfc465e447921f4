"""Watch Berenson live and teach it yourself: the dashboard of a running visit, the webcam
kiosk, and the visit's video recording.

The web parts (:mod:`berenson.live.server`) need the optional ``[live]`` extra (Starlette,
uvicorn, websockets); :func:`require_live` says so in one line when it is missing. Everything
else here (the observer, the panels, the recorder, the kiosk's logic) needs only the core.
"""

from __future__ import annotations

from berenson.errors import BerensonError

#: Where servers listen unless told otherwise (local only).
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765


def require_live(what: str) -> None:
    """Raise a one-line BerensonError when the ``[live]`` extra is not installed."""
    import importlib.util

    missing = [
        m for m in ("starlette", "uvicorn", "websockets") if importlib.util.find_spec(m) is None
    ]
    if missing:
        raise BerensonError(
            f"{what} needs the optional web packages ({', '.join(missing)} missing): "
            "pip install 'berenson[live]'"
        )
