"""Where channel: centre votes, integration, normalisation, competition, OM vs NM."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.brain.where import (
    STEPS,
    WhereParams,
    canonical_model,
    centre_index,
    compete,
    decide,
    decide_joint,
    fields,
    integrate,
    normalise,
    position_in_row,
    what_label,
)
from berenson.neural.population_code import bump

M = 60


def _params(a: float, sigma: float = 2.0, circular: bool = True) -> WhereParams:
    return WhereParams(m_x=M, sigma=sigma, normalisation_a=a, circular=circular)


def test_centre_index_known_answers():
    ref = (M - 1) / 2.0  # 29.5: the image-centre index
    # a view now at 35 that was learned at 30 (5 right of centre... of its learned spot)
    np.testing.assert_allclose(centre_index(np.array([35.0]), np.array([30]), M), [ref + 5])
    np.testing.assert_allclose(centre_index(np.array([30.0]), np.array([30]), M), [ref])


def test_centre_index_wraps_when_circular_and_is_nan_otherwise():
    c = centre_index(np.array([5.0, 58.0]), np.array([50, 2]), M)
    np.testing.assert_allclose(c, [np.mod(29.5 + 5 - 50, M), np.mod(29.5 + 58 - 2, M)])
    np.testing.assert_allclose(c, [44.5, 25.5])
    flat = centre_index(np.array([5.0, 58.0, 30.0]), np.array([50, 2, 29]), M, circular=False)
    assert np.isnan(flat[0]) and np.isnan(flat[1]) and flat[2] == pytest.approx(30.5)


def test_integrate_known_answer():
    centres = np.array([10.0, 40.0, 40.0])
    values = np.array([[1.0, 0.0], [0.0, 0.5], [0.2, 0.5]])
    pvi, support = integrate(centres, values, M, 2.0)
    g10, g40 = bump(10.0, M, 2.0, circular=True), bump(40.0, M, 2.0, circular=True)
    np.testing.assert_allclose(pvi[0], g10 + 0.2 * g40)
    np.testing.assert_allclose(pvi[1], 1.0 * g40)
    np.testing.assert_allclose(support, g10 + 2 * g40)


def test_integrate_ignores_nan_votes():
    pvi, support = integrate(np.array([np.nan, 20.0]), np.array([[5.0], [1.0]]), M, 2.0)
    np.testing.assert_allclose(pvi[0], bump(20.0, M, 2.0, circular=True))
    np.testing.assert_allclose(support, bump(20.0, M, 2.0, circular=True))


def test_normalise_known_answer_and_zero_denominator():
    pvi = np.array([[2.0, 0.0, 1.0]])
    support = np.array([4.0, 0.0, 1.0])
    np.testing.assert_allclose(normalise(pvi, support, 1.0), [[0.4, 0.0, 0.5]])
    np.testing.assert_allclose(normalise(pvi, support, 0.0), [[0.5, 0.0, 1.0]])  # 0/0 -> 0


@pytest.mark.parametrize("a", [0.0, 0.5, 2.0, 5.0])
def test_lone_vote_versus_cluster(a):
    """Normalised field: a lone vote scores 1/(1+A), a cluster of 3 agreeing views 3/(3+A)."""
    centres = np.array([10.0, 40.0, 40.0, 40.0])
    values = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0]])
    pvi, support = integrate(centres, values, M, 2.0)
    npvi = normalise(pvi, support, a)
    assert npvi[0, 10] == pytest.approx(1.0 / (1.0 + a), abs=1e-12)
    assert npvi[1, 40] == pytest.approx(3.0 / (3.0 + a), abs=1e-12)
    res = decide(centres, values, M, _params(a), "nm")
    if a == 0.0:  # with no A the lone vote is as strong as the cluster (the MODEL's warning)
        assert res.activity == pytest.approx(1.0)
        assert res.competition[0, 10] == pytest.approx(res.competition[1, 40])
    else:
        assert (res.label_index, res.position_index) == (1, 40)
        assert res.activity == pytest.approx(3.0 / (3.0 + a), abs=1e-12)


def test_compete_known_answer_and_ties():
    f = np.array([[1.0, 2.0, 0.0], [1.0, 0.5, 0.0], [0.2, 0.1, 0.0]])
    c = compete(f)
    np.testing.assert_allclose(c[:, 0], [0.0, 0.0, -0.8])  # tie for the max: both zero
    np.testing.assert_allclose(c[:, 1], [1.5, -1.5, -1.9])
    np.testing.assert_allclose(c[:, 2], [0.0, 0.0, 0.0])


def test_compete_single_value_is_identity():
    f = np.array([[0.3, 0.7]])
    np.testing.assert_array_equal(compete(f), f)


def test_compete_matches_definition_on_random_fields():
    f = np.random.default_rng(0).random((4, 30))
    expected = np.stack([f[e] - np.delete(f, e, axis=0).max(axis=0) for e in range(4)])
    np.testing.assert_allclose(compete(f), expected)


def _fig6():
    """The seeds' Fig. 6: a pentagon (5 views, centred at 15) seen with a negative value,
    whose views generalise ambiguously (they also carry some positive value), and a triangle
    (3 views, centred at 45) with a clear positive value. Values: (positive, negative)."""
    centres = np.array([15.0] * 5 + [45.0] * 3)
    values = np.array([[0.3, 0.9]] * 5 + [[1.0, 0.0]] * 3)
    return centres, values


@pytest.mark.parametrize("a", [0.5, 2.0])
def test_fig6_om_and_nm_winners_differ(a):
    centres, values = _fig6()
    om = decide(centres, values, M, _params(a), "om")
    nm = decide(centres, values, M, _params(a), "nm")
    # OM: the plain sum of 5 bubbles beats 3 bubbles: the negative pentagon wins (4.5 > 3)
    assert (om.label_index, om.position_index) == (1, 15)
    assert om.activity == pytest.approx(4.5, abs=1e-9)
    np.testing.assert_array_equal(om.competition, om.pvi)
    # NM: normalised and in competition, the pentagon's mixed votes cancel:
    # C_neg(15) = (4.5 - 1.5) / (5 + A) < C_pos(45) = 3 / (3 + A)
    assert (nm.label_index, nm.position_index) == (0, 45)
    assert nm.activity == pytest.approx(3.0 / (3.0 + a), abs=1e-9)
    assert nm.competition[1, 15] == pytest.approx(3.0 / (5.0 + a), abs=1e-9)


def test_decide_without_votes():
    res = decide(np.array([np.nan, np.nan]), np.zeros((2, 3)), M, _params(1.0), "nm")
    assert res.label_index == -1 and res.position_index == -1 and res.activity == 0.0
    res = decide(np.zeros(0), np.zeros((0, 3)), M, _params(1.0), "om")
    assert res.label_index == -1


def test_decide_wraps_votes_around_the_border():
    """Circular fields: votes at 59.6 and 0.4 add up across the edge (both 0.4 from neuron 0)."""
    centres = np.array([59.6, 0.4])
    values = np.ones((2, 1))
    res = decide(centres, values, M, _params(1.0), "om")
    assert res.position_index == 0
    assert res.activity == pytest.approx(2 * np.exp(-(0.4**2) / 8), rel=1e-9)
    flat = decide(centres, values, M, _params(1.0, circular=False), "om")
    assert flat.activity == pytest.approx(np.exp(-(0.4**2) / 8), rel=1e-9)


MY = 45


def _joint_params(a: float) -> WhereParams:
    return WhereParams(m_x=M, m_y=MY, sigma=2.0, normalisation_a=a, field="joint")


@pytest.mark.parametrize("a", [0.5, 2.0])
def test_fig6_joint_field(a):
    """The same example on the 2-D field: pentagon at (15, 10), triangle at (45, 30)."""
    cx, values = _fig6()
    cy = np.where(cx == 15.0, 10.0, 30.0)
    om = decide_joint(cx, cy, values, M, MY, _joint_params(a), "om")
    nm = decide_joint(cx, cy, values, M, MY, _joint_params(a), "nm")
    assert (om.label_index, om.position_index) == (1, (15, 10))
    assert om.activity == pytest.approx(4.5, abs=1e-9)
    assert (nm.label_index, nm.position_index) == (0, (45, 30))
    assert nm.activity == pytest.approx(3.0 / (3.0 + a), abs=1e-9)
    assert nm.competition[1, 10, 15] == pytest.approx(3.0 / (5.0 + a), abs=1e-9)
    assert om.pvi.shape == nm.competition.shape == (2, MY, M)


def test_joint_field_keeps_heights_apart():
    """Same column, two heights: a negative cluster low, a positive pair high. The joint
    field finds the positive pair where it is; its separable y field also sees the others."""
    cx = np.array([20.0] * 5)
    cy = np.array([5.0, 5.0, 35.0, 35.0, 35.0])
    values = np.array([[1.0, 0.0]] * 2 + [[0.0, 1.0]] * 3)
    res = decide_joint(cx, cy, values, M, MY, _joint_params(1.0), "nm")
    assert (res.label_index, res.position_index) == (1, (20, 35))
    assert res.activity == pytest.approx(3.0 / 4.0, abs=1e-9)
    assert res.competition[0, 5, 20] == pytest.approx(2.0 / 3.0, abs=1e-9)


def test_joint_without_votes():
    res = decide_joint(
        np.array([np.nan]), np.array([3.0]), np.ones((1, 2)), M, MY, _joint_params(1.0)
    )
    assert res.label_index == -1 and res.position_index == (-1, -1) and res.activity == 0.0


@pytest.mark.parametrize("kw,field", [({"m_x": 1}, "m_x"), ({"sigma": 0.0}, "sigma"),
                                      ({"normalisation_a": -1.0}, "normalisation_a"),
                                      ({"field": "both"}, "field")])  # fmt: skip
def test_params_validated(kw, field):
    with pytest.raises(ValueError, match=field):
        WhereParams(**kw)


def test_seed_defaults():
    assert WhereParams().m_x == 60


# --- the seeds' readout: what label, each ablation step's peak in the label's row ----------

POS, NEG, NEU = 0, 1, 2
A_DEFAULT = WhereParams().normalisation_a  # 20


def _cluster(x: float, n: int, value: tuple[float, float, float]) -> tuple:
    """``n`` views voting near ``x`` with the value vector ``value`` (positive, negative,
    neutral) and what activity 0.9."""
    c = x + np.linspace(-0.3, 0.3, n)
    return c, np.full(n, 0.9), np.tile(np.asarray(value, float), (n, 1))


def _votes(*clusters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    c, w, v = zip(*clusters, strict=True)
    return np.concatenate(c), np.concatenate(w), np.concatenate(v)


def _peaks(c, w, v, label=None) -> dict[str, int]:
    f = fields(c, w, v, M, _params(A_DEFAULT))
    e = what_label(v, np.ones(len(c), bool)) if label is None else label
    return {m: position_in_row(f, m, e)[0] for m in STEPS}


def test_fig6_pi_follows_the_bigger_unvalued_cluster_nm_the_labelled_object():
    """Five generalised clutter views (recognised, barely valued) beside a positive object
    with three: the label is positive (summed OEV), PI goes to the bigger cluster, every
    value-modulated step to the object."""
    c, w, v = _votes(_cluster(15, 5, (0.0, 0.0, 0.02)), _cluster(45, 3, (0.3, 0.0, 0.0)))
    assert what_label(v, np.ones(len(c), bool)) == POS
    peaks = _peaks(c, w, v)
    assert peaks["pi"] == 15
    assert peaks["pvi"] == peaks["npvi"] == peaks["nm"] == 45


def test_fig6_negative_pentagon_beside_positive_triangle():
    """The seeds' Fig. 6: a negative pentagon seen through five views beside a positive
    triangle seen through three. Summed OEV says negative (the pentagon); in the positive
    row NM finds the triangle while PI, blind to value, stays on the pentagon."""
    c, w, v = _votes(_cluster(15, 5, (0.0, 0.3, 0.0)), _cluster(45, 3, (0.3, 0.0, 0.0)))
    assert what_label(v, np.ones(len(c), bool)) == NEG
    assert _peaks(c, w, v)["nm"] == 15
    in_positive = _peaks(c, w, v, label=POS)
    assert in_positive["pi"] == 15 and in_positive["nm"] == 45


def test_normalisation_turns_many_weak_votes_into_a_small_share():
    """A wall taught neutral (eight views, a trace of positive) against a positive object
    (three views): PVI's positive row sums the wall's traces and goes there; NPVI weighs the
    share of the votes at x that are positive and goes to the object."""
    c, w, v = _votes(_cluster(15, 8, (0.1, 0.0, 0.3)), _cluster(45, 3, (0.25, 0.0, 0.0)))
    peaks = _peaks(c, w, v, label=POS)
    assert peaks["pvi"] == 15
    assert peaks["npvi"] == peaks["nm"] == 45


def test_a_view_with_two_values_dissociates():
    """Five views taught both positive and negative (their OEV spreads) against three
    positive views: the label is positive, PVI and NPVI go to the two-valued cluster,
    competition cancels it (C = NPVI_pos - NPVI_neg = 0 there) and NM goes to the object."""
    c, w, v = _votes(_cluster(15, 5, (0.3, 0.3, 0.0)), _cluster(45, 3, (0.3, 0.0, 0.0)))
    assert what_label(v, np.ones(len(c), bool)) == POS
    peaks = _peaks(c, w, v)
    assert peaks["pi"] == peaks["pvi"] == peaks["npvi"] == 15
    assert peaks["nm"] == 45
    f = fields(c, w, v, M, _params(A_DEFAULT))
    assert f.competition[POS, 15] == pytest.approx(0.0, abs=1e-12)


def test_fields_match_the_equations():
    rng = np.random.default_rng(3)
    c = rng.uniform(0, M, 7)
    w = rng.uniform(0.78, 1.0, 7)
    v = rng.uniform(0, 0.4, (7, 3))
    f = fields(c, w, v, M, _params(5.0))
    g = bump(c, M, 2.0, circular=True)
    np.testing.assert_allclose(f.pi, (w[:, None] * g).sum(axis=0))
    np.testing.assert_allclose(f.pvi, v.T @ g)
    np.testing.assert_allclose(f.npvi, (v.T @ g) / (g.sum(axis=0) + 5.0))
    np.testing.assert_allclose(f.competition, compete(f.npvi))
    # the where-winner readout of the first implementation reads the same fields
    nm = decide(c, v, M, _params(5.0), "nm")
    np.testing.assert_allclose(nm.competition, f.competition)
    np.testing.assert_allclose(decide(c, v, M, _params(5.0), "om").competition, f.pvi)


def test_no_recognised_view_gives_no_label_and_no_position():
    f = fields(np.array([np.nan]), np.zeros(1), np.zeros((1, 3)), M, _params(1.0))
    assert what_label(np.zeros((1, 3)), np.zeros(1, bool)) == -1
    assert position_in_row(f, "nm", -1) is None and position_in_row(f, "pi", 0) is None


def test_model_names():
    assert canonical_model("om") == "pi" and canonical_model("nm") == "nm"
    with pytest.raises(ValueError, match="model"):
        canonical_model("xm")


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 12),
    st.integers(0, 2**31 - 1),
    st.floats(0.1, 10.0),
)
def test_readout_invariants(k: int, seed: int, scale: float) -> None:
    """PI ignores the values; every step's peak is unchanged when all values are scaled by
    one positive factor (each field is positively homogeneous in the values)."""
    rng = np.random.default_rng(seed)
    c = rng.uniform(0, M, k)
    w = rng.uniform(0.78, 1.0, k)
    v = rng.uniform(0, 0.4, (k, 3))
    p = _params(A_DEFAULT)
    f = fields(c, w, v, M, p)
    g = fields(c, w, scale * v, M, p)
    h = fields(c, w, v[:, ::-1], M, p)
    e = what_label(v, np.ones(k, bool))
    assert what_label(scale * v, np.ones(k, bool)) == e
    np.testing.assert_allclose(h.pi, f.pi)
    for m in STEPS:
        np.testing.assert_allclose(g.field(m), f.field(m) * (1.0 if m == "pi" else scale),
                                   rtol=1e-9, atol=1e-12)  # fmt: skip


@pytest.mark.parametrize("circular", [True, False])
def test_vote_table_gives_the_computed_bits(circular: bool) -> None:
    """Table lookup = the centre and bump computed from the pixel and learned index, bit for
    bit (every pixel, every learned index), NaN rows off the field without Circ."""
    from berenson.brain.where import VoteTable
    from berenson.neural.population_code import PopulationCode

    m, width = 12, 40
    table = VoteTable(m, float(width), width, 1.5, circular)
    code = PopulationCode(m, float(width), 1.5)
    x = np.repeat(np.arange(width), m)
    lx = np.tile(np.arange(m), width)
    c = centre_index(code.to_index(x.astype(float)), lx, m, circular=circular)
    got_c, got_b = table.lookup(x, lx)
    np.testing.assert_array_equal(got_c, c)
    ok = ~np.isnan(c)
    assert ok.all() == circular
    np.testing.assert_array_equal(got_b[ok], bump(c[ok], m, 1.5, circular=circular))
    assert np.isnan(got_b[~ok]).all()


def test_vote_table_pixels_refuses_what_is_not_an_integer_pixel() -> None:
    from berenson.brain.where import vote_table

    t = vote_table(M, 320.0, 320, 1.5, True)
    assert t is vote_table(M, 320.0, 320, 1.5, True)  # shared
    np.testing.assert_array_equal(t.pixels(np.array([0.0, 5.0, 319.0])), [0, 5, 319])
    for bad in ([0.5], [-1.0], [320.0], [np.nan]):
        assert t.pixels(np.array(bad)) is None
    assert t.pixels(np.zeros(0)) is not None


def test_fields_from_looked_up_bumps_equal_computed_ones() -> None:
    from berenson.brain.where import vote_table

    rng = np.random.default_rng(8)
    t = vote_table(M, 320.0, 320, 1.5, True)
    x, lx = rng.integers(0, 320, 9), rng.integers(0, M, 9)
    c, g = t.lookup(x, lx)
    c[[2, 5]] = np.nan  # views without a vote
    w, v = rng.uniform(0.78, 1.0, 9), rng.uniform(0, 0.4, (9, 4))
    p = WhereParams(m_x=M, sigma=1.5)
    a, b = fields(c, w, v, M, p), fields(c, w, v, M, p, bumps=g)
    for name in ("pi", "pvi", "npvi", "competition"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_vote_table_known_answer() -> None:
    """A view seen at pixel 160 (index 29.5 of 60 over 320 px) learned at index 30 votes for
    centre 29.5 + 29.5 - 30 = 29 with a bump of peak 1 there; at 0 it wraps around."""
    from berenson.brain.where import vote_table

    t = vote_table(M, 320.0, 320, 1.5, True)
    c, g = t.lookup(np.array([160, 0]), np.array([30, 30]))
    assert c[0] == 29.0 and c[1] == pytest.approx(np.mod(29.5 - 0.5 - 30, M))
    assert g[0, 29] == 1.0 and g[0, 28] == g[0, 30] == pytest.approx(np.exp(-1 / 4.5))
    assert g[1].argmax() == 59 and g[1, 0] == pytest.approx(np.exp(-1 / 4.5))
