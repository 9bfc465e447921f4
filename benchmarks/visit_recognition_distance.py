"""Recognition by distance and viewing angle after the visit's teaching (issue 13).

Usage: ``python benchmarks/visit_recognition_distance.py [--seeds 4] [--far 4.5,6.0]
[--far none] [--json PATH]``.

For each seed: the visit's teacher judges the built-in museum's artworks and the brain is
taught as ``run_visit`` teaches it (same child seeds); then every artwork is viewed from 1.4,
2, 3 and 5 m at 0, 20, 40 and 60 degrees off its normal (both sides, the heading jittered by
up to 10 degrees) and the answer is compared with the judgement. Printed: the share right per
distance and angle, for the teaching asked for (``--far none``: the 1.5-3 m teaching alone).
The route passes 4-8 m from the artworks, so the far columns are what the robot sees on it.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter

import numpy as np

from berenson._rng import child_generators
from berenson.body.robot import Pose
from berenson.brain import Brain, BrainParams
from berenson.experiments.visit.run import LABELS, VisitParams, teach, teaching_judgements
from berenson.world.camera import get_camera
from berenson.world.museum import default_museum
from berenson.world.sim import SimParams

DISTANCES_M = (1.4, 2.0, 3.0, 5.0)
ANGLES_DEG = (0, 20, 40, 60)


def measure(params: VisitParams, seeds: range) -> dict[str, float]:
    """Share of views answered as judged, keyed ``"<distance> m, <angle> deg"``."""
    museum = default_museum()
    cam = get_camera(museum, SimParams().camera)
    tot: Counter = Counter()
    ok: Counter = Counter()
    for s in seeds:
        _, g_judge, g_teach, *_ = child_generators(s, 7)  # as run_visit draws them
        judged = teaching_judgements(museum, g_judge)
        brain = Brain(BrainParams(model=params.brain_model), labels=LABELS)
        teach(brain, museum, judged, params, g_teach)
        g = np.random.default_rng(100 + s)
        for a in museum.artworks:
            base = math.atan2(a.normal[1], a.normal[0])
            for d in DISTANCES_M:
                for ang in ANGLES_DEG:
                    for side in (-1, 1):
                        phi = base + side * math.radians(ang)
                        p = a.centre_xy + d * np.array([math.cos(phi), math.sin(phi)])
                        c = a.centre_xy - p
                        jitter = math.radians(float(g.uniform(-10, 10)))
                        pose = Pose(float(p[0]), float(p[1]), math.atan2(c[1], c[0]) + jitter)
                        try:
                            museum.check_pose(pose)
                        except Exception:  # noqa: BLE001 - a pose in a wall is skipped
                            continue
                        ans = brain.answer(cam.render(pose, rng=g))
                        tot[d, ang] += 1
                        ok[d, ang] += ans.label == judged[a.id]
        print(f"seed {s} done", file=sys.stderr, flush=True)
    return {f"{d:g} m, {ang} deg": ok[d, ang] / tot[d, ang] for d, ang in sorted(tot)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4, choices=range(1, 65), metavar="N")
    ap.add_argument("--far", default="4.5,6.0", help="far teaching distances, or 'none'")
    ap.add_argument("--json", default=None, help="write the shares here too")
    a = ap.parse_args(argv)
    try:
        far = () if a.far == "none" else tuple(float(x) for x in a.far.split(","))
        params = VisitParams(far_teach_distances_m=far)
    except ValueError as exc:
        ap.error(f"--far: {exc}")
    shares = measure(params, range(a.seeds))
    print(f"far teaching {far or 'off'}, seeds 0-{a.seeds - 1}: share answered as judged")
    for d in DISTANCES_M:
        row = "  ".join(f"{ang:2d} deg {shares[f'{d:g} m, {ang} deg']:.2f}" for ang in ANGLES_DEG)
        print(f"  {d:g} m: {row}")
    if a.json:
        from berenson.io import write_json

        write_json(a.json, {"far_teach_distances_m": list(far), "seeds": a.seeds,
                                   "shares": shares})  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
