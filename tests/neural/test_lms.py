"""LMS (Widrow-Hoff) conditioning: known answers, convergence rate, the slow neutral input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.neural.lms import LMS, LMSParams, lms_update


def test_known_answer_two_steps():
    w = np.zeros((2, 3))
    vf = np.array([0.5, 0.0])
    t = np.array([1.0, 0.0, 0.0])
    w1 = lms_update(w, vf, t, 0.3)
    expected = np.zeros((2, 3))
    expected[0, 0] = 0.3 * 0.5 * 1.0  # eps VF (EV - 0)
    np.testing.assert_allclose(w1, expected)
    w2 = lms_update(w1, vf, t, 0.3)
    expected[0, 0] += 0.3 * 0.5 * (1.0 - 0.5 * 0.15)  # OEV = 0.075
    np.testing.assert_allclose(w2, expected)
    np.testing.assert_array_equal(w, 0.0)  # returns a new array


def test_known_answer_dense_vf_and_nonzero_weights():
    w = np.array([[0.2, -0.1], [0.4, 0.3]])
    vf = np.array([1.0, 0.5])
    t = np.array([0.0, 1.0])
    out = vf @ w  # [0.4, 0.05]
    expected = w + 0.5 * np.outer(vf, t - out)
    np.testing.assert_allclose(lms_update(w, vf, t, 0.5), expected)
    np.testing.assert_allclose(expected[0], [0.2 - 0.2, -0.1 + 0.475])


@pytest.mark.parametrize("a", [1.0, 0.9, 0.5])
@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_converges_geometrically_to_target(a, eps):
    """The error shrinks by (1 - eps a^2) per presentation: out_t = target (1 - (1-eps a^2)^t)."""
    g = LMS(LMSParams(n_in=3, n_out=4, eps=eps))
    t = np.array([0.0, 1.0, 0.0, 0.0])
    rate = 1.0 - eps * a * a
    for step in range(1, 201):
        g.learn_sparse(1, a, target=t)
        out = g.output_sparse(np.array([1]), np.array([a]))[0]
        np.testing.assert_allclose(t - out, t * rate**step, atol=1e-12)
    np.testing.assert_allclose(g.output_sparse(np.array([1]), np.array([a]))[0], t, atol=2e-3)
    np.testing.assert_array_equal(g.weights_[[0, 2]], 0.0)  # other inputs untouched


def test_learn_dense_one_hot_equals_learn_sparse():
    a, b = LMS(LMSParams(4, 3)), LMS(LMSParams(4, 3))
    vf = np.array([0.0, 0.0, 0.8, 0.0])
    for _ in range(5):
        a.learn(vf, np.array([1.0, 0.0, 0.0]))
        b.learn_sparse(2, 0.8, target=np.array([1.0, 0.0, 0.0]))
    np.testing.assert_array_equal(a.weights_, b.weights_)


def test_learn_rejects_vf_with_several_active_neurons():
    with pytest.raises(ValueError, match="one active"):
        LMS(LMSParams(3, 2)).learn(np.array([0.5, 0.5, 0.0]), np.array([1.0, 0.0]))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), i=st.integers(0, 5), a=st.floats(0.01, 1.0),
       eps=st.floats(0.01, 1.0))  # fmt: skip
def test_learn_sparse_equals_lms_update_on_one_hot(seed, i, a, eps):
    rng = np.random.default_rng(seed)
    g = LMS(LMSParams(n_in=6, n_out=4, eps=eps))
    g.weights_ = rng.normal(size=(6, 4))
    w0 = g.weights_.copy()
    t = np.eye(4)[rng.integers(4)]
    vf = np.zeros(6)
    vf[i] = a
    g.learn_sparse(i, a, target=t)
    np.testing.assert_allclose(g.weights_, lms_update(w0, vf, t, eps), rtol=1e-12, atol=1e-12)


def test_output_sparse_matches_dense_output():
    rng = np.random.default_rng(1)
    g = LMS(LMSParams(5, 3))
    g.weights_ = rng.normal(size=(5, 3))
    idx = np.array([2, -1, 0])
    act = np.array([0.9, 0.7, 0.5])
    dense = np.zeros((3, 5))
    dense[0, 2], dense[2, 0] = 0.9, 0.5
    np.testing.assert_allclose(g.output_sparse(idx, act), g.output(dense))
    assert not np.any(g.output_sparse(idx, act)[1])


# -- the constant neutral input --------------------------------------------------------------
NEUTRAL = 2


def _state(seed: int = 0) -> LMS:
    g = LMS(LMSParams(n_in=3, n_out=4, eps=0.3, neutral_index=NEUTRAL))
    g.weights_ = np.random.default_rng(seed).uniform(0, 0.5, size=(3, 4))
    return g


@pytest.mark.parametrize("a", [1.0, 0.85])
def test_neutral_drift_is_ten_thousand_times_slower(a):
    """From the same state, an untaught view moves its neutral link 1e-4 times as far as a
    step taught with EV = neutral would."""
    g = _state()
    w0 = g.weights_.copy()
    vf = np.zeros(3)
    vf[1] = a
    taught = lms_update(w0, vf, np.eye(4)[NEUTRAL], 0.3)[1, NEUTRAL] - w0[1, NEUTRAL]
    g.learn_sparse(1, a, target=None)
    drift = g.weights_[1, NEUTRAL] - w0[1, NEUTRAL]
    assert drift > 0
    assert drift / taught == pytest.approx(1e-4, rel=1e-9)
    # nothing but the neutral link of the seen view moves
    changed = g.weights_ != w0
    assert changed.sum() == 1 and changed[1, NEUTRAL]


@pytest.mark.parametrize("speedup", [10.0, 100.0, 1e4])
def test_neutral_speedup_scales_the_drift(speedup):
    base, fast = _state(), _state()
    w0 = base.weights_.copy()
    base.learn_sparse(0, 0.9, target=None)
    fast.learn_sparse(0, 0.9, target=None, neutral_speedup=speedup)
    ratio = (fast.weights_[0, NEUTRAL] - w0[0, NEUTRAL]) / (
        base.weights_[0, NEUTRAL] - w0[0, NEUTRAL]
    )
    assert ratio == pytest.approx(speedup, rel=1e-9)


def test_untaught_views_drift_to_neutral():
    g = LMS(LMSParams(n_in=1, n_out=4, eps=0.3, neutral_index=NEUTRAL))
    for _ in range(20):
        g.learn_sparse(0, 1.0, target=np.eye(4)[0])
    assert np.argmax(g.weights_[0]) == 0
    start = g.weights_[0, NEUTRAL]
    prev = start
    for _ in range(200):
        g.learn_sparse(0, 1.0, target=None, neutral_speedup=100.0)  # rate 0.3 * 1e-4 * 100
        assert g.weights_[0, NEUTRAL] > prev
        prev = g.weights_[0, NEUTRAL]
    # geometric approach to 1 at rate (1 - 3e-3) per view
    assert 1.0 - prev == pytest.approx((1.0 - start) * (1.0 - 3e-3) ** 200, rel=1e-9)
    np.testing.assert_allclose(g.weights_[0, [0, 1, 3]], [1.0 - 0.7**20, 0.0, 0.0])


def test_taught_step_also_feeds_the_neutral_link_slowly():
    g = LMS(LMSParams(n_in=1, n_out=4, eps=0.3, neutral_index=NEUTRAL))
    g.learn_sparse(0, 1.0, target=np.eye(4)[0])
    # taught link: 0.3; neutral link: the constant input, 0.3 * 1e-4 * (1 - 0)
    np.testing.assert_allclose(g.weights_[0], [0.3, 0.0, 0.3e-4, 0.0], rtol=1e-12)


def test_no_neutral_input_without_neutral_index():
    g = LMS(LMSParams(n_in=2, n_out=3))
    g.learn_sparse(0, 1.0, target=None)
    assert not np.any(g.weights_)


def test_inactive_view_learns_nothing():
    g = _state()
    w0 = g.weights_.copy()
    g.learn_sparse(-1, 0.9, target=np.eye(4)[0])
    g.learn_sparse(1, 0.0, target=np.eye(4)[0])
    np.testing.assert_array_equal(g.weights_, w0)


@pytest.mark.parametrize(
    "kw,field",
    [({"n_in": 0}, "n_in"), ({"eps": 0.0}, "eps"), ({"eps": 2.0}, "eps"),
     ({"neutral_index": 4}, "neutral_index"), ({"neutral_factor": -1.0}, "neutral_factor")],
)  # fmt: skip
def test_params_validated(kw, field):
    with pytest.raises(ValueError, match=field):
        LMSParams(**{"n_in": 3, "n_out": 4, **kw})


def test_seed_defaults():
    p = LMSParams(3, 4)
    assert p.eps == 0.3 and p.neutral_factor == 1e-4


def test_copy_is_independent():
    g = _state()
    w0 = g.weights_.copy()
    c = g.copy()
    c.learn_sparse(0, 1.0, target=np.eye(4)[0])
    assert not np.array_equal(c.weights_, g.weights_)
    np.testing.assert_array_equal(g.weights_, w0)
