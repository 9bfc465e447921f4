"""Shared by the population tests: a stand-in robot spec, a small protocol and a tiny study
written to disk."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np

from berenson.experiments import datasets as ds
from berenson.experiments import population as pop
from berenson.io import write_image, write_text

HERE = Path(__file__).parent / "experiments" / "population"


def standin():
    if "population_standin" not in sys.modules:
        path = HERE / "test_population_standin.py"
        spec = importlib.util.spec_from_file_location("population_standin", path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules["population_standin"] = mod
        spec.loader.exec_module(mod)
    return sys.modules["population_standin"]


def strip(rows):
    """Robot results without what may differ between equal runs (timing, run id)."""
    return [{k: v for k, v in r.items() if k not in ("seconds", "fingerprint")} for r in rows]


def texture(rng: np.random.Generator, shape=(96, 128)) -> np.ndarray:
    import cv2

    img = rng.random((shape[0] // 8, shape[1] // 8))
    return (cv2.resize(img, shape[::-1], interpolation=cv2.INTER_CUBIC).clip(0, 1) * 255).astype(
        np.uint8
    )


STANDIN = pop.RobotSpec("population_standin:StandIn")
SMALL = pop.PopulationParams(n_robots=4, t1_per_object=6, check_per_object=2, n_points=40)


def write_study_dir(root: Path) -> Path:
    """A tiny study on disk: 4 lab objects x 12 views, 3 artworks over 2 days, 6 tests."""
    standin()
    rng = np.random.default_rng(7)
    for name in (
        [f"obj{i}" for i in range(4)]
        + [f"art{i}" for i in range(3)]
        + [f"new{i}" for i in range(6)]
    ):
        write_image(root / "img" / f"{name}.png", texture(rng))
    lab = ["image,label,x,y,object"]
    for i in range(4):
        for j in range(12):
            lab.append(
                f"img/obj{i}.png#rot={j * 7 - 40};zoom={0.9 + j * 0.02:.2f},"
                f"{'positive' if i % 2 else 'negative'},,,obj{i}"
            )
    museum = ["image,label,x,y,object,day"]
    for d, arts in (
        (1, [(0, "positive"), (1, "negative")]),
        (2, [(0, "negative"), (2, "positive")]),
    ):
        for a, v in arts:
            for j in range(2):
                museum.append(
                    f"img/art{a}.png#rot={d * 5 + j};gamma={1 + j * 0.1:.1f},{v},,,art{a},{d}"
                )
    tests = ["image,gx,gy,tolerance,goal"]
    for i in range(6):
        tests.append(
            f"img/new{i}.png,{0.2 + 0.1 * i:.2f},0.5,0.08,{'positive' if i % 2 else 'negative'}"
        )
    write_text(root / "lab.csv", "\n".join(lab) + "\n")
    write_text(root / "museum.csv", "\n".join(museum) + "\n")
    write_text(root / "tests.csv", "\n".join(tests) + "\n")
    return root


def load(study_dir: Path) -> ds.StudyData:
    """The study written by :func:`write_study_dir`."""
    return ds.load_study(study_dir / "lab.csv", study_dir / "museum.csv", study_dir / "tests.csv")
