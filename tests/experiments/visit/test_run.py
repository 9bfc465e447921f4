"""The closed loop: teaching then visiting, metrics, determinism, the SSC-32 fallback."""

from __future__ import annotations

import math

import numpy as np
import pytest

from berenson.experiments.visit import run as V

FAST = V.VisitParams(
    visit_s=12.0,
    vision_hz=5.0,
    teach_distances_m=(2.0,),
    teach_offsets_m=(0.0,),
    neutral_views=4,
    snapshots=2,
)


@pytest.fixture(scope="module")
def museum():
    from berenson.world.museum import default_museum

    return default_museum()


@pytest.fixture(scope="module")
def result(museum):
    return V.run_visit(FAST, museum=museum, rng=5)


def test_visit_runs_and_reports_the_metrics(result) -> None:
    s = result.summary
    for key in (
        "approach_ratio",
        "expression_agreement",
        "collisions",
        "distance_m",
        "time_near_s",
    ):
        assert key in s
    assert s["collisions"] == 0
    assert s["distance_m"] > 0.5
    assert s["approach_ratio"] > 0
    assert set(s["time_near_s"]) == {a.id for a in result.museum.artworks}
    assert set(result.taught.values()) <= {"positive", "negative"}
    assert len(result.snapshots) == 2
    assert result.timeline["activity"].shape[1] == 72
    assert s["head"] == "simulated"
    # the face's doubt is measured even when it is not shown
    assert s["show_doubt"] is False and 0 <= s["doubt_frames"] <= s["agreement_frames"]
    if s["agreement_frames"] > s["doubt_frames"]:
        assert 0.0 <= s["expression_agreement_clear"] <= 1.0
    # issue 13: rooms, neutral time, the ratio's meaning, the simulated visitors
    assert s["rooms"] == ["west", "hall", "east"] and s["rooms_reached"] == ["west"]
    assert s["rooms_reached_share"] == pytest.approx(1 / 3)
    assert s["time_near_neutral_s"] >= 0 and "1.0 = no preference" in s["approach_ratio_definition"]
    rd = s["readability"]
    assert rd["params"]["n_observers"] == 20 and len(rd["positions_m"]) == 20
    assert set(rd["per_object"]) == set(s["time_near_s"])
    assert (
        rd["right"] <= rd["observations"] == sum(d["mentioned"] for d in rd["per_object"].values())
    )
    assert s["brain_model"] == "nm" and s["habituation"] is True
    assert {"x_m", "y_m"} <= set(result.timeline)
    np.testing.assert_allclose(result.timeline["x_m"][0], result.museum.start.x_m)


def test_rooms_reached_in_order(museum) -> None:
    path = np.array([[30.0, 5.0], [3.0, 3.0], [3.0, 4.0]])
    assert V.rooms_reached(museum, path) == ["west", "east"]
    assert V.rooms_reached(museum, np.zeros((0, 2))) == []


def test_same_seed_same_visit(museum, result) -> None:
    again = V.run_visit(FAST, museum=museum, rng=5)
    for k in (
        "approach_ratio",
        "distance_m",
        "collisions",
        "expression_agreement",
        "time_near_s",
        "learned",
    ):
        assert again.summary[k] == result.summary[k]
    np.testing.assert_array_equal(again.trajectory, result.trajectory)


def test_missing_head_port_falls_back(museum, tmp_path) -> None:
    msgs: list[str] = []
    p = V.VisitParams(
        visit_s=1.0,
        vision_hz=5.0,
        teach_distances_m=(2.0,),
        teach_offsets_m=(0.0,),
        neutral_views=0,
        snapshots=0,
    )
    r = V.run_visit(p, museum=museum, rng=1, head_port=str(tmp_path / "ttyUSB9"), warn=msgs.append)
    assert r.summary["head"] == "simulated"
    assert len(msgs) == 1 and "ttyUSB9" in msgs[0]


def test_facing_near_geometry(museum) -> None:
    a = museum.artworks[0]
    pose = a.viewing_pose(1.5)
    assert a.id in V._facing_near(museum, pose, 2.0)
    assert a.id not in V._facing_near(museum, pose, 1.0)
    turned = type(pose)(pose.x_m, pose.y_m, pose.theta_rad + math.pi)
    assert a.id not in V._facing_near(museum, turned, 2.0)


