"""Population coding: Gaussian bumps at the right neuron, Circ, circular shifts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.neural.population_code import PopulationCode, bump, circ, circular_shift


def test_encode_peaks_at_the_neuron_of_the_position():
    code = PopulationCode(n=60, extent_px=320.0, sigma=1.5)
    assert code.px_per_neuron == pytest.approx(320 / 60)
    for m in (0, 7, 29, 59):
        b = code.encode(code.to_px(m))
        assert int(np.argmax(b)) == m and b[m] == pytest.approx(1.0)
    # known value one neuron away: exp(-1 / (2 sigma^2))
    b = code.encode(code.to_px(10))
    assert b[11] == pytest.approx(np.exp(-1 / (2 * 1.5**2)))


def test_encode_batch_and_pixel_mapping():
    code = PopulationCode(n=45, extent_px=240.0, sigma=2.0)
    pos = np.array([0.0, 119.5, 239.9])
    b = code.encode(pos)
    assert b.shape == (3, 45)
    np.testing.assert_array_equal(np.argmax(b, axis=1), [0, 22, 44])
    np.testing.assert_allclose(code.to_px(code.to_index(pos)), pos)


def test_bump_circular_wraps_around():
    b = bump(0.0, 60, 2.0, circular=True)
    assert b[59] == pytest.approx(b[1]) and b[59] == pytest.approx(np.exp(-1 / 8))
    flat = bump(0.0, 60, 2.0)
    assert flat[59] < 1e-100


@pytest.mark.parametrize("field,kw", [("n", {"n": 1}), ("extent_px", {"extent_px": 0.0}),
                                      ("sigma", {"sigma": 0.0})])  # fmt: skip
def test_params_validated(field, kw):
    with pytest.raises(ValueError, match=field):
        PopulationCode(**kw)


@given(x=st.integers(-59, 59))
def test_circ_is_the_seeds_definition(x):
    expected = x if x >= 0 else x + 60
    assert int(circ(x, 60)) == expected


def test_circ_known_values():
    np.testing.assert_array_equal(circ(np.array([-1, 0, 5, -60, 59]), 60), [59, 0, 5, 0, 59])


@settings(max_examples=60, deadline=None)
@given(s=st.integers(-120, 180), seed=st.integers(0, 2**32 - 1), n=st.integers(2, 80))
def test_circular_shift_identity(s, seed, n):
    """theta_S(Circ(x - s)) = theta(x) for every x."""
    theta = np.random.default_rng(seed).random(n)
    shifted = circular_shift(theta, s)
    x = np.arange(n)
    np.testing.assert_array_equal(shifted[circ(x - s, n)], theta[x])


def test_circular_shift_moves_a_peak_to_the_displacement():
    """A view seen at d and learned at l: theta_S peaks at Circ(d - l)."""
    n, d, learned = 60, 12, 40
    theta = bump(float(d), n, 1.5, circular=True)
    assert int(np.argmax(circular_shift(theta, learned))) == int(circ(d - learned, n)) == 32


def test_circular_shift_rows_have_their_own_shift():
    theta = np.eye(5)[[0, 1, 2]]  # peaks at 0, 1, 2
    out = circular_shift(theta, np.array([0, 1, 4]))
    np.testing.assert_array_equal(np.argmax(out, axis=1), [0, 0, 3])
    assert out.shape == (3, 5)
