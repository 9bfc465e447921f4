"""The population study with the real Brain: the fast scan path, determinism, workers."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from berenson.experiments import datasets as ds
from berenson.experiments import population as pop
from berenson.experiments.population.stats import iteration_of_matching

PARAMS = pop.PopulationParams(n_robots=4, t1_per_object=5, check_per_object=2, n_points=120)


@pytest.fixture(scope="module")
def builtin() -> ds.StudyData:
    data = ds.shipped_study("builtin")
    return dataclasses.replace(data, tests=data.tests[:8])


def _strip(rows):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


def test_goal_area_shortcut_equals_full_scan(builtin):
    st, plans = pop.plan_study(builtin, PARAMS, rng=0)
    brain = st.spec.build(st.labels, np.random.default_rng(0))
    for i in plans[1].t1:
        pop._learn(brain, builtin.lab.samples[i], 0.3, pass_eps=True)
    fast = pop.goal_iterations(brain, builtin.tests, n_points=PARAMS.n_points)
    full = []
    for g in builtin.tests:
        views = ds.extract_views(ds.load_image(g.image), n_points=PARAMS.n_points, learning=False)
        names = np.array([*brain.labels, None], dtype=object)[brain.view_labels(views)]
        full.append(
            iteration_of_matching(
                views.points[:, 0],
                views.points[:, 1],
                names,
                gx=g.gx,
                gy=g.gy,
                goal=g.goal,
                tolerance=g.tolerance,
            )  # fmt: skip
        )
    assert fast == full
    assert any(v > 0 for v in fast)


def test_views_are_reproducible(builtin):
    img = ds.load_image(builtin.tests[0].image)
    a = ds.extract_views(img, n_points=200, learning=False)
    for _ in range(5):
        b = ds.extract_views(img.copy(), n_points=200, learning=False)
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_array_equal(a.views, b.views)


def test_brain_population_same_seed_same_answers_any_workers(builtin):
    a = pop.run_population(builtin, PARAMS, rng=3)
    b = pop.run_population(builtin, PARAMS, rng=3, workers=2)
    assert _strip(a.robots) == _strip(b.robots)
    assert pop._PRELOADED == {}
    # the Brain is deterministic: robots with the same history answer the same
    same = dataclasses.replace(PARAMS, shuffle_t1=False)
    out = pop.analyse(pop.run_population(builtin, same, rng=3))
    assert out["populations"]["P"]["deviation"] == 0.0
    assert 0.0 <= out["p1_same_answer_fraction"] <= 1.0


def test_p1_relearning_its_t1_images_keeps_its_answers(builtin):
    # The seed (section 6.4): a second learning in the lab only reinforces the weights, "leaving
    # their outputs identical". True of the Brain when the SAW holds every T1 view (here 6 x 5
    # images x 5 views = 150 < 500 neurons): each relearned view meets its own neuron again.
    params = dataclasses.replace(PARAMS, p1_images="t1")
    out = pop.analyse(pop.run_population(builtin, params, rng=3))
    assert out["p1_same_answer_fraction"] == 1.0
    assert out["p1_robots_unchanged"] == params.n_robots // 2
    # so P1 after T2 summarises exactly as the same robots did after T1
    assert out["before_t2"]["P1"] == out["populations"]["P1"]


def test_brain_population_on_dask(builtin, dask_cluster):
    _, client = dask_cluster
    serial = pop.run_population(builtin, PARAMS, rng=5)
    res = pop.run_population(builtin, PARAMS, rng=5, scheduler=client)
    assert _strip(res.robots) == _strip(serial.robots)


def test_benchmark_quick_runs():
    from berenson.bench import all_benchmarks

    figures = all_benchmarks()["population"](True)
    assert figures["robots"] == 4 and figures["local_2proc_s"] > 0
    assert "dask_speedup_1_to_2" in figures or figures.get("dask") == "not installed"
    if "dask_speedup_1_to_2" in figures:  # wall-clock ratios are judged by the benchmark
        assert isinstance(figures["timing_plausible"], bool)


def test_population_robots_associate_once_full_unless_told() -> None:
    from berenson.experiments.population import POPULATION_SAW, make_brain
    from berenson.neural.saw import SAWParams

    rng = np.random.default_rng(0)
    robot = make_brain(labels=("positive", "negative"), rng=rng)
    assert robot.saw.params == POPULATION_SAW
    assert POPULATION_SAW.when_full == "associate" and POPULATION_SAW.n_max == 500
    other = make_brain(labels=("positive", "negative"), rng=rng, saw=SAWParams(when_full="adapt"))
    assert other.saw.params.when_full == "adapt"
