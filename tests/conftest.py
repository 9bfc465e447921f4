"""Shared fixtures. Real images come from ``$BERENSON_DATA`` (default ``../shared/data``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from berenson.paths import dev_data_dir


@pytest.fixture(scope="session")
def dev_data() -> Path:
    """``../shared/data/dev`` (or ``$BERENSON_DATA/dev``); skips the test when absent."""
    d = dev_data_dir()
    if not d.is_dir():
        pytest.skip(
            f"real-image data not found at {d} (set BERENSON_DATA to the shared data folder)"
        )
    return d


@pytest.fixture
def dask_cluster():
    """An in-process Dask LocalCluster on 127.0.0.1 (2 workers) and a client: ``(cluster, client)``."""
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=False,
            protocol="tcp://",
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # None still binds 8787 (/metrics)
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield cluster, client
