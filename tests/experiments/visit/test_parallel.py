"""Visits in parallel (``demo --repeat N --workers K`` / ``--scheduler``): the serial results,
a resumable folder, and the bad inputs."""

from __future__ import annotations

import json

import pytest

from berenson.cli import main
from berenson.errors import BerensonError
from berenson.experiments.visit import parallel as vp
from berenson.experiments.visit.run import VisitParams, run_visit

SHORT = VisitParams(visit_s=2.0, vision_hz=5.0, teach_distances_m=(2.0,), teach_offsets_m=(0.0,),
                    neutral_views=2, snapshots=1)  # fmt: skip


def _seed_figures(summary: dict) -> dict:
    """A summary without the machine's timings, as JSON gives it back."""
    s = json.loads(json.dumps(summary, default=float))
    return {k: v for k, v in s.items() if k not in vp.TIMING_KEYS}


def test_processes_give_the_serial_results_and_resume(tmp_path) -> None:
    out = tmp_path / "run"
    got = vp.run_visits(SHORT, [3, 4, 5], out, workers=2)
    for seed, s in zip([3, 4, 5], got, strict=True):
        assert _seed_figures(s) == _seed_figures(run_visit(SHORT, rng=seed).summary)
        assert (out / f"seed_{seed}" / "index.html").exists()
    # a rerun does no visit again: the written summaries are read back unchanged
    stamp = {s: (out / f"seed_{s}" / "summary.json").stat().st_mtime_ns for s in (3, 4, 5)}
    (out / "seed_4" / "summary.json").unlink()  # as if killed before seed 4 finished
    again = vp.run_visits(SHORT, [3, 4, 5], out, workers=2)
    assert (out / "seed_3" / "summary.json").stat().st_mtime_ns == stamp[3]
    assert [_seed_figures(s) for s in again] == [_seed_figures(s) for s in got]


def test_a_different_run_in_the_same_folder_is_refused(tmp_path) -> None:
    vp.run_visits(SHORT, [0], tmp_path)
    other = VisitParams(**{**SHORT.__dict__, "visit_s": 3.0})
    with pytest.raises(BerensonError, match="different run"):
        vp.run_visits(other, [0], tmp_path)


def test_dask_gives_the_serial_results(tmp_path, dask_cluster) -> None:
    _, client = dask_cluster
    got = vp.run_visits(SHORT, [1, 2], tmp_path, scheduler=client)
    assert [_seed_figures(s) for s in got] == [
        _seed_figures(run_visit(SHORT, rng=s).summary) for s in (1, 2)
    ]


def test_demo_workers_end_to_end(tmp_path, capsys) -> None:
    out = tmp_path / "many"
    rc = main(["demo", "--minutes", "0.05", "--seed", "4", "--repeat", "2", "--vision-hz", "5",
               "--workers", "2", "--quiet", "--out", str(out)])  # fmt: skip
    assert rc == 0
    printed = capsys.readouterr().out
    assert "seed 4:" in printed and "seed 5:" in printed and "2 visits" in printed
    agg = json.loads((out / "seeds.json").read_text())
    assert agg["seeds"] == [4, 5] and (out / "seeds.html").exists()


@pytest.mark.parametrize(
    ("extra", "names"),
    [
        (["--workers", "0"], "--workers"),
        (["--workers", "2", "--head-port", "/dev/null"], "--head-port"),
        (["--workers", "2", "--teacher", "face"], "--teacher"),
        (["--scheduler", "tcp://127.0.0.1:9"], "127.0.0.1:9"),
    ],
)
def test_demo_parallel_bad_inputs(tmp_path, capsys, extra, names) -> None:
    rc = main(["demo", "--repeat", "2", "--minutes", "0.05", "--quiet", "--out", str(tmp_path), *extra])  # fmt: skip
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert names in err and "\n" not in err and "Traceback" not in err
