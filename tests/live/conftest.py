"""Fixtures of the live tests: a short visit with its dashboard, the browser, screenshots."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

from _live import SCREENSHOTS, RunningVisit, chromium_path


@pytest.fixture
def running_visit():
    """Factory: ``with running_visit(visit_s=..., speed=...) as v:``."""
    return RunningVisit


@pytest.fixture(scope="module")
def chromium():
    """``launch(*args)``: a headless system Chromium driven by Playwright (no browser download).

    Module-scoped: Playwright's sync API keeps an event loop in this thread while it is open.
    """
    exe = chromium_path()
    # In CI (.ci/run installs Chromium) the browser tests must run, never skip.
    missing = pytest.fail if os.environ.get("CI") == "true" else pytest.skip
    if exe is None:
        missing("no chromium on this machine (apt-get install chromium)")
    if importlib.util.find_spec("playwright") is None:
        missing("the playwright package is not installed (pip install -e '.[test]')")
    from playwright.sync_api import sync_playwright

    launched = []
    with sync_playwright() as pw:

        def launch(*args: str):
            b = pw.chromium.launch(
                executable_path=exe, args=["--no-sandbox", "--disable-gpu", *args]
            )
            launched.append(b)
            return b

        try:
            yield launch
        finally:
            for b in launched:
                b.close()


@pytest.fixture(scope="session")
def screenshots() -> Path:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    return SCREENSHOTS
