"""WTA: the most active neuron wins, ties go to the lowest index, one-hot code."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from berenson.neural.wta import wta, wta_index, wta_one_hot


def test_winner_keeps_its_activity():
    np.testing.assert_array_equal(wta(np.array([0.1, 0.7, 0.3])), [0.0, 0.7, 0.0])


def test_ties_go_to_lowest_index():
    a = np.array([0.2, 0.9, 0.9, 0.1, 0.9])
    assert int(wta_index(a)) == 1
    np.testing.assert_array_equal(wta(a), [0, 0.9, 0, 0, 0])
    np.testing.assert_array_equal(wta_one_hot(a), [0, 1, 0, 0, 0])


def test_rows_compete_independently():
    a = np.array([[1.0, 2.0, 2.0], [3.0, 0.0, 3.0], [0.0, 0.0, 0.5]])
    np.testing.assert_array_equal(wta_index(a), [1, 0, 2])
    np.testing.assert_array_equal(wta_one_hot(a), [[0, 1, 0], [1, 0, 0], [0, 0, 1]])
    np.testing.assert_array_equal(wta(a), [[0, 2, 0], [3, 0, 0], [0, 0, 0.5]])


def test_all_zero_row_has_no_active_winner():
    assert not np.any(wta(np.zeros(4)))


def test_empty_last_axis():
    assert wta(np.zeros((2, 0))).shape == (2, 0)
    assert wta_one_hot(np.zeros((2, 0))).shape == (2, 0)


@settings(max_examples=50, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 5), st.integers(1, 12)),
              elements=st.floats(-10, 10, allow_nan=False)))  # fmt: skip
def test_one_hot_invariants(a):
    oh = wta_one_hot(a)
    assert oh.shape == a.shape
    np.testing.assert_array_equal(oh.sum(axis=-1), 1.0)
    idx = np.argmax(oh, axis=-1)
    # the winner is a maximum and no earlier neuron equals it
    rows = np.arange(a.shape[0])
    np.testing.assert_array_equal(a[rows, idx], a.max(axis=-1))
    for r, i in zip(rows, idx, strict=True):
        assert not np.any(a[r, :i] == a[r, i])
    np.testing.assert_array_equal(wta(a), oh * a)
