"""The population statistics: eq. 5, Tables 2-5, the appendix MAD, Fisher; invariants."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from berenson.experiments.population.stats import (
    capped,
    compare_mad,
    fisher_diversity,
    iteration_of_matching,
    mad,
    summarise,
)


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
