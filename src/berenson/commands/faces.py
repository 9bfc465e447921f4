"""``berenson faces``: test a fer file on face images (accuracy, confusion matrix, JSON)."""

from __future__ import annotations

import argparse

HELP = "test a fer file (berenson imitation) on face images: accuracy and confusion matrix"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("fer", metavar="FER.npz", help="fer file written by berenson imitation")
    p.add_argument("faces", metavar="FACES.csv|DIR",
                   help="faces folder (PERSON_EXPRESSION.png) or CSV (image,expression[,person])")  # fmt: skip
    p.add_argument("--out", metavar="DIR", default="out/faces",
                   help="confusion.png and faces.json here (default out/faces)")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress output")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from berenson.errors import BerensonError
    from berenson.io import write_json
    from berenson.social.evaluate import plot_confusion, read_images
    from berenson.social.faces import load_faces, load_faces_csv
    from berenson.social.isp import ISP

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise BerensonError("--out must be a folder", path=out)
    isp = ISP.load(args.fer)
    src = Path(args.faces)
    if src.is_dir():
        faces = load_faces(src)
    elif src.suffix.lower() == ".csv":
        faces = load_faces_csv(src)
    elif not src.exists():
        raise BerensonError("no such faces folder or CSV", path=src)
    else:
        raise BerensonError("give a faces folder or a .csv file", path=src)
    res = read_images(isp, faces)
    res.update(fer=str(args.fer), faces=str(src), game_persons=isp.info.get("persons", []))
    png = out / "confusion.png"
    plot_confusion(res["confusion"], png,
                   title=f"{Path(args.fer).name} on {src.name}: {100 * res['accuracy']:.0f} %")  # fmt: skip
    write_json(out / "faces.json", res)
    rec = ", ".join(
        f"{v} {'n/a' if r is None else f'{100 * r:.0f} %'}" for v, r in res["recall"].items()
    )
    print(f"{res['n']} faces: {100 * res['accuracy']:.1f} % read right (chance 25 %); {rec}")
    print(f"  confusion: {png}  results: {out / 'faces.json'}")
    return 0
