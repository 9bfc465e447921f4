"""The population protocol: its validation and each robot's drawn history."""

from __future__ import annotations

import pytest

from _population import SMALL, STANDIN
from berenson.errors import BerensonError
from berenson.experiments import population as pop


def test_params_validation_names_the_field():
    with pytest.raises(ValueError, match="n_robots"):
        pop.PopulationParams(n_robots=3)
    with pytest.raises(ValueError, match="eps1_t2"):
        pop.PopulationParams(eps1_t2=0)
    with pytest.raises(ValueError, match="n_points"):
        pop.PopulationParams(n_points=0)
    with pytest.raises(ValueError, match="p1_images"):
        pop.PopulationParams(p1_images="old")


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


def test_too_few_lab_images_for_p1_is_clear(study):
    params = pop.PopulationParams(n_robots=2, t1_per_object=10, check_per_object=2)
    with pytest.raises(BerensonError, match="P1"):
        pop.plan_study(study, params, spec=STANDIN, rng=0)
