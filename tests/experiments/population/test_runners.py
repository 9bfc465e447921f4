"""Where population robots run: worker processes and Dask, deaths retried, bad inputs first."""

from __future__ import annotations

from pathlib import Path

import pytest

from _population import SMALL, STANDIN
from _population import strip as _strip
from berenson.errors import BerensonError
from berenson.experiments import datasets as ds
from berenson.experiments import population as pop


def test_worker_dying_is_retried_and_nothing_lost(study, tmp_path):
    marker = tmp_path / "died"
    spec = pop.RobotSpec("population_standin:StandIn", (("die_once", str(marker)),))
    res = pop.run_population(study, SMALL, spec=spec, rng=4, workers=2, out_dir=tmp_path / "o")
    assert marker.exists() and res.retried >= 1
    assert [r["robot"] for r in res.robots] == [0, 1, 2, 3]
    assert len(list((tmp_path / "o" / "robots").glob("*.json"))) == 4


def test_dask_local_cluster_matches_serial(study, tmp_path, dask_cluster):
    cluster, client = dask_cluster
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=9, scheduler=client, out_dir=tmp_path)
    by_address = pop.run_population(
        study, SMALL, spec=STANDIN, rng=9, scheduler=cluster.scheduler_address
    )
    serial = pop.run_population(study, SMALL, spec=STANDIN, rng=9)
    assert _strip(res.robots) == _strip(serial.robots) == _strip(by_address.robots)
    assert len(list((tmp_path / "robots").glob("*.json"))) == 4


def test_unreachable_scheduler_is_a_clear_error(study):
    pytest.importorskip("distributed")
    with pytest.raises(BerensonError, match="Dask scheduler"):
        pop.run_population(study, SMALL, spec=STANDIN, rng=0, scheduler="tcp://127.0.0.1:1")


def test_missing_image_fails_before_any_robot(study_dir, tmp_path):
    bad = study_dir / "lab_missing.csv"
    text = (study_dir / "lab.csv").read_text().replace("img/obj3.png", "img/none.png")
    bad.write_text(text)
    data = ds.load_study(bad, study_dir / "museum.csv", study_dir / "tests.csv")
    with pytest.raises(BerensonError, match="none.png"):
        pop.run_population(data, SMALL, spec=STANDIN, rng=0, out_dir=tmp_path / "o")
    assert not (tmp_path / "o" / "robots").exists()


def test_corrupt_image_fails_before_any_robot_on_dask(study_dir, tmp_path, dask_cluster):
    """On a cluster the workers check the images (they are what reads them): still before
    any robot, still naming the file and the CSV."""
    _, client = dask_cluster
    img = study_dir / "img"
    cut = img / "cut_for_dask.png"
    raw = (img / "obj3.png").read_bytes()
    cut.write_bytes(raw[: len(raw) // 2])
    bad = study_dir / "lab_cut.csv"
    bad.write_text(
        (study_dir / "lab.csv").read_text().replace("img/obj3.png", "img/cut_for_dask.png")
    )
    data = ds.load_study(bad, study_dir / "museum.csv", study_dir / "tests.csv")
    with pytest.raises(BerensonError, match="cut_for_dask.png.*lab_cut.csv"):
        pop.run_population(
            data, SMALL, spec=STANDIN, rng=0, scheduler=client, out_dir=tmp_path / "o"
        )
    assert not list((tmp_path / "o").glob("robots/*.json"))


@pytest.mark.parametrize("n_workers", [2, 1])
def test_dask_worker_dying_is_retried(study, tmp_path, monkeypatch, n_workers):
    """A Dask worker process that dies mid-run: its robot runs again on a new worker. With one
    worker the study dies with it too: it must be computed again, not lost (as scattered data
    would be, cancelling every robot)."""
    distributed = pytest.importorskip("distributed")
    import logging
    import os

    here = str(Path(__file__).parent)
    monkeypatch.syspath_prepend(here)  # workers import the stand-in by its file name
    marker = tmp_path / "died"
    spec = pop.RobotSpec("test_population_standin:StandIn", (("die_once", str(marker)),))
    env = {"PYTHONPATH": os.pathsep.join([here, os.environ.get("PYTHONPATH", "")])}
    with (
        distributed.LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # any free local port: 8787 may be taken
            silence_logs=logging.CRITICAL,
            env=env,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = pop.run_population(
            study, SMALL, spec=spec, rng=4, scheduler=client, out_dir=tmp_path / "o"
        )
    assert marker.exists()
    assert [r["robot"] for r in res.robots] == [0, 1, 2, 3]
    assert len(list((tmp_path / "o" / "robots").glob("*.json"))) == 4
    serial = pop.run_population(study, SMALL, spec=STANDIN, rng=4)
    assert _strip(res.robots) == _strip(serial.robots)
