"""Fixtures of the population tests: the tiny study on disk and loaded."""

from __future__ import annotations

from pathlib import Path

import pytest

import _population
from berenson.experiments import datasets as ds


@pytest.fixture(scope="session")
def study_dir(tmp_path_factory) -> Path:
    """A tiny study on disk: 4 lab objects x 12 views, 3 artworks over 2 days, 6 tests."""
    return _population.write_study_dir(tmp_path_factory.mktemp("study"))


@pytest.fixture(scope="session")
def study(study_dir) -> ds.StudyData:
    """The tiny study, loaded."""
    return _population.load(study_dir)
