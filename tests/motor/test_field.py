"""Known answers of the Amari heading field (RO-MAN eq. 18)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.neural import field as nf

P = nf.FieldParams()
N = P.n_neurons


def _bump(deg: float, amp: float = 1.0) -> np.ndarray:
    return nf.gaussian_bump(
        math.radians(deg), sigma_rad=math.radians(15), amplitude=amp, n_neurons=N
    )


def _run(state: nf.FieldState, inputs: np.ndarray, seconds: float) -> nf.FieldState:
    for _ in range(round(seconds / 0.1)):
        nf.step(state, inputs, 0.1, P)
    return state


def _peak_deg(state: nf.FieldState) -> float | None:
    h = nf.peak_heading_rad(state, P)
    return None if h is None else math.degrees(h)


def test_rest_without_input_stays_at_resting_level() -> None:
    s = _run(nf.new_state(P), np.zeros(N), 2.0)
    np.testing.assert_allclose(s.u, P.resting_level)
    assert nf.output(s.u, P).max() == 0


def test_linear_decay_is_exact_exponential() -> None:
    # No lateral coupling: u(t) = s + (u0 - s) exp(-t / tau) exactly, whatever the sub-steps.
    p = nf.FieldParams(excitation_gain=0, inhibition_gain=0, global_inhibition=0, substeps=1)
    s = nf.new_state(p)
    nf.step(s, np.full(N, 0.3), 0.25, p)
    expected = (0.3 + p.resting_level) + (p.resting_level - (0.3 + p.resting_level)) * math.exp(
        -0.25 / p.tau_s
    )
    np.testing.assert_allclose(s.u, expected)


@settings(max_examples=15, deadline=None)
@given(deg=st.floats(-179, 179), amp=st.floats(0.6, 1.4))
def test_one_input_makes_a_stable_peak_at_its_position(deg: float, amp: float) -> None:
    s = _run(nf.new_state(P), _bump(deg, amp), 3.0)
    peak = _peak_deg(s)
    assert peak is not None
    assert abs(nf.circular_distance_rad(math.radians(peak), math.radians(deg))) <= math.radians(1.5)
    before = s.u.copy()
    _run(s, _bump(deg, amp), 1.0)
    np.testing.assert_allclose(s.u, before, atol=1e-4)  # stationary


def test_peak_wraps_across_the_circular_boundary() -> None:
    s = _run(nf.new_state(P), _bump(180.0), 3.0)
    g = nf.output(s.u, P)
    assert g[0] > 0.5 and g[-1] > 0.5  # both sides of -180/180 are active


@pytest.mark.parametrize("sep", [45.0, 90.0, 150.0])
def test_two_far_inputs_first_is_selected_and_kept(sep: float) -> None:
    first, second = -sep / 2, sep / 2
    s = _run(nf.new_state(P), _bump(first), 3.0)
    _run(s, _bump(first) + _bump(second), 5.0)  # the second appears, equally strong
    assert abs(_peak_deg(s) - first) <= 3.0
    assert nf.output(s.u, P)[nf.index_of(math.radians(second), N)] == 0  # hysteresis
    _run(s, _bump(second), 3.0)  # the first goes away: the second takes over
    assert abs(_peak_deg(s) - second) <= 1.5


def test_simultaneous_inputs_one_wins() -> None:
    s = _run(nf.new_state(P), 1.02 * _bump(-60) + _bump(60), 5.0)
    g = nf.output(s.u, P)
    assert g[nf.index_of(math.radians(-60), N)] > 0.5
    assert g[nf.index_of(math.radians(60), N)] == 0


def test_removed_input_lets_its_peak_decay() -> None:
    s = _run(nf.new_state(P), _bump(30), 3.0)
    assert nf.output(s.u, P).max() > 0.5
    _run(s, np.zeros(N), 0.5)
    assert nf.output(s.u, P).max() == 0
    assert nf.peak_heading_rad(s, P) is None


def test_peak_tracks_a_moving_input() -> None:
    s = nf.new_state(P)
    for k in range(60):  # 15 deg/s
        nf.step(s, _bump(-60 + 1.5 * k), 0.1, P)
    assert abs(_peak_deg(s) - (-60 + 1.5 * 59)) < 5


def test_kernel_excites_near_and_inhibits_far() -> None:
    w = nf.interaction_kernel(P)
    assert w[0] > 0
    assert w[N // 4] < 0 and w[N // 2] < 0


def test_step_is_deterministic_and_checks_shapes() -> None:
    a = _run(nf.new_state(P), _bump(10), 1.0).u
    b = _run(nf.new_state(P), _bump(10), 1.0).u
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="shape"):
        nf.step(nf.new_state(P), np.zeros(N + 1), 0.1, P)


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"n_neurons": 4}, "n_neurons"),
        ({"tau_s": 0}, "tau_s"),
        ({"substeps": 0}, "substeps"),
        ({"excitation_gain": -1}, "excitation_gain"),
    ],
)
def test_params_are_validated(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        nf.FieldParams(**kw)


def _w_by_hand(offset: int, p: nf.FieldParams) -> float:
    """w(z) of the kernel for an offset of ``offset`` neurons, computed term by term."""
    n, res = p.n_neurons, 360.0 / p.n_neurons
    dist = [min(k, n - k) * res for k in range(n)]
    exc = [math.exp(-(d**2) / (2 * p.excitation_sigma_deg**2)) for d in dist]
    inh = [math.exp(-(d**2) / (2 * p.inhibition_sigma_deg**2)) for d in dist]
    k = offset % n
    return (
        p.excitation_gain * exc[k] / sum(exc)
        - p.inhibition_gain * inh[k] / sum(inh)
        - p.global_inhibition / n
    )


def test_hand_set_field_gets_its_analytic_lateral_input() -> None:
    # Two active neurons (g = 0.5 and g = 1, the second saturated from u = 1.7), the rest
    # below threshold: the lateral input at x is 0.5 w(x - 10) + 1.0 w(x - 350), wrapping.
    p = nf.FieldParams(n_neurons=360, substeps=1)
    s = nf.new_state(p)
    u = np.full(p.n_neurons, -0.8)
    u[10], u[350] = 0.5, 1.7
    s.u = u.copy()
    want = np.array([0.5 * _w_by_hand(x - 10, p) + _w_by_hand(x - 350, p) for x in range(360)])
    np.testing.assert_allclose(nf.lateral(u, s, p), want, rtol=1e-9, atol=1e-12)
    # One exponential-Euler step from there: u <- s + (u - s) e^(-dt/tau), s = I + h + lateral.
    inputs = np.zeros(360)
    inputs[100] = 0.3
    nf.step(s, inputs, 0.04, p)
    drive = inputs + p.resting_level + want
    np.testing.assert_allclose(s.u, drive + (u - drive) * math.exp(-0.04 / 0.1), rtol=1e-9)
    assert _w_by_hand(0, p) > 0 > _w_by_hand(90, p)  # near excitation, far inhibition
