"""The streaming population statistics: known answers on hand-made records, and the same
numbers as the in-memory analysis (exact where the module says so, to rounding elsewhere)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _population import SMALL, STANDIN
from berenson.errors import BerensonError
from berenson.experiments import population as pop
from berenson.experiments.population.report import write_report
from berenson.experiments.population.stats import compare_mad, summarise
from berenson.experiments.population.stream import (
    ImageStats,
    IterationCounts,
    PopulationAccumulator,
    analyse_folder,
    analyse_records,
    compare_counts,
)

#: what the stream computes from exact sums rounded once, where numpy sums rounded floats
#: robot by robot: equal to rounding only
ROUNDED = {"deviation", "p1_same_answer_fraction", "before", "after", "museum_learned"}


def _counts(raw: np.ndarray, cap: int) -> IterationCounts:
    c = IterationCounts(raw.shape[1], cap)
    for row in raw:
        c.add(row.tolist())
    return c


def _same(streamed, in_memory, key=""):
    """Equal, except the ROUNDED keys: to a relative 1e-12."""
    if isinstance(in_memory, dict):
        assert streamed.keys() == in_memory.keys(), key
        for k in in_memory:
            _same(streamed[k], in_memory[k], k)
    elif isinstance(in_memory, list):
        assert len(streamed) == len(in_memory), key
        for a, b in zip(streamed, in_memory, strict=True):
            _same(a, b, key)
    elif isinstance(in_memory, float) and key in ROUNDED:
        assert streamed == pytest.approx(in_memory, rel=1e-12, abs=1e-300, nan_ok=True), key
    elif isinstance(in_memory, float) and math.isnan(in_memory):
        assert math.isnan(streamed), key
    else:
        assert streamed == in_memory, key
        assert type(streamed) is type(in_memory) or isinstance(in_memory, float), key


# ----------------------------------------------------------------------------- known answers


def test_counts_known_answer():
    # image 0: iterations 1 and 3; image 1: both robots miss (cap 4)
    s = _counts(np.array([[1, -1], [3, -1]]), cap=4).stats()
    assert s.n_robots == 2
    assert s.mean.tolist() == [2.0, 4.0]
    assert s.sd.tolist() == [math.sqrt(2.0), 0.0]  # ((1-2)^2 + (3-2)^2) / (2-1)
    assert s.minimum.tolist() == [1.0, 4.0]
    assert s.mad.tolist() == [1.0, 0.0]
    assert s.success.tolist() == [True, False]


def test_a_hit_at_the_cap_is_a_success_and_counts_as_the_cap():
    s = _counts(np.array([[4], [-1]]), cap=4).stats()
    assert s.success.tolist() == [True] and s.minimum.tolist() == [4.0] and s.sd.tolist() == [0]


def test_counts_match_the_seed_table5_column():
    i1 = np.array([10, 48, 48, 48, 10, 42, 10, 48])
    raw = np.stack([i1, np.full(8, -1)], axis=1)
    summary = _counts(raw, 200).stats().summary()
    assert summary == summarise(raw, 200)  # 8 integers: the rounding agrees here
    assert summary.deviation == pytest.approx(19.1535 / 2, abs=1e-4)


def test_compare_counts_known_answer():
    p1 = np.array([[5, 10, -1, 7, 3], [5, 10, -1, 7, 9], [5, 10, -1, 7, 3]])
    p2 = np.array([[5, 2, -1, 7, 3], [5, 40, 30, 7, 9], [5, 90, -1, 7, 3]])
    c = compare_counts(_counts(p1, 200), _counts(p2, 200))
    assert c.n_trials == 5
    assert (c.identical, c.p2_more, c.p1_more, c.equal) == (3, 2, 0, 0)
    assert (c.p2_only_success, c.p1_only_success) == (1, 0)
    assert c == compare_mad(p1, p2, 200)


def test_counts_refuse_bad_rows():
    c = IterationCounts(2, 5)
    for bad in ([1], [0, 1], [1, 6], [-2, 1]):
        with pytest.raises(ValueError):
            c.add(bad)
    assert c.n_robots == 0 and not c.counts.any()
    with pytest.raises(ValueError, match="no robots"):
        c.stats()


def _rec(robot, role, t1, t2, lab=None):
    r = {"robot": robot, "role": role, "day": 1, "n_t2": 2, "iterations_t1": t1,
         "iterations_t2": t2}  # fmt: skip
    if lab is not None:
        r.update(zip(("lab_before", "lab_after", "t2_after"), lab, strict=True))
    return r


def test_accumulator_known_answer():
    acc = PopulationAccumulator(n_images=2, cap=10)
    acc.add(_rec(0, "P1", [1, -1], [1, -1], (0.5, 0.5, 0.5)))  # unchanged
    acc.add(_rec(1, "P2", [2, 4], [6, 4], (0.5, 0.25, 1.0)))
    acc.add(_rec(2, "P1", [3, 5], [3, 7], (1.0, 1.0, 1.0)))  # one image of two changed
    acc.add(_rec(3, "P2", [4, -1], [-1, 2], (1.0, 0.5, 0.5)))
    s = acc.summary()
    assert s["n_robots"] == 4 and s["p1_robots_unchanged"] == 1
    assert s["p1_same_answer_fraction"] == 3 / 4
    # P after T1: image 0 = 1, 2, 3, 4; image 1 = 10 (miss), 4, 5, 10 (miss)
    assert s["populations"]["P"]["mean_iterations"] == (2.5 + 7.25) / 2
    assert s["populations"]["P"]["mean_min_iterations"] == (1 + 4) / 2
    assert s["populations"]["P2"]["successes"] == 2  # P2 after T2: 6, 10 | 4, 2
    assert s["before_t2"]["P1"]["mean_min_iterations"] == (1 + 5) / 2
    # only the P2 robots' checks: before 0.5, 1.0; after 0.25, 0.5; learned 1.0, 0.5
    assert s["lab_recognition"] == {"before": 0.75, "after": 0.375, "museum_learned": 0.75,
                                    "max_change": 0.5}  # fmt: skip
    assert [r["robot"] for r in s["table1"]] == [0, 1, 2, 3]
    assert s["table1"][1]["t2_lab"] == 0.25


def test_accumulator_without_checks_has_no_lab_summary():
    acc = PopulationAccumulator(n_images=1, cap=3)
    acc.add(_rec(0, "P1", [1], [1]))
    acc.add(_rec(1, "P2", [2], [3]))
    assert set(acc.summary()["lab_recognition"].values()) == {None}


# ----------------------------------------------------------------------------- vs in memory


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_streaming_equals_in_memory_on_random_records(study, data):
    """Hand-made records of any content: the stream gives analyse()'s numbers."""
    st_, plans = pop.plan_study(study, SMALL, spec=STANDIN, rng=0)
    cap, n_img = SMALL.n_points, len(study.tests)
    n_pairs = data.draw(st.integers(1, 6))
    it = st.lists(st.one_of(st.just(-1), st.integers(1, cap)), min_size=n_img, max_size=n_img)
    rate = st.sampled_from([0.0, 0.1, 1 / 3, 0.5, 0.7, 1.0])
    rows = []
    for k in range(2 * n_pairs):
        lab = tuple(data.draw(rate) for _ in range(3))
        rows.append(_rec(k, ("P1", "P2")[k % 2], data.draw(it), data.draw(it), lab))
    res = pop.PopulationResult(st_, plans, robots=rows, resumed=1, retried=2, seconds=3.0)
    streamed, stats = analyse_records(rows, st_, resumed=1, retried=2, seconds=3.0)
    _same(streamed, pop.analyse(res))
    for p, m in pop.iteration_matrices(res).items():
        ref = ImageStats.from_matrix(m, cap)
        np.testing.assert_array_equal(stats[p].mean, ref.mean)  # exact
        np.testing.assert_array_equal(stats[p].minimum, ref.minimum)
        np.testing.assert_array_equal(stats[p].success, ref.success)
        np.testing.assert_allclose(stats[p].sd, ref.sd, rtol=1e-12, atol=0)
        np.testing.assert_allclose(stats[p].mad, ref.mad, rtol=1e-12, atol=1e-300)


