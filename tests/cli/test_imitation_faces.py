"""``berenson imitation``, ``berenson faces`` and ``--teacher face``, end to end, bad inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from _cli import one_line_error
from berenson.brain import Brain
from berenson.cli import main
from berenson.io import write_image
from berenson.social.faces import builtin_faces


@pytest.fixture(scope="module")
def fer(tmp_path_factory):
    out = tmp_path_factory.mktemp("fer") / "fer.npz"
    assert main(["imitation", "--minutes", "0.3", "--quiet", "-o", str(out), "--json", str(out.with_suffix(".json"))]) == 0  # fmt: skip
    return out


@pytest.fixture(scope="module")
def faces_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("faces")
    for f in builtin_faces(3, rng=0).faces:
        write_image(d / f"{f.person}_{f.value}.png", f.image)
    return d


def test_imitation_writes_fer(fer, capsys) -> None:
    info = json.loads(fer.with_suffix(".json").read_text())
    assert info["persons"] == ["builtin01", "builtin02", "builtin03", "builtin04"]
    assert info["frames"] == 180


def test_faces_on_folder_and_csv(fer, faces_dir, tmp_path, capsys) -> None:
    out = tmp_path / "res"
    assert main(["faces", str(fer), str(faces_dir), "--out", str(out)]) == 0
    res = json.loads((out / "faces.json").read_text())
    assert res["n"] == 12 and np.array(res["confusion"]).sum() == 12
    assert (out / "confusion.png").stat().st_size > 1000
    assert "read right" in capsys.readouterr().out
    csv = tmp_path / "f.csv"
    csv.write_text(f"image,expression\n{faces_dir}/builtin01_positive.png,happy\n")
    assert main(["faces", str(fer), str(csv), "--out", str(tmp_path / "res2")]) == 0
    assert json.loads((tmp_path / "res2" / "faces.json").read_text())["n"] == 1


def test_imitation_on_a_faces_folder(faces_dir, tmp_path) -> None:
    out = tmp_path / "fer.npz"
    assert main(["imitation", "--faces", str(faces_dir), "--persons", "builtin01", "--minutes", "0.1", "--quiet", "-o", str(out)]) == 0  # fmt: skip
    assert out.exists()


def test_imitation_saliency_option_is_kept_in_the_fer_file(faces_dir, tmp_path) -> None:
    from berenson.social.isp import ISP

    out = tmp_path / "fer.npz"
    args = ["imitation", "--faces", str(faces_dir), "--persons", "builtin01", "--minutes", "0.05", "--quiet"]  # fmt: skip
    assert main([*args, "-o", str(out), "--saliency", "off-centre"]) == 0
    assert ISP.load(out).params.frontend.saliency_filter == "off-centre"
    assert main([*args, "-o", str(tmp_path / "on.npz")]) == 0  # the ISP's default
    assert ISP.load(tmp_path / "on.npz").params.frontend.saliency_filter == "on-centre"


def test_imitation_central_box_is_kept_in_the_fer_file(faces_dir, tmp_path) -> None:
    from berenson.social.isp import ISP

    out = tmp_path / "fer.npz"
    args = ["imitation", "--faces", str(faces_dir), "--persons", "builtin01", "--minutes", "0.05", "--quiet"]  # fmt: skip
    assert main([*args, "-o", str(out), "--region", "central", "--box", "50,60"]) == 0
    p = ISP.load(out).params
    assert p.region == "central"
    assert (p.frontend.central_half_width_px, p.frontend.central_half_height_px) == (50.0, 60.0)
    assert p.frontend.saliency_filter == "on-centre"
    assert main([*args, "-o", str(tmp_path / "w.npz")]) == 0
    w = ISP.load(tmp_path / "w.npz").params
    assert w.region == "whole" and w.frontend.central_half_width_px == 80.0


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--box", "50,60"], "--box needs --region central"),
        (["--region", "central", "--box", "50"], "--box wants HALF_W,HALF_H"),
        (["--region", "central", "--box", "a,b"], "--box wants HALF_W,HALF_H"),
        (["--region", "central", "--box=-5,60"], "central_half_width_px must be > 0"),
    ],
)
def test_imitation_bad_box_writes_nothing(tmp_path, capsys, extra, message) -> None:
    out = tmp_path / "fer.npz"
    assert main(["imitation", "--minutes", "0.05", "--quiet", "-o", str(out), *extra]) == 2
    assert message in one_line_error(capsys)
    assert not out.exists()


def test_bad_faces_folder_writes_nothing(tmp_path, capsys) -> None:
    d = tmp_path / "faces"
    d.mkdir()
    for name in ("p_happy.png", "p_sad.png", "p_normal.png"):
        write_image(d / name, np.full((50, 50), 100, np.uint8))
    out = tmp_path / "fer.npz"
    assert main(["imitation", "--faces", str(d), "--quiet", "-o", str(out)]) == 2
    assert "no image of expression surprise" in one_line_error(capsys)
    assert not out.exists()
    write_image(d / "p_surprised.png", np.full((50, 50), 100, np.uint8))
    (d / "readme.md").write_text("x")
    assert main(["imitation", "--faces", str(d), "--quiet", "-o", str(out)]) == 2
    assert "not an image file" in one_line_error(capsys)
    assert (
        main(["imitation", "--faces", str(d), "--persons", "zed", "--quiet", "-o", str(out)]) == 2
    )
    assert not out.exists()


def test_faces_refuses_a_brain_file(faces_dir, tmp_path, capsys) -> None:
    brain = tmp_path / "brain.npz"
    Brain().save(brain)
    out = tmp_path / "res"
    assert main(["faces", str(brain), str(faces_dir), "--out", str(out)]) == 2
    assert "is a brain file" in one_line_error(capsys)
    assert not out.exists()


def test_demo_teacher_face(fer, tmp_path, capsys) -> None:
    out = tmp_path / "demo"
    rc = main(["demo", "--teacher", "face", "--fer", str(fer), "--minutes", "0.1", "--vision-hz", "5", "--quiet", "--out", str(out)])  # fmt: skip
    assert rc == 0
    assert "taught by faces" in capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())
    assert s["teacher"] == "face" and s["face_readings"] == len(s["taught"])
    assert set(s["face_read"]) == set(s["taught"])


def test_demo_strangers_and_bad_options(fer, tmp_path, capsys) -> None:
    assert main(["demo", "--fer", str(fer), "--out", str(tmp_path / "d")]) == 2
    assert "--teacher face" in one_line_error(capsys)
    rc = main(["demo", "--teacher", "face", "--fer", str(fer), "--face-visitors", "strangers", "--minutes", "0.05", "--vision-hz", "5", "--quiet", "--out", str(tmp_path / "s")])  # fmt: skip
    assert rc == 0
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert set(s["face_visitors"]) <= {"builtin05", "builtin06", "builtin07", "builtin08"}


def test_population_teacher_face(fer, tmp_path, capsys) -> None:
    js = tmp_path / "pop.json"
    rc = main(["population", "--teacher", "face", "--fer", str(fer), "--robots", "2", "--no-checks", "--points", "20", "--quiet", "--json", str(js)])  # fmt: skip
    assert rc == 0
    s = json.loads(js.read_text())
    assert s["teacher"] == "face" and s["face_readings"] >= 1
