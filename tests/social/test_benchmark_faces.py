"""The leave-subjects-out benchmark script: its options reach the ISP, a short run completes."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from berenson.io import write_image
from berenson.social.faces import builtin_faces

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "faces_leave_subjects_out.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("faces_leave_subjects_out", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_front_end_options_reach_the_isp_and_a_short_run_completes(bench, tmp_path) -> None:
    d = tmp_path / "faces"
    d.mkdir()
    for f in builtin_faces(2, rng=0).faces:
        write_image(d / f"{f.person}_{f.value}.png", f.image)
    out = tmp_path / "r.json"
    args = ["--faces", str(d), "--play", "fold", "--folds", "2", "--minutes", "0.05",
            "--max-folds", "1", "--shows", "1", "--frames", "1,2", "--no-anchor",
            "--saliency", "off-centre", "--region", "central", "--box", "40,50",
            "--n-learn", "3", "--n-test", "4", "--inhibition-radius", "12",
            "--dog-sigmas", "1.5,3", "--view-radius", "30", "--json", str(out)]  # fmt: skip
    assert bench.main(args) == 0
    res = json.loads(out.read_text())
    assert res["folds_run"] == 1 and len(res["folds"]) == 1
    assert set(res["pooled"]) == {f"isp_{w}_{n}f" for w in ("partner", "new") for n in (1, 2)}
    p = res["isp_params"]
    assert (p["region"], p["n_learn"], p["n_test"]) == ("central", 3, 4)
    fe = p["frontend"]
    assert fe["saliency_filter"] == "off-centre"
    assert (fe["central_half_width_px"], fe["central_half_height_px"]) == (40.0, 50.0)
    assert (fe["dog_sigma1_px"], fe["dog_sigma2_px"]) == (1.5, 3.0)
    assert (fe["inhibition_radius_px"], fe["view_radius_px"]) == (12.0, 30.0)


def test_defaults_are_the_isps(bench) -> None:
    from berenson.social.isp import ISPParams

    a = bench.argparse.Namespace(view_source="gray", saliency=None, inhibition_radius=None,
                                 view_radius=None, dog_sigmas=None, box=None, vote="sum",
                                 region="whole", n_learn=None, n_test=None, neurons=500)  # fmt: skip
    assert bench.isp_params_from(a) == ISPParams()
