"""How well the ISP group reads faces: accuracy, confusion matrix, leave-subjects-out, anchor.

The anchor a reader compares with is HOG features (scikit-image) and a linear SVM
(scikit-learn, the optional extra ``[anchor]``, imported only when asked), trained with the
labels on the same frames the game showed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.social.expressions import VALUES
from berenson.social.faces import FaceSet, split_persons
from berenson.social.game import GameParams
from berenson.social.isp import ISP, FaceReader, ISPParams
from berenson.social.partner import Partner, PartnerParams


def confusion(meant: Sequence[str], read: Sequence[str]) -> np.ndarray:
    """Counts ``(4, 4)``: row = the expression shown, column = the expression read."""
    m = np.zeros((len(VALUES), len(VALUES)), dtype=np.int64)
    for a, b in zip(meant, read, strict=True):
        m[VALUES.index(a), VALUES.index(b)] += 1
    return m


def scores(conf: np.ndarray) -> dict[str, Any]:
    """Accuracy and per-expression recall of a confusion matrix."""
    n = int(conf.sum())
    rows = conf.sum(axis=1)
    return {
        "n": n,
        "accuracy": float(np.trace(conf) / n) if n else None,
        "recall": {
            v: (float(conf[i, i] / rows[i]) if rows[i] else None) for i, v in enumerate(VALUES)
        },
        "confusion": conf.tolist(),
        "values": list(VALUES),
        "chance": 1.0 / len(VALUES),
    }


def read_images(isp: ISP, faces: FaceSet) -> dict[str, Any]:
    """Read every image of ``faces`` once, as it is (one frame each)."""
    meant, read = [], []
    rows = []
    for f in faces.faces:
        r = FaceReader(isp)
        r.observe(f.image)
        meant.append(f.value)
        read.append(r.value)
        rows.append({"image": f.source, "person": f.person, "meant": f.value, "read": r.value})
    out = scores(confusion(meant, read))
    out["images"] = rows
    return out


def shown_frames(
    faces: FaceSet,
    persons: Sequence[str],
    *,
    shows: int,
    frames: int,
    partner: PartnerParams | None = None,
    rng: RngLike = None,
) -> list[tuple[str, str, list[np.ndarray]]]:
    """``(person, value, frames)`` for ``shows`` showings of each expression by each person,
    drawn afresh (poses, lighting, noise not seen in the game)."""
    g = as_generator(rng)
    out = []
    for p, child in zip(persons, g.spawn(len(persons)), strict=True):
        who = Partner(faces, p, partner, rng=child)
        for v in VALUES:
            for _ in range(shows):
                out.append((p, v, who.show(v, frames=frames, frame_hz=10.0)))
    return out


def read_shown(
    isp: ISP, shown: Sequence[tuple[str, str, list[np.ndarray]]], frames: int
) -> dict[str, Any]:
    """Scores of reading the first ``frames`` frames of each showing."""
    meant, read = [], []
    for _, v, fr in shown:
        r = FaceReader(isp)
        for f in fr[:frames]:
            r.observe(f)
        meant.append(v)
        read.append(r.value)
    return scores(confusion(meant, read))


def hog_features(frames: Sequence[np.ndarray]) -> np.ndarray:
    """HOG descriptors (scikit-image) of frames reduced to 160 x 120."""
    import cv2
    from skimage.feature import hog

    return np.stack(
        [
            hog(cv2.resize(f, (160, 120), interpolation=cv2.INTER_AREA), orientations=9,
                pixels_per_cell=(8, 8), cells_per_block=(2, 2), feature_vector=True)
            for f in frames
        ]
    )  # fmt: skip


def hog_svm(train: Sequence[tuple[np.ndarray, str]]) -> Callable[[np.ndarray], str]:
    """A linear SVM on HOG features trained with labels; returns a frame -> value reader."""
    try:
        from sklearn.svm import LinearSVC
    except ImportError:
        raise BerensonError(
            "the HOG + SVM anchor needs scikit-learn: pip install 'berenson[anchor]'"
        ) from None
    x = hog_features([f for f, _ in train])
    y = [VALUES.index(v) for _, v in train]
    clf = LinearSVC(C=1.0, max_iter=5000).fit(x, y)

    def read(frame: np.ndarray) -> str:
        return VALUES[int(clf.predict(hog_features([frame]))[0])]

    return read


def leave_subjects_out(
    faces: FaceSet,
    *,
    folds: int = 5,
    game: GameParams | None = None,
    partner: PartnerParams | None = None,
    isp_params: ISPParams | None = None,
    shows: int = 3,
    frames: Sequence[int] = (1, 5),
    anchor: bool = True,
    play: str = "rest",
    minutes_per_partner: float | None = None,
    max_folds: int | None = None,
    rng: RngLike = 0,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Play the game with some persons, test on the partners (new frames) and on the others.

    Folds rotate over the complete persons in order: with ``play="rest"`` a fold's persons
    are the new people and the others play; with ``play="fold"`` the fold's persons play and
    the others are new. ``minutes_per_partner`` makes the game that long per partner (the
    seeds' 2-3 minutes with one person); otherwise the partners share ``game``'s minutes.
    ``max_folds`` runs only the first folds (a shorter run; the folds' draws are those of the
    complete run). Returns per-fold and pooled scores for
    each integration length in ``frames`` and, when ``anchor``, the HOG + SVM anchor trained
    on the game's frames with their labels (IS) and read on single frames.
    """
    from berenson.social.game import ImitationGame
    from berenson.social.game import play as play_all

    persons = faces.complete_persons()
    g = as_generator(rng)
    rows = []
    pooled: dict[str, np.ndarray] = {}
    nmax = max(frames)
    if play not in ("rest", "fold"):
        raise ValueError(f"play must be rest or fold, got {play!r}")
    if max_folds is not None and max_folds < 1:
        raise ValueError(f"max_folds must be >= 1, got {max_folds}")
    base = game or GameParams()
    for k, (rest, chunk) in enumerate(split_persons(persons, folds)):
        if max_folds is not None and k >= max_folds:
            break
        train, test = (rest, chunk) if play == "rest" else (chunk, rest)
        g_game, g_part, g_tp, g_tn = g.spawn(4)
        isp = ISP(isp_params)
        gp = (
            base
            if minutes_per_partner is None
            else dataclasses.replace(base, minutes=minutes_per_partner * len(train))
        )
        gm = ImitationGame(isp, gp, rng=g_game)
        partners = [Partner(faces, p, partner, rng=c) for p, c in zip(train, g_part.spawn(len(train)), strict=True)]  # fmt: skip
        seen: list[tuple[np.ndarray, str]] = []
        if anchor:
            for who in partners:  # the anchor sees the same frames the game shows
                _record(who, seen)
        play_all(gm, partners)
        shown_p = shown_frames(faces, train, shows=shows, frames=nmax, partner=partner, rng=g_tp)
        shown_n = shown_frames(faces, test, shows=shows, frames=nmax, partner=partner, rng=g_tn)
        row: dict[str, Any] = {"fold": k, "game": list(train), "new": list(test),
                               "neurons": isp.n_neurons, "game_frames": gm.frames}  # fmt: skip
        for nf in frames:
            for who, shown in (("partner", shown_p), ("new", shown_n)):
                s = read_shown(isp, shown, nf)
                key = f"isp_{who}_{nf}f"
                row[key] = s["accuracy"]
                pooled[key] = pooled.get(key, 0) + np.asarray(s["confusion"])
        if anchor:
            reader = hog_svm(seen)
            for who, shown in (("partner", shown_p), ("new", shown_n)):
                conf = confusion([v for _, v, _ in shown], [reader(fr[0]) for _, _, fr in shown])
                key = f"hog_svm_{who}_1f"
                row[key] = scores(conf)["accuracy"]
                pooled[key] = pooled.get(key, 0) + conf
        rows.append(row)
        if progress is not None:
            progress(f"fold {k + 1}: " + ", ".join(f"{a} {b:.2f}" for a, b in row.items() if a.startswith(("isp", "hog")) and b is not None))  # fmt: skip
    return {
        "persons": list(persons),
        "folds": rows,
        "pooled": {k: scores(v) for k, v in pooled.items()},
        "shows": shows,
        "frames": list(frames),
        "play": play,
        "minutes_per_partner": minutes_per_partner,
        "folds_run": len(rows),
    }


