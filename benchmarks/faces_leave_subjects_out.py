"""Face-expression recognition by the imitation game, leave-subjects-out, with the anchor.

Usage::

    python benchmarks/faces_leave_subjects_out.py [--faces DIR] [--folds 5] [--minutes 3]
        [--minutes-per-partner M] [--play rest|fold] [--neurons 500] [--region whole|central]
        [--view-source gray|gradient] [--vote sum|wta] [--saliency off-centre|on-centre]
        [--n-learn K] [--n-test K] [--inhibition-radius PX] [--dog-sigmas S1,S2]
        [--view-radius PX] [--box HALF_W,HALF_H] [--max-folds K] [--frames 1,5] [--no-anchor] [--json PATH]

Default faces: the dev Yale subjects (``$BERENSON_DATA/dev/yale-faces``). Each fold plays the
game with the other subjects (taking turns), then reads fresh showings (poses, lighting and
noise not seen in the game) by the game's partners and by the fold's new people, on 1 and 5
integrated frames; the HOG + linear SVM anchor (needs the ``[anchor]`` extra) is trained with
labels on the frames the game showed. Prints JSON (pooled accuracies and confusions).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from berenson.social.isp import ISPParams


def isp_params_from(a: argparse.Namespace) -> ISPParams:
    """The ISP parameters the options ask for (the ISP's defaults otherwise)."""
    from berenson.social.isp import ISPParams

    base = ISPParams()
    fe = {"view_source": a.view_source}
    if a.saliency:
        fe["saliency_filter"] = a.saliency
    if a.inhibition_radius:
        fe["inhibition_radius_px"] = a.inhibition_radius
    if a.view_radius:
        fe["view_radius_px"] = a.view_radius
    if a.dog_sigmas:
        fe["dog_sigma1_px"], fe["dog_sigma2_px"] = (float(x) for x in a.dog_sigmas.split(","))
    if a.box:
        fe["central_half_width_px"], fe["central_half_height_px"] = (
            float(x) for x in a.box.split(",")
        )
    isp = {"vote": a.vote, "region": a.region}
    if a.n_learn:
        isp["n_learn"] = a.n_learn
    if a.n_test:
        isp["n_test"] = a.n_test
    return replace(
        base,
        saw=replace(base.saw, n_max=a.neurons),
        frontend=replace(base.frontend, **fe),
        **isp,
    )


def main(argv: list[str] | None = None) -> int:
    from berenson.paths import dev_data_dir
    from berenson.social.evaluate import leave_subjects_out
    from berenson.social.faces import load_faces
    from berenson.social.game import GameParams

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--faces", default=str(dev_data_dir() / "yale-faces"))
    p.add_argument("--folds", type=int, default=5)
    p.add_argument("--minutes", type=float, default=3.0, help="game length (shared by partners)")
    p.add_argument("--minutes-per-partner", type=float, help="game length per partner instead")
    p.add_argument("--play", choices=("rest", "fold"), default="rest",
                   help="rest: a fold's subjects are new, the others play; fold: they play")  # fmt: skip
    p.add_argument("--region", choices=("whole", "central"), default="whole")
    p.add_argument("--neurons", type=int, default=500)
    p.add_argument("--view-source", choices=("gray", "gradient"), default="gray")
    p.add_argument("--vote", choices=("sum", "wta"), default="sum")
    p.add_argument("--saliency", choices=("off-centre", "on-centre"), help="ISP front end's")
    p.add_argument("--n-learn", type=int, help="focus points per frame in the game")
    p.add_argument("--n-test", type=int, help="focus points per frame in use mode")
    p.add_argument("--inhibition-radius", type=float, help="focus points' competition, px")
    p.add_argument("--dog-sigmas", metavar="S1,S2", help="DoG centre and surround sigmas, px")
    p.add_argument("--view-radius", type=float, help="local view radius, px")
    p.add_argument("--box", metavar="HALF_W,HALF_H", help="--region central's box, px")
    p.add_argument("--max-folds", type=int, help="run only the first K folds")
    p.add_argument("--frames", default="1,5", metavar="N1,N2", help="integration lengths read")
    p.add_argument("--shows", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-anchor", action="store_true")
    p.add_argument("--json", metavar="PATH")
    a = p.parse_args(argv)
    params = isp_params_from(a)
    res = leave_subjects_out(
        load_faces(a.faces), folds=a.folds, game=GameParams(minutes=a.minutes),
        isp_params=params, shows=a.shows, frames=tuple(int(x) for x in a.frames.split(",")), play=a.play,
        minutes_per_partner=a.minutes_per_partner, max_folds=a.max_folds, anchor=not a.no_anchor, rng=a.seed,
        progress=lambda line: print(line, file=sys.stderr),
    )  # fmt: skip
    res["options"] = vars(a)
    res["isp_params"] = params.to_dict()
    text = json.dumps(res, indent=2)
    if a.json:
        from berenson.io import write_text

        write_text(a.json, text + "\n")
    summary = {k: round(v["accuracy"], 3) for k, v in res["pooled"].items()}
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
