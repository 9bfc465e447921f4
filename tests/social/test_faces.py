"""Faces folders (Yale naming, sub-folders, CSV), their bad inputs, and the built-in faces."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.io import write_image
from berenson.social.faces import builtin_faces, load_faces, load_faces_csv, split_persons


def _folder(root, names) -> None:
    root.mkdir(parents=True, exist_ok=True)
    img = np.full((60, 80), 128, np.uint8)
    for n in names:
        write_image(root / n, img)


YALE = ["s1_happy.png", "s1_sad.png", "s1_surprised.png", "s1_normal.png", "s1_sleepy.png"]


def test_yale_naming(tmp_path) -> None:
    _folder(tmp_path, [*YALE, "s2_happy.png"])
    fs = load_faces(tmp_path)
    assert fs.persons == ("s1", "s2")
    assert {f.value for f in fs.faces} == {"positive", "negative", "surprise", "neutral"}
    assert len(fs.faces) == 5  # sleepy skipped
    assert fs.complete_persons() == ("s1",)


def test_subfolders(tmp_path) -> None:
    _folder(tmp_path / "joy", ["ann.png"])
    _folder(tmp_path / "sadness", ["ann.png"])
    _folder(tmp_path / "surprise", ["ann.png"])
    _folder(tmp_path / "neutral", ["ann.png"])
    assert load_faces(tmp_path).complete_persons() == ("ann",)


@pytest.mark.parametrize(
    ("names", "extra", "message"),
    [
        (YALE[:3], None, "no image of expression neutral"),
        ([*YALE, "s1_angry.png"], None, "unknown expression 'angry'"),
        (YALE, "notes.txt", "not an image file"),
        (YALE, "s2_happy.png", "not an image"),
        (["happy.png"], None, "cannot tell the expression"),
    ],
)
def test_bad_folders(tmp_path, names, extra, message) -> None:
    _folder(tmp_path, names)
    if extra:
        (tmp_path / extra).write_text("hello")
    with pytest.raises(BerensonError, match=message) as exc:
        load_faces(tmp_path)
    assert "\n" not in str(exc.value)


def test_missing_folder(tmp_path) -> None:
    with pytest.raises(BerensonError, match="no such faces folder"):
        load_faces(tmp_path / "nope")


def test_csv(tmp_path) -> None:
    _folder(tmp_path / "img", YALE)
    (tmp_path / "f.csv").write_text(
        "image,expression\nimg/s1_happy.png,happy\nimg/s1_sad.png,negative\n"
    )
    fs = load_faces_csv(tmp_path / "f.csv")
    assert [f.value for f in fs.faces] == ["positive", "negative"] and fs.persons == ("s1",)
    (tmp_path / "g.csv").write_text("image,expression\nimg/s1_happy.png,grumpy\n")
    with pytest.raises(BerensonError, match="line 2: unknown expression"):
        load_faces_csv(tmp_path / "g.csv")


def test_builtin_faces_differ_by_person_and_expression() -> None:
    fs = builtin_faces(3, rng=0)
    assert fs.complete_persons() == ("builtin01", "builtin02", "builtin03")
    a = fs.of("builtin01", "positive")[0].image
    assert not np.array_equal(a, fs.of("builtin01", "negative")[0].image)
    assert not np.array_equal(a, fs.of("builtin02", "positive")[0].image)
    assert np.array_equal(a, builtin_faces(3, rng=0).of("builtin01", "positive")[0].image)


def test_split_persons() -> None:
    folds = split_persons(list("abcdef"), 3)
    assert [t for _, t in folds] == [("a", "b"), ("c", "d"), ("e", "f")]
    assert all(set(g) | set(t) == set("abcdef") and not set(g) & set(t) for g, t in folds)
