"""Population databases: CSV reading, view changes, shipped annotations, bad inputs."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.experiments import datasets as ds


def _csv(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_read_database_resolves_paths_and_days(tmp_path):
    p = _csv(tmp_path, "m.csv", "image,label,x,y,object,day\na.png#rot=5;zoom=1.1,positive,3,4,art,1\n"
             "b.png,negative,,,,2\n")  # fmt: skip
    db = ds.read_database(p, need_days=True)
    assert db.days == (1, 2)
    a, b = db.samples
    assert a.image == f"{(tmp_path / 'a.png').resolve()}#rot=5;zoom=1.1"
    assert (a.x, a.y, a.object, a.day) == (3.0, 4.0, "art", 1)
    assert b.x is None and b.object == "b.png"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (
            "image,label,x,y\na.png,positive,,\na.png,negative,,\n",
            "line 3: image 'a.png' listed twice",
        ),
        ("image,label,x,y\na.png,happy,,\n", "line 2: label 'happy'"),
        ("image,label,x,y\na.png,positive,3,\n", "both x and y"),
        ("image,label,x,y\na.png,positive,-3,2\n", ">= 0"),
        ("image,label,x\na.png,positive,3\n", "missing column"),
        ("image,label,x,y\na.png#spin=3,positive,,\n", "bad view change"),
        ("image,label,x,y\n", "no rows"),
    ],
)
def test_read_database_errors(tmp_path, text, match):
    p = _csv(tmp_path, "lab.csv", text)
    with pytest.raises(BerensonError, match=match) as e:
        ds.read_database(p)
    assert "lab.csv" in str(e.value)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (
            "image,label,x,y,object,day\na.png,positive,,,a,1\nb.png,positive,,,b,3\n",
            "day 2 has no images",
        ),
        ("image,label,x,y,object,day\na.png,positive,,,a,\n", "day '' is not an integer"),
        ("image,label,x,y\na.png,positive,,\n", "needs a 'day' column"),
    ],
)
def test_museum_day_errors(tmp_path, text, match):
    with pytest.raises(BerensonError, match=match):
        ds.read_database(_csv(tmp_path, "museum.csv", text), need_days=True)


@pytest.mark.parametrize(
    ("row", "match"),
    [
        ("a.png,1.2,0.5,0.08,positive", r"gx must be in \[0, 1\]"),
        ("a.png,0.5,-0.1,0.08,positive", r"gy must be in \[0, 1\]"),
        ("a.png,0.5,0.5,0.9,positive", "tolerance"),
        ("a.png,0.5,0.5,0.08,great", "goal 'great'"),
        ("a.png,x,0.5,0.08,positive", "not a number"),
    ],
)
def test_goal_errors(tmp_path, row, match):
    p = _csv(tmp_path, "tests.csv", f"image,gx,gy,tolerance,goal\n{row}\n")
    with pytest.raises(BerensonError, match=match):
        ds.read_goals(p)


def test_goal_defaults_and_duplicates(tmp_path):
    g = ds.read_goals(_csv(tmp_path, "t.csv", "image,gx,gy\na.png,0,1\n"))[0]
    assert (g.tolerance, g.goal, g.gx, g.gy) == (0.08, "positive", 0.0, 1.0)
    with pytest.raises(BerensonError, match="listed twice"):
        ds.read_goals(_csv(tmp_path, "t2.csv", "image,gx,gy\na.png,0,1\na.png,0.5,0.5\n"))
    with pytest.raises(ValueError, match="gx"):
        ds.Goal("a.png", 1.5, 0.5)


def test_view_changes_known_answers():
    img = np.arange(48 * 64, dtype=np.uint32).reshape(48, 64).astype(np.uint8)
    np.testing.assert_array_equal(ds.apply_transform(img), img)
    np.testing.assert_array_equal(ds.apply_transform(img, flip=1), img[:, ::-1])
    shifted = ds.apply_transform(img, dx=0.25)  # 16 px to the right
    np.testing.assert_array_equal(shifted[:, 16:], img[:, :-16])
    assert ds.parse_transform("rot=5;zoom=1.5") == {"rot": 5.0, "zoom": 1.5}
    with pytest.raises(BerensonError, match="zoom"):
        ds.parse_transform("zoom=0")
    s = ds.Sample("x.png#dx=0.25;dy=-0.1", "positive")
    assert ds.sample_centre(s, (100, 200)) == (150.0, 40.0)
    assert ds.sample_centre(ds.Sample("x.png", "positive", 3, 4), (100, 200)) == (3.0, 4.0)


def test_builtin_images_load_without_files():
    img = ds.load_image("skimage:camera.png#rot=10;gamma=0.8")
    assert img.dtype == np.uint8 and img.ndim == 2 and not img.flags.writeable
    with pytest.raises(BerensonError, match="no such file"):
        ds.load_image("skimage:nope.png")


def test_shipped_builtin_study_shape_and_reproducibility():
    data = ds.shipped_study("builtin")
    assert len(data.lab.objects) == 6 and len(data.lab) == 180
    assert {s.label for s in data.lab.samples} == {"positive", "negative"}
    assert data.museum.days == (1, 2, 3, 4) and len(data.tests) == 18
    values = defaultdict(set)
    for s in data.museum.samples:
        values[s.object].add(s.label)
    assert any(len(v) == 2 for v in values.values())  # an artwork judged both ways
    for s in data.lab.samples:  # lab values are functional: fixed per object
        assert values.get(s.object) is None
    assert {
        len({s.label for s in data.lab.samples if s.object == o}) for o in data.lab.objects
    } == {1}
    rebuilt = ds.build_builtin()
    assert rebuilt.lab.samples == data.lab.samples and rebuilt.museum.samples == data.museum.samples
    # goal points follow the front end's focus points (which may evolve); images and values
    # are fixed by the annotation seed alone
    assert [(g.image, g.goal) for g in rebuilt.tests] == [(g.image, g.goal) for g in data.tests]
    assert all(0 <= g.gx <= 1 and 0 <= g.gy <= 1 and g.tolerance == 0.08 for g in data.tests)


def test_goals_are_seeded_focus_points():
    refs = ["skimage:camera.png", "skimage:moon.png", "skimage:text.png"]
    a, b = ds.choose_goals(refs, rng=1), ds.choose_goals(refs, rng=1)
    assert a == b and ds.choose_goals(refs, rng=2) != a
    for g in a:
        pts = ds.focus_points(ds.load_image(g.image), n_points=100)
        assert np.isclose(pts / (320, 240), (g.gx, g.gy)).all(axis=1).any()


@pytest.mark.shared_data
def test_shipped_dev_study(dev_data, monkeypatch):
    monkeypatch.setenv("BERENSON_DATA", str(dev_data.parent))
    data = ds.shipped_study("dev")
    assert len(data.lab.objects) == 60
    sizes = [len(data.museum.day(d)) for d in data.museum.days]
    assert len(sizes) == 8 and sum(sizes) == 128 and min(sizes) >= 6 and max(sizes) <= 36
    assert len({s.object for s in data.museum.samples}) == 20
    assert len(data.tests) == 106
    tested = {g.image.partition("#")[0] for g in data.tests}
    assert tested.isdisjoint({s.image.partition("#")[0] for s in data.museum.samples})
    ds.check_images([g.image for g in data.tests[:5]], where="tests")


@pytest.mark.shared_data
def test_shipped_first_test_is_built_like_the_106(dev_data, monkeypatch):
    monkeypatch.setenv("BERENSON_DATA", str(dev_data.parent))
    data = ds.shipped_study("dev", tests="first_tests")
    full = ds.shipped_study("dev")
    assert len(data.tests) == 18 and data.lab == full.lab and data.museum == full.museum
    refs = [g.image for g in data.tests]
    assert sum(r.startswith("dev:aic-paintings/") for r in refs) == 9
    assert sum(r.startswith("dev:yale-faces/") for r in refs) == 9
    # new environments: neither hung in the museum nor among the 106 test images
    seen = {s.image.partition("#")[0] for s in full.museum.samples}
    assert set(refs).isdisjoint(seen | {g.image for g in full.tests})
    assert all(g.tolerance == 0.08 and g.goal in ("positive", "negative") for g in data.tests)
    # the shipped annotations are what the builder gives, goal points among the salient ones
    built = ds.build_dev_first_test(dev_data)
    assert [(g.image, g.goal) for g in built] == [(g.image, g.goal) for g in data.tests]
    np.testing.assert_allclose(
        [(g.gx, g.gy) for g in built], [(g.gx, g.gy) for g in data.tests], atol=1e-4
    )  # fmt: skip  (the CSV keeps 4 decimals)
    ds.check_images(refs[:3], where="tests")