def test_streamed_folder_equals_in_memory_run(study, tmp_path):
    """A small real run: the folder, read one robot at a time, gives the in-memory analysis
    and the same report files (iterations CSVs byte for byte)."""
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=1, out_dir=tmp_path / "run")
    info = {"resumed": res.resumed, "retried": res.retried, "seconds": res.seconds}
    mem = pop.analyse(res)
    streamed, stats = analyse_folder(tmp_path / "run", res.study, res.plans,
                                     csv_folder=tmp_path / "b", **info)  # fmt: skip
    _same(streamed, mem)
    write_report(mem, pop.iteration_matrices(res), tmp_path / "a")
    write_report(streamed, stats, tmp_path / "b")
    for name in ("iterations_P.csv", "iterations_P1.csv", "iterations_P2.csv", "table1.csv",
                 "mad.csv"):  # fmt: skip
        assert (tmp_path / "b" / name).read_bytes() == (tmp_path / "a" / name).read_bytes(), name
    for name in ("fig_mean_iterations.png", "fig_min_iterations.png", "fig_mad.png"):
        assert (tmp_path / "b" / name).stat().st_size > 0


def test_records_kept_in_the_folder_only(study, tmp_path):
    kept = pop.run_population(study, SMALL, spec=STANDIN, rng=3, out_dir=tmp_path / "k")
    lean = pop.run_population(study, SMALL, spec=STANDIN, rng=3, out_dir=tmp_path / "l",
                              keep_records=False)  # fmt: skip
    assert lean.robots == [] and len(list((tmp_path / "l" / "robots").glob("*.json"))) == 4
    again = pop.run_population(study, SMALL, spec=STANDIN, rng=3, out_dir=tmp_path / "l",
                               keep_records=False)  # fmt: skip
    assert again.resumed == 4 and again.robots == []
    _same(analyse_folder(tmp_path / "l", lean.study, lean.plans)[0],
          analyse_records(kept.robots, kept.study)[0])  # fmt: skip
    with pytest.raises(ValueError, match="out_dir"):
        pop.run_population(study, SMALL, spec=STANDIN, rng=3, keep_records=False)


def test_a_missing_robot_is_a_one_line_error(study, tmp_path):
    res = pop.run_population(study, SMALL, spec=STANDIN, rng=4, out_dir=tmp_path)
    pop.robot_path(tmp_path, 2).unlink()
    with pytest.raises(BerensonError, match="robot 2 has no valid result"):
        analyse_folder(tmp_path, res.study, res.plans, csv_folder=tmp_path)
    assert not (tmp_path / "iterations_P.csv").exists()  # nothing half-written