def test_teaching_poses_centre_the_artwork(museum) -> None:
    from berenson.world.camera import get_camera

    a = museum.artworks[3]
    poses = V._teaching_poses(museum, a, V.VisitParams())
    assert poses
    cam = get_camera(museum)
    truth = [t for t in cam.frame(poses[0]).truth if t.artwork_id == a.id]
    assert truth and abs(truth[0].centre_px[0] - 160) < 40


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"visit_s": 0}, "visit_s"),
        ({"fill_fraction": 1.5}, "fill_fraction"),
        ({"teach_distances_m": ()}, "teach_distances_m"),
        ({"brain_model": "xm"}, "brain_model"),
        ({"neutral_views_at": "walls"}, "neutral_views_at"),
        ({"far_teach_distances_m": (0.3,)}, "far_teach_distances_m"),
        ({"far_teach_distances_m": (float("nan"),)}, "far_teach_distances_m"),
    ],
)
def test_params_validated(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        V.VisitParams(**kw)


class _Recorder:
    """A stand-in brain that records what it is taught."""

    def __init__(self) -> None:
        self.taught: list[tuple[str, int]] = []

    def learn(self, image, label, centre=None) -> None:
        self.taught.append((label, hash(np.asarray(image).tobytes())))


def test_neutral_views_do_not_follow_the_route(museum) -> None:
    from dataclasses import replace

    from berenson.world.geometry import points_in_polygon

    other = replace(museum, route=museum.route[::-1] + 0.5, _cache={})
    judged = {a.id: "positive" for a in museum.artworks[:2]}
    taught = {}
    for at in ("rooms", "route"):
        p = replace(FAST, neutral_views=6, neutral_views_at=at, far_teach_distances_m=())
        for name, m in (("default", museum), ("other", other)):
            rec = _Recorder()
            V.teach(rec, m, judged, p, rng=3)
            assert [lab for lab, _ in rec.taught].count("neutral") == 6
            taught[at, name] = rec.taught
    assert taught["rooms", "default"] == taught["rooms", "other"]  # route-free since issue 13
    assert taught["route", "default"] != taught["route", "other"]  # before: drawn near waypoints
    rooms = V.neutral_view_places(museum, "rooms")
    g = np.random.default_rng(0)
    for k in range(9):  # each room in turn
        x, y = V._neutral_view_place(rooms, k, "rooms", g)
        assert points_in_polygon(np.array([[x, y]]), museum.rooms[k % 3].polygon)[0]


def test_report_files(result, tmp_path) -> None:
    import json

    from berenson.experiments.visit.report import write_report

    files = write_report(result, tmp_path / "rep")
    for p in files.values():
        assert p.exists() and p.stat().st_size > 0
    summary = json.loads(files["summary"].read_text())
    assert summary["collisions"] == 0
    html = files["html"].read_text()
    assert "map.png" in html and "timeline.png" in html and "snapshot_0.png" in html
    # tables in words, not the JSON keys; Table V beside the seeds'
    assert "approach ratio" in html and "approach_ratio" not in html
    assert "rooms reached" in html and "mentioned 1-2 times" in html and "0.57" in html
    assert files["map"].read_bytes()[:4] == b"\x89PNG"
    # the timeline the observers watch, again from the CSV: the same marks
    import csv

    from berenson.experiments.visit.observers import observe, observe_visit

    rows = list(csv.DictReader(files["timeline_csv"].read_text().splitlines()))
    assert len(rows) == len(result.timeline["t_s"]) and rows[0]["expression"] in (
        "neutral",
        "joy",
        "sadness",
        "surprise",
    )
    col = {
        k: np.array([r[k] for r in rows])
        for k in ("t_s", "x_m", "y_m", "heading_rad", "expression")
    }
    again = observe(result.museum, result.taught, t_s=col["t_s"].astype(float),
                    xy_m=np.stack([col["x_m"], col["y_m"]], 1).astype(float),
                    theta_rad=col["heading_rad"].astype(float), expression=col["expression"], rng=1)  # fmt: skip
    assert [o.artwork_id for o in again.observations] == [
        o.artwork_id for o in observe_visit(result, rng=1).observations
    ]


def test_map_stays_legible_on_a_large_museum(museum, tmp_path) -> None:
    from berenson.experiments.visit.tables import map_figure

    small = map_figure(museum, trajectory=None, learned={}, taught={})
    big_plan = type(museum)(**{**museum.__dict__, "outline": museum.outline * 5, "_cache": {}})
    big = map_figure(big_plan, trajectory=None, learned={}, taught={})
    # the figure keeps its size, so the labels keep their point size at any museum size
    assert tuple(big.get_size_inches()) == tuple(small.get_size_inches())
    ax = big.axes[0]
    assert ax.get_legend() is not None and any(
        t.get_text() == "start" for t in ax.get_legend().texts
    )
    names = {t.get_text() for t in ax.texts}
    assert {a.name for a in museum.artworks} <= names and "west" in names
    assert min(t.get_fontsize() for t in ax.texts) >= 7


def _scenario(
    museum, value: str, *, explore: bool = False, dist_m: float = 4.0, turn_deg: float = 20.0
):
    """The robot ``dist_m`` from one taught artwork, seeing it ``turn_deg`` to the right."""
    from dataclasses import replace

    from berenson.body.robot import Pose
    from berenson.motor.controller import MotorParams

    a = museum.artworks[3]
    vp = a.viewing_pose(dist_m)
    start = Pose(vp.x_m, vp.y_m, vp.theta_rad + math.radians(turn_deg))
    motor = replace(MotorParams(), use_route=False, use_exploration=explore)
    p = V.VisitParams(
        visit_s=15.0,
        vision_hz=5.0,
        teach_offsets_m=(0.0,),
        neutral_views=6,
        snapshots=0,
        motor=motor,
    )
    r = V.run_visit(p, museum=museum, rng=2, start=start, judgements={a.id: value})
    end = r.trajectory[-1]
    d = a.centre_xy - end[:2]
    bearing = (math.atan2(d[1], d[0]) - end[2] + math.pi) % (2 * math.pi) - math.pi
    return r, float(np.hypot(*d)), math.degrees(bearing)


def test_liked_artwork_is_approached(museum) -> None:
    r, dist, bearing = _scenario(museum, "positive")
    assert dist < 3.0 and abs(bearing) < 20  # went to it and faces it
    assert r.summary["collisions"] == 0
    assert r.summary["expressions_shown"]["joy"] > 0
    # Control: the same start with a neutral artwork drives straight past it.
    _, dist_n, bearing_n = _scenario(museum, "neutral")
    assert abs(bearing_n) > 45 or dist_n > 3.5


def test_disliked_artwork_is_turned_from(museum) -> None:
    aid = museum.artworks[3].id
    r, dist, _ = _scenario(museum, "negative", explore=True, turn_deg=0.0)
    assert r.summary["time_near_s"][aid] == 0.0 and dist > 4.0  # turned away from it
    # Control: heading straight at a neutral artwork, the same robot walks up to it.
    r_n, dist_n, _ = _scenario(museum, "neutral", explore=True, turn_deg=0.0)
    assert r_n.summary["time_near_s"][aid] > 0.0 and dist_n < 2.0


def test_summarise_visits_pools_frames_and_seconds() -> None:
    from berenson.experiments.visit.run import SEED_COLUMNS, summarise_visits

    def readability(few_right: int, few_obs: int, often_right: int, often_obs: int) -> dict:
        def row(r: int, o: int) -> dict:
            return {"objects": 1 if o else 0, "right": r, "observations": o,
                    "rate": r / o if o else None}  # fmt: skip

        return {"observations": few_obs + often_obs, "right": few_right + often_right,
                "table5": {"few": row(few_right, few_obs), "often": row(often_right, often_obs)}}  # fmt: skip

    base = {k: 0 for k in SEED_COLUMNS[1:]} | {"rooms_reached_share": 1.0}
    a = {**base, "approach_ratio": 11.0, "time_near_liked_s": 10.0, "time_near_disliked_s": 0.0,
         "expression_agreement": 0.9, "agreement_frames": 100, "collisions": 0, "distance_m": 5.0}  # fmt: skip
    b = {**base, "approach_ratio": 1.0, "time_near_liked_s": 0.0, "time_near_disliked_s": 0.0,
         "expression_agreement": 0.0, "agreement_frames": 10, "collisions": 1, "distance_m": 2.0}  # fmt: skip
    c = {**base, "approach_ratio": 0.5, "time_near_liked_s": 1.0, "time_near_disliked_s": 3.0,
         "expression_agreement": None, "agreement_frames": 0, "collisions": 0, "distance_m": 1.0}  # fmt: skip
    a["readability"], b["readability"] = readability(1, 2, 5, 6), readability(0, 1, 3, 3)
    c["readability"], c["rooms_reached_share"] = readability(0, 0, 0, 0), 1 / 3
    agg = summarise_visits([a, b, c], [7, 8, 9])
    assert agg["visits_reaching_every_room"] == 2
    assert agg["observations"] == 12 and agg["observations_right"] == 9
    few, often = agg["table5"]["few"], agg["table5"]["often"]
    assert (few["objects"], few["right"], few["observations"]) == (2, 1, 3)
    assert few["rate"] == pytest.approx(1 / 3) and few["visits"] == 2
    assert few["rate_mean"] == pytest.approx(0.25) and few["rate_min"] == 0.0
    assert often["rate"] == pytest.approx(8 / 9) and often["rate_max"] == 1.0
    assert agg["expression_agreement_pooled"] == pytest.approx(90 / 110)
    assert agg["agreement_frames"] == 110
    assert agg["approach_ratio_pooled"] == pytest.approx((11.0 + 1) / (3.0 + 1))
    assert agg["approach_ratio_median"] == 1.0 and agg["approach_ratio_min"] == 0.5
    assert agg["seeds_with_approach_ratio_above_1"] == 1
    assert agg["collisions"] == 1 and agg["distance_m"] == 8.0
    assert [r["seed"] for r in agg["per_seed"]] == [7, 8, 9]
    # only a meets every aim: b collides (and its face and ratio miss), c misses rooms
    assert [r["meets_every_aim"] for r in agg["per_seed"]] == [True, False, False]
    assert agg["visits_meeting_every_aim"] == 1 and agg["every_aim_rate"] == pytest.approx(1 / 3)
    lo, hi = agg["every_aim_rate_ci95"]
    assert 0 < lo < 1 / 3 < hi < 1
    with pytest.raises(ValueError):
        summarise_visits([a], [1, 2])


def test_meets_every_aim_at_the_aims_edges() -> None:
    from berenson.experiments.visit.run import meets_every_aim

    ok = {"rooms_reached_share": 1.0, "collisions": 0, "approach_ratio": 2.0,
          "expression_agreement": 0.8}  # fmt: skip
    assert meets_every_aim(ok)  # the aims are inclusive
    for k, v in (("rooms_reached_share", 2 / 3), ("collisions", 1), ("approach_ratio", 1.99),
                 ("expression_agreement", 0.79), ("expression_agreement", None)):  # fmt: skip
        assert not meets_every_aim(ok | {k: v}), k


def test_wilson_interval_known_answers() -> None:
    from berenson.experiments.visit.run import wilson_interval

    z2 = 1.959964**2
    # analytic ends: 0 of n -> [0, z^2 / (n + z^2)]; n of n -> [n / (n + z^2), 1]
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(z2 / (10 + z2))
    lo, hi = wilson_interval(16, 16)
    assert lo == pytest.approx(16 / (16 + z2)) and hi == pytest.approx(1.0)
    # half of n: symmetric about 1/2, half-width z sqrt(n/4 + z^2/4) / (n + z^2)
    lo, hi = wilson_interval(16, 32)
    half = 1.959964 * math.sqrt(32 / 4 + z2 / 4) / (32 + z2)
    assert (lo, hi) == (pytest.approx(0.5 - half), pytest.approx(0.5 + half))
    for k, n in ((-1, 4), (5, 4), (0, 0)):
        with pytest.raises(ValueError):
            wilson_interval(k, n)
