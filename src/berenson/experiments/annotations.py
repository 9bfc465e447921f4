"""The annotated-image CSV format: ``image,label,x,y`` (+ optional ``object``, ``day``...).

``image`` is a path relative to the CSV; ``label`` the value to learn (any string); ``x``,
``y`` the object's centre in pixels of that image (empty when learning means the image
centre: the teacher centred the object). Extra columns are kept in ``Row.extra``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from berenson.errors import BerensonError
from berenson.io import check_image_file, read_csv_rows, read_image

REQUIRED = ("image", "label", "x", "y")
#: The smallest annotated image: the front end needs room for its focus points and views.
MIN_SIDE_PX = 16


@dataclass(frozen=True)
class Row:
    """One annotated image."""

    image: Path
    label: str
    x: float | None
    y: float | None
    object: str
    line: int
    extra: dict[str, str] = field(default_factory=dict)

    @property
    def centre(self) -> tuple[float, float] | None:
        """(x, y) or None when not given."""
        return None if self.x is None or self.y is None else (self.x, self.y)


def read_annotations(csv_path: str | Path, *, require_centre: bool = False) -> list[Row]:
    """Read and check an annotation CSV; BerensonError naming the file and line on problems.

    Parameters
    ----------
    csv_path : path
    require_centre : bool
        Test sets need ``x`` and ``y`` on every row; learning sets may leave them empty.
    """
    p = Path(csv_path)
    _, records = read_csv_rows(p, REQUIRED, expected="image,label,x,y[,object]")
    rows: list[Row] = []
    base = p.parent
    for i, rec in records:
        img = rec["image"]
        if not img:
            raise BerensonError(f"line {i}: empty image path", path=p)
        label = rec["label"]
        if not label:
            raise BerensonError(f"line {i}: empty label", path=p)
        x = _coord(rec["x"], "x", i, p)
        y = _coord(rec["y"], "y", i, p)
        if (x is None) != (y is None):
            raise BerensonError(f"line {i}: give both x and y, or neither", path=p)
        if require_centre and x is None:
            raise BerensonError(f"line {i}: x and y are required in a test set", path=p)
        obj = rec.get("object", "") or label
        extra = {k: v for k, v in rec.items() if k not in (*REQUIRED, "object")}
        rows.append(Row(base / img, label, x, y, obj, i, extra))
    return rows


def _coord(text: str | None, name: str, line: int, p: Path) -> float | None:
    t = (text or "").strip()
    if not t:
        return None
    try:
        v = float(t)
    except ValueError:
        raise BerensonError(f"line {line}: {name}={t!r} is not a number", path=p) from None
    if not math.isfinite(v) or v < 0:
        raise BerensonError(f"line {line}: {name}={t} is out of range (must be >= 0)", path=p)
    return v


def check_row_image(row: Row, csv_path: str | Path) -> None:
    """The cheap checks of a row's image (file, size, pixel count, centre inside when the
    header gives the size), without decoding it: the first pass over a long CSV."""
    try:
        size = check_image_file(row.image)
    except BerensonError as exc:
        raise BerensonError(f"line {row.line}: {exc}", path=csv_path) from None
    if size is not None:
        _check_size(row, size, csv_path)
        if row.x is not None:
            _check_centre(row, size, csv_path)


def _check_size(row: Row, size: tuple[int, int], csv_path: str | Path) -> None:
    if min(size) < MIN_SIDE_PX:
        raise BerensonError(
            f"line {row.line}: image {row.image.name} of {size[0]}x{size[1]} pixels is too "
            f"small (at least {MIN_SIDE_PX}x{MIN_SIDE_PX})",
            path=csv_path,
        )


def _check_centre(row: Row, size: tuple[int, int], csv_path: str | Path) -> None:
    w, h = size
    if not (row.x is not None and row.x < w and row.y is not None and row.y < h):
        raise BerensonError(
            f"line {row.line}: centre ({row.x:g}, {row.y:g}) is outside the {w}x{h} image "
            f"{row.image.name}",
            path=csv_path,
        )


def load_row_image(row: Row, csv_path: str | Path) -> np.ndarray:
    """Read a row's image (grayscale) and check its centre lies inside it."""
    try:
        img = read_image(row.image)
    except BerensonError as exc:
        raise BerensonError(f"line {row.line}: {exc}", path=csv_path) from None
    _check_size(row, (img.shape[1], img.shape[0]), csv_path)
    if row.x is not None:
        _check_centre(row, (img.shape[1], img.shape[0]), csv_path)
    return img


def iter_images(rows: list[Row], csv_path: str | Path) -> Iterator[tuple[Row, np.ndarray]]:
    """Each row with its checked image."""
    for row in rows:
        yield row, load_row_image(row, csv_path)


def check_labels(rows: list[Row], labels: tuple[str, ...], csv_path: str | Path) -> None:
    """Every row's label must be one of ``labels`` (else a one-line error)."""
    known = set(labels)
    for row in rows:
        if row.label not in known:
            raise BerensonError(
                f"line {row.line}: label {row.label!r} is out of range (known: {', '.join(labels)})",
                path=csv_path,
            )


def infer_labels(rows: list[Row]) -> tuple[str, ...]:
    """The value set for a learning CSV: the four emotional values if every label is one of
    them, otherwise the labels found, in order of first appearance."""
    from berenson.brain.brain import EMOTIONAL_VALUES

    found = list(dict.fromkeys(r.label for r in rows))
    if set(found) <= set(EMOTIONAL_VALUES):
        return EMOTIONAL_VALUES
    return tuple(found)
