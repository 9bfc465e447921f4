"""Helpers for the command-line tests (tests/ is on pythonpath)."""

from __future__ import annotations

import pytest


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    """The captured standard error, checked to be one line without a traceback."""
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    return err