def _record(who: Partner, seen: list[tuple[np.ndarray, str]]) -> None:
    original = who.frame

    def frame(t_s: float) -> np.ndarray:
        img = original(t_s)
        shown = who.current(t_s)
        # the label a supervised learner gets is what the robot showed (IS), the game's truth
        seen.append((img, shown.meant))
        return img

    who.frame = frame  # type: ignore[method-assign]


def plot_confusion(conf: np.ndarray, path: str | Path | None = None, *, title: str = "",
                   ax: Any | None = None) -> Any:  # fmt: skip
    """The confusion matrix (rows: shown, columns: read; shares of each row, counts written),
    on ``ax`` if given; the :class:`matplotlib.figure.Figure` (saved as PNG if ``path``)."""
    from berenson.plotting import figure_axes, save_figure

    c = np.asarray(conf, dtype=float)
    share = c / np.maximum(c.sum(axis=1, keepdims=True), 1)
    fig, ax = figure_axes(ax, figsize=(4.6, 4.0))
    im = ax.imshow(share, vmin=0, vmax=1, cmap="Blues")
    ax.set_xticks(range(len(VALUES)), VALUES, rotation=30)
    ax.set_yticks(range(len(VALUES)), VALUES)
    ax.set_xlabel("read")
    ax.set_ylabel("shown")
    for i in range(len(VALUES)):
        for j in range(len(VALUES)):
            ax.text(j, i, f"{int(c[i, j])}", ha="center", va="center",
                    color="white" if share[i, j] > 0.5 else "black")  # fmt: skip
    fig.colorbar(im, ax=ax, fraction=0.046)
    if title:
        ax.set_title(title)
    if path is not None:
        save_figure(fig, path)
    return fig
