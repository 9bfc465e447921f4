"""The annotation CSV (image,label,x,y[,object]): parsing, checks, one-line errors with lines."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from berenson.errors import BerensonError
from berenson.experiments.annotations import (
    check_labels,
    infer_labels,
    iter_images,
    load_row_image,
    read_annotations,
)


@pytest.fixture
def folder(tmp_path) -> Path:
    (tmp_path / "img").mkdir()
    cv2.imwrite(str(tmp_path / "img" / "a.png"), np.full((240, 320), 100, np.uint8))
    cv2.imwrite(str(tmp_path / "img" / "b.png"), np.full((480, 640), 50, np.uint8))
    return tmp_path


def _csv(folder: Path, text: str, name: str = "set.csv") -> Path:
    p = folder / name
    p.write_text(text)
    return p


def test_reads_rows_relative_to_the_csv(folder):
    p = _csv(
        folder,
        "image,label,x,y,object,day\nimg/a.png,positive,,,vase,1\nimg/b.png,cat, 10 ,20.5,,2\n",
    )
    rows = read_annotations(p)
    assert [r.image for r in rows] == [folder / "img" / "a.png", folder / "img" / "b.png"]
    assert rows[0].centre is None and rows[1].centre == (10.0, 20.5)
    assert [r.object for r in rows] == ["vase", "cat"]  # object defaults to the label
    assert [r.line for r in rows] == [2, 3] and rows[0].extra == {"day": "1"}


def test_columns_in_any_order_blank_lines_and_bom(folder):
    p = folder / "s.csv"
    p.write_bytes("\ufefflabel,y,x,image\nneutral,5,6,img/a.png\n\n".encode())
    rows = read_annotations(p)
    assert len(rows) == 1 and rows[0].centre == (6.0, 5.0) and rows[0].label == "neutral"


def test_any_strings_are_labels(folder):
    p = _csv(folder, "image,label,x,y\nimg/a.png,Mona Lisa,,\nimg/a.png,statue,,\n")
    rows = read_annotations(p)
    assert infer_labels(rows) == ("Mona Lisa", "statue")


def test_infer_labels_default_values(folder):
    p = _csv(folder, "image,label,x,y\nimg/a.png,negative,,\nimg/a.png,positive,,\n")
    assert infer_labels(read_annotations(p)) == ("positive", "negative", "neutral", "surprise")


@pytest.mark.parametrize(
    "text,message",
    [("", "empty"), ("   \n\n", "empty"),
     ("image,label,x,y\n", "no rows"), ("image,label,x,y\n,,,\n", "no rows"),
     ("img,lab,x,y\nimg/a.png,positive,,\n", "header"),
     ("image,label,x\nimg/a.png,positive,1\n", "missing column"),
     ("image,label,x,y,x\nimg/a.png,positive,1,2,3\n", "duplicate"),
     ("image,label,x,y\nimg/a.png,positive,ten,20\n", "line 2: x='ten' is not a number"),
     ("image,label,x,y\nimg/a.png,positive,1,2\nimg/a.png,positive,-3,20\n", "line 3: x=-3 is out of range"),
     ("image,label,x,y\nimg/a.png,positive,1,nan\n", "line 2: y"),
     ("image,label,x,y\nimg/a.png,positive,1,inf\n", "line 2: y"),
     ("image,label,x,y\nimg/a.png,positive,1,\n", "line 2: give both"),
     ("image,label,x,y\nimg/a.png,,1,2\n", "line 2: empty label"),
     ("image,label,x,y\n,positive,1,2\n", "line 2: empty image"),
     ("image,label,x,y\nimg/a.png,positive,1,2,extra\n", "line 2: more fields"),
     ("image,label,x,y\nimg/a.png,positive\n", "line 2: fewer fields")],
)  # fmt: skip
def test_malformed_csv(folder, text, message):
    p = _csv(folder, text)
    with pytest.raises(BerensonError, match=message) as ei:
        read_annotations(p)
    msg = str(ei.value)
    assert msg.startswith(str(p)) and "\n" not in msg


def test_test_sets_need_centres(folder):
    p = _csv(folder, "image,label,x,y\nimg/a.png,positive,1,2\nimg/a.png,positive,,\n")
    assert len(read_annotations(p)) == 2
    with pytest.raises(BerensonError, match="line 3: x and y are required"):
        read_annotations(p, require_centre=True)


@pytest.mark.parametrize("case", ["missing", "directory", "binary"])
def test_unreadable_csv(folder, case):
    p = folder / "x.csv"
    if case == "directory":
        p.mkdir()
    elif case == "binary":
        p.write_bytes(b"\xff\xfe\x00\x81image")
    with pytest.raises(BerensonError, match="x.csv"):
        read_annotations(p)


def test_centre_outside_the_image(folder):
    p = _csv(folder, "image,label,x,y\nimg/a.png,positive,100,100\nimg/a.png,positive,320,10\n"
                     "img/b.png,positive,639,479\nimg/a.png,positive,10,240\n")  # fmt: skip
    rows = read_annotations(p)
    assert load_row_image(rows[0], p).shape == (240, 320)
    assert load_row_image(rows[2], p).shape == (480, 640)
    for r in (rows[1], rows[3]):
        with pytest.raises(
            BerensonError, match=rf"line {r.line}: centre .* outside the 320x240 image"
        ):
            load_row_image(r, p)


@pytest.mark.parametrize("case", ["missing", "hostname", "truncated", "directory", "empty"])
def test_bad_image_rows_name_csv_line_and_image(folder, case):
    img = {"missing": "img/nope.png", "hostname": "/etc/hostname", "truncated": "img/cut.png",
           "directory": "img", "empty": "img/zero.png"}[case]  # fmt: skip
    if case == "hostname" and not Path("/etc/hostname").is_file():
        pytest.skip("no /etc/hostname here")
    raw = (folder / "img" / "a.png").read_bytes()
    (folder / "img" / "cut.png").write_bytes(raw[: len(raw) // 2])
    (folder / "img" / "zero.png").write_bytes(b"")
    p = _csv(folder, f"image,label,x,y\nimg/a.png,positive,,\n{img},positive,,\n")
    rows = read_annotations(p)
    with pytest.raises(BerensonError, match=r"set\.csv: line 3: .*") as ei:
        list(iter_images(rows, p))
    msg = str(ei.value)
    assert Path(img).name in msg and "\n" not in msg


def test_check_labels(folder):
    p = _csv(folder, "image,label,x,y\nimg/a.png,positive,,\nimg/a.png,joyful,,\n")
    rows = read_annotations(p)
    check_labels(rows[:1], ("positive", "negative"), p)
    with pytest.raises(BerensonError, match="line 3: label 'joyful' is out of range"):
        check_labels(rows, ("positive", "negative"), p)


def test_unreadable_image(folder):
    """chmod 000: skipped where the user can read it anyway (root)."""
    import os

    p = folder / "img" / "locked.png"
    p.write_bytes((folder / "img" / "a.png").read_bytes())
    p.chmod(0)
    try:
        if os.access(p, os.R_OK):
            pytest.skip("running as a user who can read mode-000 files (root)")
        csv = _csv(folder, "image,label,x,y\nimg/locked.png,positive,,\n")
        with pytest.raises(BerensonError, match=r"line 2: .*locked\.png.*cannot read"):
            list(iter_images(read_annotations(csv), csv))
    finally:
        p.chmod(0o644)
