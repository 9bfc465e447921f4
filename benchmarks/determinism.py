"""Determinism check for speed work: one SHA-256 over what the models say on fixed frames.

Usage: ``python benchmarks/determinism.py [--visit]``. Run it before and after a change that
must not change the model's answers: the printed digests must be the same.

The ``answers`` digest covers every field of the answers of the ``nm`` and ``pi`` models
(labels, positions, activities, both axes' fields, points, views, per-view labels, values,
votes, neurons, feeling, ambiguity) on the bench's frames and 40 warped copies, with the
bench's full brain (500 neurons), the same with the joint field and the ``where-winner``
readout, 200-point scans, and the learning views. ``--visit`` adds a 20 s visit's summary
(timing fields aside), trajectory and timeline.
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np

from berenson.bench.vision import _frames, _full_brain, _warp
from berenson.brain.brain import Answer, Brain
from berenson.brain.where import WhereParams

_TIMING = ("wall_s", "teaching_wall_s", "realtime_factor", "visit_cpu_s", "realtime_factor_cpu")


def _update(h: hashlib._Hash, a: Answer) -> None:
    for arr in (a.competition, a.competition_y, a.points, a.views, a.point_labels,
                a.point_values, a.votes, a.neurons, a.feeling, a.ambiguous):  # fmt: skip
        arr = np.ascontiguousarray(arr)
        h.update(repr((arr.dtype.str, arr.shape)).encode())
        h.update(arr.tobytes())
    h.update(repr((a.label, a.label_index, a.position, a.activity, a.ambiguity)).encode())


def answers_digest() -> str:
    """SHA-256 (hex) over the answers described in the module docstring."""
    h = hashlib.sha256()
    frames = _frames()
    brain = _full_brain(frames)
    rng = np.random.default_rng(5)
    images = frames + [_warp(frames[k % len(frames)], rng) for k in range(40)]
    joint = Brain(brain.params.replace(where=WhereParams(field="joint")), brain.labels)
    flat = Brain(brain.params.replace(where=WhereParams(circular=False)), brain.labels)
    for other in (joint, flat):
        other.saw, other.values = brain.saw, brain.values
        other.theta_lx, other.theta_ly = brain.theta_lx, brain.theta_ly
    models = ("nm", "pi", "npvi", "pvi", "om-valence", "nm/where-winner")
    for k, img in enumerate(images):
        for b in (brain, joint, flat) if k % 4 == 0 else (brain,):
            for a in b.answer_models(img, models=models).values():
                _update(h, a)
        if k % 9 == 0:
            _update(h, brain.scan(img, n_points=200))
        v = brain.frontend.extract(img, learning=True)
        h.update(v.views.tobytes())
        h.update(v.points.tobytes())
    return h.hexdigest()


def visit_digest() -> str:
    """SHA-256 (hex) of a 20 s visit: summary without timing fields, trajectory, timeline."""
    from berenson.experiments.visit.run import VisitParams, run_visit

    p = VisitParams(visit_s=20.0, teach_distances_m=(2.0,), teach_offsets_m=(0.0,),
                    neutral_views=4, snapshots=2)  # fmt: skip
    r = run_visit(p, rng=3)
    s = {k: v for k, v in r.summary.items() if k not in _TIMING}
    h = hashlib.sha256(json.dumps(s, sort_keys=True, default=str).encode())
    h.update(np.ascontiguousarray(r.trajectory).tobytes())
    for k in sorted(r.timeline):
        h.update(np.ascontiguousarray(r.timeline[k]).tobytes())
    return h.hexdigest()


def main(argv: list[str] | None = None) -> int:
    """Print the digests (``answers``, and ``visit`` with ``--visit``)."""
    args = sys.argv[1:] if argv is None else argv
    print("answers", answers_digest())
    if "--visit" in args:
        print("visit", visit_digest())
    return 0


if __name__ == "__main__":
    sys.exit(main())
