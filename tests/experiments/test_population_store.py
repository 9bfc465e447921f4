"""The population run folder: records written as robots finish, resume, another run refused."""

from __future__ import annotations

import pytest

from _population import SMALL, STANDIN
from _population import strip as _strip
from berenson.errors import BerensonError
from berenson.experiments import population as pop
from berenson.experiments import population_runners as runners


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
