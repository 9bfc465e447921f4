"""Population study: equations, protocol, determinism, resume, retries, Dask, bad inputs."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.experiments import datasets as ds
from berenson.experiments import population as pop
from berenson.experiments.population_stats import (
    capped,
    compare_mad,
    fisher_diversity,
    iteration_of_matching,
    mad,
    summarise,
)
from berenson.io import write_image, write_text


def _standin():
    if "population_standin" not in sys.modules:
        path = Path(__file__).with_name("test_population_standin.py")
        spec = importlib.util.spec_from_file_location("population_standin", path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules["population_standin"] = mod
        spec.loader.exec_module(mod)
    return sys.modules["population_standin"]


def _strip(rows):
    """Robot results without what may differ between equal runs (timing, run id)."""
    return [{k: v for k, v in r.items() if k not in ("seconds", "fingerprint")} for r in rows]


STANDIN = pop.RobotSpec("population_standin:StandIn")
SMALL = pop.PopulationParams(n_robots=4, t1_per_object=6, check_per_object=2, n_points=40)


def _texture(rng: np.random.Generator, shape=(96, 128)) -> np.ndarray:
    import cv2

    img = rng.random((shape[0] // 8, shape[1] // 8))
    return (cv2.resize(img, shape[::-1], interpolation=cv2.INTER_CUBIC).clip(0, 1) * 255).astype(
        np.uint8
    )


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory) -> Path:
    """A tiny study on disk: 4 lab objects x 12 views, 3 artworks over 2 days, 6 tests."""
    _standin()
    root = tmp_path_factory.mktemp("study")
    rng = np.random.default_rng(7)
    for name in (
        [f"obj{i}" for i in range(4)]
        + [f"art{i}" for i in range(3)]
        + [f"new{i}" for i in range(6)]
    ):
        write_image(root / "img" / f"{name}.png", _texture(rng))
    lab = ["image,label,x,y,object"]
    for i in range(4):
        for j in range(12):
            lab.append(
                f"img/obj{i}.png#rot={j * 7 - 40};zoom={0.9 + j * 0.02:.2f},"
                f"{'positive' if i % 2 else 'negative'},,,obj{i}"
            )
    museum = ["image,label,x,y,object,day"]
    for d, arts in (
        (1, [(0, "positive"), (1, "negative")]),
        (2, [(0, "negative"), (2, "positive")]),
    ):
        for a, v in arts:
            for j in range(2):
                museum.append(
                    f"img/art{a}.png#rot={d * 5 + j};gamma={1 + j * 0.1:.1f},{v},,,art{a},{d}"
                )
    tests = ["image,gx,gy,tolerance,goal"]
    for i in range(6):
        tests.append(
            f"img/new{i}.png,{0.2 + 0.1 * i:.2f},0.5,0.08,{'positive' if i % 2 else 'negative'}"
        )
    write_text(root / "lab.csv", "\n".join(lab) + "\n")
    write_text(root / "museum.csv", "\n".join(museum) + "\n")
    write_text(root / "tests.csv", "\n".join(tests) + "\n")
    return root


@pytest.fixture(scope="module")
def study(study_dir) -> ds.StudyData:
    return ds.load_study(study_dir / "lab.csv", study_dir / "museum.csv", study_dir / "tests.csv")


# ----------------------------------------------------------------------------- equations


def test_iteration_of_matching_eq5_known_answer():
    xs = np.array([10, 160, 165, 170, 300])
    ys = np.array([10, 120, 118, 125, 200])
    labels = ["positive", "negative", "positive", "positive", "positive"]
    # goal at (0.5, 0.5) of 320x240 = (160, 120): point 2 is in the area but negative,
    # point 3 is in it with the goal value -> iteration 3 (1-based).
    assert iteration_of_matching(xs, ys, labels, gx=0.5, gy=0.5, goal="positive") == 3
    assert iteration_of_matching(xs, ys, labels, gx=0.5, gy=0.5, goal="negative") == 2
    assert iteration_of_matching(xs, ys, labels, gx=0.05, gy=0.95, goal="positive") == -1
    # the border of the +-0.08 area is inside: x = 0.58 * 320
    assert (
        iteration_of_matching([0.58 * 320], [120], ["positive"], gx=0.5, gy=0.5, goal="positive")
        == 1
    )
    assert (
        iteration_of_matching([0.59 * 320], [120], ["positive"], gx=0.5, gy=0.5, goal="positive")
        == -1
    )


def test_summary_matches_seed_table5_column():
    # Table 5, image I1 of the eight P2 robots: SD 19.1 (sample SD) ; misses count as 200.
    i1 = np.array([10, 48, 48, 48, 10, 42, 10, 48])
    raw = np.stack([i1, np.full(8, -1)], axis=1)
    s = summarise(raw, cap=200)
    assert s.n_robots == 8 and s.successes == 1 and s.failures == 1
    assert np.std(i1, ddof=1) == pytest.approx(19.15, abs=0.01)
    assert s.deviation == pytest.approx((19.1535 + 0.0) / 2, abs=1e-3)
    assert s.mean_iterations == pytest.approx((i1.mean() + 200) / 2)
    assert s.mean_min_iterations == pytest.approx((10 + 200) / 2)
    np.testing.assert_allclose(capped(raw, 200)[:, 1], 200)


def test_mad_appendix_formula():
    assert mad(np.array([1.0, 2.0, 3.0, 6.0])) == pytest.approx((2 + 1 + 0 + 3) / 4)
    np.testing.assert_allclose(mad(np.array([[1, 5], [3, 5]]), axis=0), [1.0, 0.0])


def test_fisher_reproduces_seed_significance():
    p, odds = fisher_diversity(24, 4, 76)  # section 6.3.2: 24 vs 4 of N = 76, P < 0.0001
    assert p < 1e-4
    assert p == pytest.approx(3.80e-5, rel=0.01)
    assert odds > 1
    assert fisher_diversity(5, 5, 20)[0] == pytest.approx(1.0)
    with pytest.raises(ValueError):
        fisher_diversity(5, 30, 20)


def test_compare_mad_counts():
    p1 = np.array([[5, 10, -1, 7, 3], [5, 10, -1, 7, 9], [5, 10, -1, 7, 3]])
    p2 = np.array([[5, 2, -1, 7, 3], [5, 40, 30, 7, 9], [5, 90, -1, 7, 3]])
    c = compare_mad(p1, p2, cap=200)
    # image 0: identical; 1: P2 more diverse; 2: only P2 succeeds, P2 more diverse;
    # 3: identical; 4: identical
    assert c.n_trials == 5
    assert (c.identical, c.p2_more, c.p1_more, c.equal) == (3, 2, 0, 0)
    assert (c.p2_only_success, c.p1_only_success) == (1, 0)


def test_params_validation_names_the_field():
    with pytest.raises(ValueError, match="n_robots"):
        pop.PopulationParams(n_robots=3)
    with pytest.raises(ValueError, match="eps1_t2"):
        pop.PopulationParams(eps1_t2=0)
    with pytest.raises(ValueError, match="n_points"):
        pop.PopulationParams(n_points=0)
    with pytest.raises(ValueError, match="p1_images"):
        pop.PopulationParams(p1_images="old")


# ----------------------------------------------------------------------------- protocol


def test_plan_pairs_p1_with_p2_day_sizes(study):
    params = pop.PopulationParams(n_robots=6, t1_per_object=6, check_per_object=2)
    st, plans = pop.plan_study(study, params, spec=STANDIN, rng=3)
    assert [p.role for p in plans] == ["P1", "P2"] * 3
    for a, b in zip(plans[::2], plans[1::2], strict=True):
        assert a.day == b.day and len(a.t2) == len(b.t2)  # P1's T2 as long as the day
        assert {study.museum.samples[i].day for i in b.t2} == {b.day}
        assert set(a.t2).isdisjoint(a.t1) and set(a.t2).isdisjoint(st.lab_check)
    assert plans[4].day == study.museum.days[0]  # days cycle when robots outnumber them
    # same T1 images for all robots, each in its own order
    assert all(sorted(p.t1) == sorted(plans[0].t1) for p in plans)
    assert len({p.t1 for p in plans}) > 1
    assert len(plans[0].t1) == 4 * 6 and len(st.lab_check) == 4 * 2


def test_plan_p1_can_relearn_its_own_t1_images(study):
    new = pop.PopulationParams(n_robots=4, t1_per_object=6, check_per_object=2)
    t1 = pop.PopulationParams(n_robots=4, t1_per_object=6, check_per_object=2, p1_images="t1")
    st_new, plans_new = pop.plan_study(study, new, spec=STANDIN, rng=3)
    st_t1, plans_t1 = pop.plan_study(study, t1, spec=STANDIN, rng=3)
    assert st_new.fingerprint != st_t1.fingerprint
    assert st_new.lab_check == st_t1.lab_check
    for a, b in zip(plans_new, plans_t1, strict=True):
        assert a.t1 == b.t1 and a.day == b.day and len(a.t2) == len(b.t2)
        if b.role == "P2":
            assert a == b  # only P1's second learning changes
        else:
            assert len(set(b.t2)) == len(b.t2) and set(b.t2) <= set(b.t1)
    # the check that P1 has enough new images does not apply: 10 per object leaves none
    many = pop.PopulationParams(n_robots=2, t1_per_object=10, check_per_object=2, p1_images="t1")
    assert pop.plan_study(study, many, spec=STANDIN, rng=0)[1][0].role == "P1"


def test_plan_is_seeded(study):
    a = pop.plan_study(study, SMALL, spec=STANDIN, rng=5)[1]
    b = pop.plan_study(study, SMALL, spec=STANDIN, rng=5)[1]
    c = pop.plan_study(study, SMALL, spec=STANDIN, rng=6)[1]
    assert a == b and a != c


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


def test_resume_does_not_redo_finished_robots(study, tmp_path, monkeypatch):
    calls: list[int] = []
    real = pop.run_robot

    def counting(st, plan):
        calls.append(plan.index)
        if plan.index == 2 and len(calls) == 3:
            raise KeyboardInterrupt  # the run is killed while robot 2 learns
        return real(st, plan)

    monkeypatch.setattr(pop, "run_robot", counting)
    with pytest.raises(KeyboardInterrupt):
        pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    saved = sorted(p.name for p in (tmp_path / "robots").glob("*.json"))
    assert saved == ["robot_000000.json", "robot_000001.json"]
    before = {n: (tmp_path / "robots" / n).read_bytes() for n in saved}
    calls.clear()
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    assert calls == [2, 3] and res.resumed == 2
    assert {n: (tmp_path / "robots" / n).read_bytes() for n in saved} == before
    monkeypatch.setattr(pop, "run_robot", real)
    full = pop.run_population(study, SMALL, spec=STANDIN, rng=2)
    assert _strip(res.robots) == _strip(full.robots)


def test_out_dir_of_another_run_is_refused(study, tmp_path):
    pop.run_population(study, SMALL, spec=STANDIN, rng=2, out_dir=tmp_path)
    with pytest.raises(BerensonError, match="different run"):
        pop.run_population(study, SMALL, spec=STANDIN, rng=3, out_dir=tmp_path)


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


def test_too_few_lab_images_for_p1_is_clear(study):
    params = pop.PopulationParams(n_robots=2, t1_per_object=10, check_per_object=2)
    with pytest.raises(BerensonError, match="P1"):
        pop.plan_study(study, params, spec=STANDIN, rng=0)


# ----------------------------------------------------------------------------- invariants

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra.numpy import arrays  # noqa: E402

_raw = arrays(
    np.int64,
    st.tuples(st.integers(2, 6), st.integers(1, 12)),
    elements=st.one_of(st.just(-1), st.integers(1, 30)),
)


@settings(max_examples=60, deadline=None)
@given(_raw, _raw)
def test_statistics_invariants(a, b):
    cap = 30
    s = summarise(a, cap)
    assert 1 <= s.mean_min_iterations <= s.mean_iterations <= cap
    assert s.deviation >= 0 and s.successes + s.failures == a.shape[1]
    same = compare_mad(a, a, cap)
    assert same.p2_more == same.p1_more == 0 and same.identical == same.n_trials
    assert same.fisher_p == pytest.approx(1.0)
    if a.shape[1] == b.shape[1]:
        ab, ba = compare_mad(a, b, cap), compare_mad(b, a, cap)
        assert (ab.p2_more, ab.p1_more, ab.n_trials) == (ba.p1_more, ba.p2_more, ba.n_trials)
        assert ab.fisher_p == pytest.approx(ba.fisher_p)
        assert ab.identical + ab.p2_more + ab.p1_more + ab.equal == ab.n_trials


def test_dask_worker_dying_is_retried(study, tmp_path, monkeypatch):
    """A Dask worker process that dies mid-run: its robot runs again on a new worker."""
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
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # None still binds 8787 (/metrics)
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


def test_parse_sweep_and_sweep(study):
    assert pop.parse_sweep("eps1_t2=0.3, 0.6") == ("eps1_t2", [0.3, 0.6])
    assert pop.parse_sweep("n_robots=2,4") == ("n_robots", [2, 4])
    assert pop.parse_sweep("shuffle_t1=false,true") == ("shuffle_t1", [False, True])
    for bad in ("eps1_t2", "nope=1", "n_robots=two", "n_points="):
        with pytest.raises(BerensonError):
            pop.parse_sweep(bad)
    rows = pop.sweep(study, SMALL, "n_robots", [2, 4], spec=STANDIN, rng=0)
    assert [r["n_robots"] for r in rows] == [2, 4] and [r["value"] for r in rows] == [2, 4]
