"""The population run folder: records written as robots finish, resume, another run refused."""

from __future__ import annotations

import json

import pytest

from _population import SMALL, STANDIN
from _population import strip as _strip
from berenson.errors import BerensonError
from berenson.experiments import population as pop
from berenson.experiments.population import runners as runners


def test_resume_does_not_redo_finished_robots(study, tmp_path, monkeypatch):
    calls: list[int] = []
    real = pop.run_robot

    def counting(st, plan):
        calls.append(plan.index)
        if plan.index == 2 and len(calls) == 3:
            raise KeyboardInterrupt  # the run is killed while robot 2 learns
        return real(st, plan)

    monkeypatch.setattr(runners, "run_robot", counting)
    with pytest.raises(KeyboardInterrupt):
        pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    saved = sorted(p.name for p in (tmp_path / "robots").glob("*.json"))
    assert saved == ["robot_000000.json", "robot_000001.json"]
    before = {n: (tmp_path / "robots" / n).read_bytes() for n in saved}
    calls.clear()
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    assert calls == [2, 3] and res.resumed == 2
    assert {n: (tmp_path / "robots" / n).read_bytes() for n in saved} == before
    monkeypatch.setattr(runners, "run_robot", real)
    full = pop.run_population(study, SMALL, spec=STANDIN, rng=2)
    assert _strip(res.robots) == _strip(full.robots)


def test_out_dir_of_another_run_is_refused(study, tmp_path):
    pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    with pytest.raises(BerensonError, match="different run"):
        pop.run_population(study, SMALL, spec=STANDIN, rng=3, out_dir=tmp_path)


def test_a_record_with_impossible_iterations_is_recomputed(study, tmp_path):
    """An iteration outside -1, 1..n_points (a digest recomputed after editing it) is not
    resumed from: the statistics count iterations into 1..cap."""
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=5, out_dir=tmp_path)
    plan = res.plans[1]
    f = pop.robot_path(tmp_path, plan.index)
    for bad in (0, SMALL.n_points + 1, -2):
        rec = json.loads(f.read_text())
        rec["iterations_t2"][0] = bad
        rec = pop._stored_record({k: v for k, v in rec.items() if k != "digest"})
        assert "values other than -1 or 1..40" in pop.record_problem(rec, res.study, plan)
    assert pop.record_problem(json.loads(f.read_text()), res.study, plan) is None
