"""The whole population study: run and analyse, same seed any workers, sweeps."""

from __future__ import annotations

import json

import pytest

from _population import SMALL, STANDIN
from _population import strip as _strip
from berenson.errors import BerensonError
from berenson.experiments import population as pop


def test_run_and_analyse(study, tmp_path):
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=1, out_dir=tmp_path)
    out = pop.analyse(res)
    assert set(out["populations"]) == {"P", "P1", "P2"}
    for v in out["populations"].values():
        assert {"mean_iterations", "deviation", "mean_min_iterations", "successes"} <= set(v)
        assert 1 <= v["mean_min_iterations"] <= v["mean_iterations"] <= SMALL.n_points
    assert out["populations"]["P"]["n_robots"] == 4
    assert 0.0 <= out["fisher_p"] <= 1.0
    assert len(out["table1"]) == 4
    for row in out["table1"]:
        assert 0.0 <= row["t1_lab"] <= 1.0 and 0.0 <= row["t2_lab"] <= 1.0
    files = sorted((tmp_path / "robots").glob("robot_*.json"))
    assert len(files) == 4
    rec = json.loads(files[0].read_text())
    assert len(rec["iterations_t1"]) == len(study.tests)


def test_same_seed_same_run_any_workers(study):
    a = pop.run_population(study, SMALL, spec=STANDIN, rng=11).robots
    b = pop.run_population(study, SMALL, spec=STANDIN, rng=11, workers=2).robots
    assert _strip(a) == _strip(b)
    c = pop.run_population(study, SMALL, spec=STANDIN, rng=12).robots
    assert _strip(a) != _strip(c)


def test_parse_sweep_and_sweep(study):
    assert pop.parse_sweep("eps1_t2=0.3, 0.6") == ("eps1_t2", [0.3, 0.6])
    assert pop.parse_sweep("n_robots=2,4") == ("n_robots", [2, 4])
    assert pop.parse_sweep("shuffle_t1=false,true") == ("shuffle_t1", [False, True])
    for bad in ("eps1_t2", "nope=1", "n_robots=two", "n_points="):
        with pytest.raises(BerensonError):
            pop.parse_sweep(bad)
    rows = pop.sweep(study, SMALL, "n_robots", [2, 4], spec=STANDIN, rng=0)
    assert [r["n_robots"] for r in rows] == [2, 4] and [r["value"] for r in rows] == [2, 4]
