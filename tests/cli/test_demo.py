"""``berenson demo`` end to end, and its bad inputs."""

from __future__ import annotations

import json

from berenson.cli import main


def test_demo_writes_report(tmp_path, capsys) -> None:
    # One run also covers a working SSC-32 port (pyserial's loop:// URL): the summary says so.
    out = tmp_path / "demo"
    rc = main(["demo", "--minutes", "0.15", "--seed", "3", "--vision-hz", "5", "--quiet", "--head-port", "loop://", "--out", str(out)])  # fmt: skip
    assert rc == 0
    cap = capsys.readouterr()
    assert "approach ratio" in cap.out and "collisions" in cap.out
    s = json.loads((out / "summary.json").read_text())
    assert s["head"] == "SSC-32 on loop://"
    for key in (
        "approach_ratio",
        "expression_agreement",
        "collisions",
        "distance_m",
        "time_near_s",
    ):
        assert key in s
    assert (
        (out / "index.html").exists()
        and (out / "map.png").exists()
        and (out / "timeline.png").exists()
    )


def test_demo_bad_minutes(tmp_path, capsys) -> None:
    assert main(["demo", "--minutes", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--minutes" in err and err.count("\n") == 1


def test_demo_missing_museum_file(tmp_path, capsys) -> None:
    assert main(["demo", "--museum", str(tmp_path / "nope.yaml"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "nope.yaml" in err and "Traceback" not in err


def test_demo_repeat_pools_the_seeds(tmp_path, capsys) -> None:
    out = tmp_path / "many"
    rc = main(["demo", "--minutes", "0.1", "--seed", "4", "--repeat", "2", "--vision-hz", "5", "--quiet", "--out", str(out)])  # fmt: skip
    assert rc == 0
    printed = capsys.readouterr().out
    assert "seed 4:" in printed and "seed 5:" in printed and "2 visits" in printed
    agg = json.loads((out / "seeds.json").read_text())
    assert agg["seeds"] == [4, 5]
    for k in (4, 5):
        one = json.loads((out / f"seed_{k}" / "summary.json").read_text())
        row = agg["per_seed"][k - 4]
        assert row["seed"] == k and row["approach_ratio"] == one["approach_ratio"]
    met = agg["visits_meeting_every_aim"]
    assert met == sum(r["meets_every_aim"] for r in agg["per_seed"])
    assert f"every aim (every room reached, 0 collisions, approach ratio >= 2, face agreement >= 80 %) met in {met} of 2 visits" in printed  # fmt: skip
    lines = (out / "seeds.csv").read_text().splitlines()
    assert lines[0].startswith("seed,rooms_reached_share,approach_ratio") and len(lines) == 3
    assert lines[0].endswith(",meets_every_aim")
    page = (out / "seeds.html").read_text()
    assert "visits meeting every aim" in page and "95 % interval" in page
    assert (out / "seeds.png").exists()


def test_demo_bad_repeat(tmp_path, capsys) -> None:
    assert main(["demo", "--repeat", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--repeat" in err and err.count("\n") == 1


def test_demo_without_a_behaviour(tmp_path, capsys) -> None:
    out = tmp_path / "abl"
    rc = main(["demo", "--minutes", "0.1", "--vision-hz", "5", "--quiet", "--without", "appreciation",
               "--without", "route", "--out", str(out)])  # fmt: skip
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["behaviours_off"] == ["appreciation", "route"]
    assert (
        "<td>behaviours switched off</td><td>appreciation, route</td>"
        in (out / "index.html").read_text()
    )


def test_demo_without_the_fifth_pass_parts(tmp_path, capsys) -> None:
    out = tmp_path / "abl5"
    rc = main(["demo", "--minutes", "0.1", "--vision-hz", "5", "--quiet", "--without", "far-teaching",
               "--without", "unblock", "--without", "stop-release", "--without", "stop-gate",
               "--out", str(out)])  # fmt: skip
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["far_teach_distances_m"] == [] and s["unblock_s"] == 0.0
    assert s["stop_release_attraction"] == 0.0 and s["behaviours_off"] == []
    assert s["stop_liked_share_min"] == 0.0
    assert "turns clear of a contact" in (out / "index.html").read_text()


def test_demo_show_doubt(tmp_path, capsys) -> None:
    out = tmp_path / "doubt"
    rc = main(["demo", "--minutes", "0.2", "--vision-hz", "5", "--quiet", "--show-doubt",
               "--out", str(out)])  # fmt: skip
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["show_doubt"] is True and 0 <= s["doubt_frames"] <= s["agreement_frames"]
    assert "expression_agreement_clear" in s and "expression_agreement_doubtful" in s
    assert "doubt shown in" in capsys.readouterr().out


def test_pooled_doubt_counts_frames() -> None:
    from berenson.experiments.visit.run import summarise_visits

    base = {"approach_ratio": 2.0, "time_near_liked_s": 1.0, "time_near_disliked_s": 0.0,
            "collisions": 0, "distance_m": 1.0, "learned_agrees_with_taught": 1.0,
            "realtime_factor_cpu": 20.0}  # fmt: skip
    a = {**base, "agreement_frames": 10, "expression_agreement": 0.8, "doubt_frames": 4,
         "expression_agreement_doubtful": 1.0}  # fmt: skip
    b = {**base, "agreement_frames": 6, "expression_agreement": 0.5, "doubt_frames": 0,
         "expression_agreement_doubtful": None}  # fmt: skip
    for d in (a, b):
        d.update(
            {k: d.get(k, 0) for k in ("expression_agreement_learned", "approach_ratio_learned")}
        )
    agg = summarise_visits([a, b], [0, 1])
    # 8 + 3 agreeing of 16 frames; 4 doubtful, all agreeing; so 7 of the 12 clear frames
    assert agg["doubt_frames"] == 4 and agg["expression_agreement_doubtful_pooled"] == 1.0
    assert agg["expression_agreement_clear_pooled"] == 7 / 12
