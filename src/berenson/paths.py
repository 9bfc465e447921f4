"""Where the shared real-image data lives: one setting, ``BERENSON_DATA``.

Default: ``../shared/data`` beside the repository (or the working directory).
"""

from __future__ import annotations

import os
from pathlib import Path

ENV_VAR = "BERENSON_DATA"


def shared_data_dir() -> Path:
    """The folder holding ``dev/`` (COIL-100, paintings, faces); it may not exist."""
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env)
    repo = Path(__file__).resolve().parents[2]
    candidate = repo.parent / "shared" / "data"
    if (repo / "pyproject.toml").exists() and candidate.exists():
        return candidate
    return Path.cwd().parent / "shared" / "data"


def dev_data_dir() -> Path:
    """``shared_data_dir() / "dev"``: the part meant for development and tests."""
    return shared_data_dir() / "dev"
