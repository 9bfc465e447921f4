"""Databases of the population study: lab objects, museum days and goal-annotated test images.

A database is a CSV in the visual-system format, header ``image,label,x,y`` plus optional
``object`` and ``day`` (museum days). Test images are a CSV ``image,gx,gy,tolerance,goal``.
Image paths are relative to the CSV; two special forms avoid copying any image:

- ``skimage:NAME.png`` an image bundled with scikit-image (the built-in defaults);
- ``dev:REL/PATH`` a file under :func:`berenson.paths.dev_data_dir` (the shared dev data).

Any reference may end with ``#key=value;...``: a deterministic view change (``rot`` degrees,
``zoom`` factor, ``dx``/``dy`` shift as a fraction of the size, ``gamma``, ``flip``) used to
make several "photographs" of one object or artwork from a single file.
"""

from __future__ import annotations

import csv
import functools
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from berenson._rng import RngLike, as_generator
from berenson.errors import BerensonError
from berenson.io import read_csv_rows, read_image, write_text

VALUES = ("positive", "negative", "neutral", "surprise")
DATA_DIR = Path(__file__).resolve().parents[1] / "data"
ANNOTATION_SEED = 2018
FRAME = (320, 240)
_TRANSFORM_KEYS = {"rot", "zoom", "dx", "dy", "gamma", "flip"}


@dataclass(frozen=True)
class Sample:
    """One learning image: where it is, its value, the object centre (pixels) and its day."""

    image: str
    label: str
    x: float | None = None
    y: float | None = None
    object: str = ""
    day: int | None = None


@dataclass(frozen=True)
class Database:
    """A list of learning samples read from (or written as) one CSV."""

    name: str
    samples: tuple[Sample, ...]
    source: str = ""

    def __len__(self) -> int:
        return len(self.samples)

    @property
    def objects(self) -> tuple[str, ...]:
        """Distinct object names in first-seen order."""
        return tuple(dict.fromkeys(s.object for s in self.samples))

    @property
    def days(self) -> tuple[int, ...]:
        """Distinct days, sorted (empty for a lab database)."""
        return tuple(sorted({s.day for s in self.samples if s.day is not None}))

    def day(self, d: int) -> tuple[Sample, ...]:
        """The samples of museum day ``d``."""
        return tuple(s for s in self.samples if s.day == d)


@dataclass(frozen=True)
class Goal:
    """A test image with its goal point (fractions of the size), tolerance and goal value."""

    image: str
    gx: float
    gy: float
    tolerance: float = 0.08
    goal: str = "positive"

    def __post_init__(self) -> None:
        for name in ("gx", "gy"):
            v = getattr(self, name)
            if not (0.0 <= v <= 1.0) or math.isnan(v):
                raise ValueError(f"{name} must be in [0, 1], got {v}")
        if not (0.0 < self.tolerance <= 0.5):
            raise ValueError(f"tolerance must be in (0, 0.5], got {self.tolerance}")


@dataclass(frozen=True)
class StudyData:
    """Everything one population study learns from and is tested on."""

    lab: Database
    museum: Database
    tests: tuple[Goal, ...]
    name: str = "builtin"
    notes: dict[str, str] = field(default_factory=dict)


# --------------------------------------------------------------------------- references


def resolve_ref(ref: str, base: Path | None) -> str:
    """Make a CSV image reference absolute (``skimage:`` and ``dev:`` stay symbolic)."""
    path, _, tf = ref.partition("#")
    if path.startswith(("skimage:", "dev:")) or base is None:
        return ref
    p = Path(path)
    if not p.is_absolute():
        p = (base / p).resolve()
    return f"{p}#{tf}" if tf else str(p)


def parse_transform(text: str, *, where: str = "") -> dict[str, float]:
    """Parse ``rot=10;zoom=1.2`` into a dict; unknown keys or bad numbers raise BerensonError.

    Parts are separated by ``;`` (or ``,`` inside a quoted CSV cell).
    """
    out: dict[str, float] = {}
    for part in filter(None, (t.strip() for t in text.replace(",", ";").split(";"))):
        key, eq, val = part.partition("=")
        if not eq or key not in _TRANSFORM_KEYS:
            raise BerensonError(
                f"bad view change {part!r} (use {', '.join(sorted(_TRANSFORM_KEYS))})", path=where
            )
        try:
            out[key] = float(val)
        except ValueError:
            raise BerensonError(f"bad number in view change {part!r}", path=where) from None
        if not math.isfinite(out[key]):
            raise BerensonError(f"view change {part!r} is not a finite number", path=where)
    if out.get("zoom", 1.0) <= 0:
        raise BerensonError("view change zoom must be > 0", path=where)
    if out.get("gamma", 1.0) <= 0:
        raise BerensonError("view change gamma must be > 0", path=where)
    return out


def _ref_file(path: str) -> Path:
    if path.startswith("skimage:"):
        import skimage

        return Path(skimage.__file__).parent / "data" / path.removeprefix("skimage:")
    if path.startswith("dev:"):
        from berenson.paths import dev_data_dir

        return dev_data_dir() / path.removeprefix("dev:")
    return Path(path)


@functools.lru_cache(maxsize=4096)
def load_image(ref: str) -> np.ndarray:
    """The uint8 gray image a reference names (view change applied); cached per process."""
    path, _, tf = ref.partition("#")
    img = read_image(_ref_file(path))
    if tf:
        img = apply_transform(img, **parse_transform(tf, where=ref))
    img.setflags(write=False)
    return img


def apply_transform(
    image: np.ndarray,
    *,
    rot: float = 0.0,
    zoom: float = 1.0,
    dx: float = 0.0,
    dy: float = 0.0,
    gamma: float = 1.0,
    flip: float = 0.0,
) -> np.ndarray:
    """A new view of ``image``: rotation/zoom about the centre, shift, gamma, mirror."""
    import cv2

    h, w = image.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), rot, zoom)
    m[0, 2] += dx * w
    m[1, 2] += dy * h
    out = cv2.warpAffine(image, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
    if flip:
        out = out[:, ::-1]
    if gamma != 1.0:
        lut = np.clip(255.0 * (np.arange(256) / 255.0) ** gamma, 0, 255).astype(np.uint8)
        out = lut[out]
    return np.ascontiguousarray(out)


def sample_centre(sample: Sample, shape: tuple[int, ...]) -> tuple[float, float]:
    """The object centre in pixels: the CSV's x, y, else the image centre moved by the shift."""
    h, w = shape[:2]
    if sample.x is not None and sample.y is not None:
        return float(sample.x), float(sample.y)
    tf = parse_transform(sample.image.partition("#")[2]) if "#" in sample.image else {}
    cx = w / 2.0 + tf.get("dx", 0.0) * w
    cy = h / 2.0 + tf.get("dy", 0.0) * h
    if tf.get("flip"):
        cx = w - cx
    return float(np.clip(cx, 0, w - 1)), float(np.clip(cy, 0, h - 1))


# --------------------------------------------------------------------------- reading CSVs


def _float(value: str, *, path: Path, line: int, col: str) -> float | None:
    if value == "":
        return None
    try:
        v = float(value)
    except ValueError:
        raise BerensonError(f"line {line}: {col} {value!r} is not a number", path=path) from None
    if not math.isfinite(v):
        raise BerensonError(f"line {line}: {col} must be finite", path=path)
    return v


def read_database(
    path: str | os.PathLike[str],
    *,
    labels: Sequence[str] = VALUES,
    need_days: bool = False,
    name: str | None = None,
) -> Database:
    """Read a learning database CSV; every mistake is a BerensonError naming file and line.

    Parameters
    ----------
    path
        The CSV (``image,label,x,y`` + optional ``object``, ``day``).
    labels
        The allowed values.
    need_days
        True for a museum database: every row needs an integer ``day`` and days must run
        without a gap (a day with no images is an error).
    """
    p = Path(path)
    header, rows = read_csv_rows(p, ("image", "label", "x", "y"))
    if need_days and "day" not in header:
        raise BerensonError("a museum database needs a 'day' column", path=p)
    seen: dict[str, int] = {}
    samples = []
    for line, row in rows:
        ref = _image_ref(row, line, seen, p)
        label = row["label"]
        if label not in labels:
            raise BerensonError(
                f"line {line}: label {label!r} is not one of {', '.join(labels)}", path=p
            )
        x = _float(row["x"], path=p, line=line, col="x")
        y = _float(row["y"], path=p, line=line, col="y")
        if (x is None) != (y is None):
            raise BerensonError(f"line {line}: give both x and y or neither", path=p)
        if x is not None and (x < 0 or y is not None and y < 0):
            raise BerensonError(f"line {line}: x and y are pixels, must be >= 0", path=p)
        day = None
        if "day" in header and (row.get("day", "") or need_days):
            try:
                day = int(row.get("day", ""))
            except ValueError:
                raise BerensonError(
                    f"line {line}: day {row.get('day', '')!r} is not an integer", path=p
                ) from None
        if "#" in ref:
            parse_transform(ref.partition("#")[2], where=f"{p}: line {line}")
        obj = row.get("object", "") or ref.partition("#")[0]
        samples.append(Sample(resolve_ref(ref, p.parent), label, x, y, obj, day))
    db = Database(name or p.stem, tuple(samples), str(p))
    if need_days:
        check_days(db)
    return db


def _image_ref(row: dict[str, str], line: int, seen: dict[str, int], p: Path) -> str:
    """The row's image reference; one-line error if empty or already listed."""
    ref = row["image"]
    if not ref:
        raise BerensonError(f"line {line}: empty image", path=p)
    if ref in seen:
        raise BerensonError(
            f"line {line}: image {ref!r} listed twice (first on line {seen[ref]})", path=p
        )
    seen[ref] = line
    return ref


def check_days(db: Database) -> None:
    """Raise BerensonError if the museum days have a gap (a day with no images)."""
    days = db.days
    if not days:
        raise BerensonError("no museum days", path=db.source or db.name)
    empty = sorted(set(range(days[0], days[-1] + 1)) - set(days))
    if empty:
        raise BerensonError(
            f"day {empty[0]} has no images (days run {days[0]}..{days[-1]})",
            path=db.source or db.name,
        )


def read_goals(path: str | os.PathLike[str], *, labels: Sequence[str] = VALUES) -> tuple[Goal, ...]:
    """Read test images with goals (``image,gx,gy[,tolerance][,goal]``); clear errors."""
    p = Path(path)
    header, rows = read_csv_rows(p, ("image", "gx", "gy"))
    seen: dict[str, int] = {}
    goals = []
    for line, row in rows:
        ref = _image_ref(row, line, seen, p)
        vals = {}
        for col in ("gx", "gy"):
            v = _float(row[col], path=p, line=line, col=col)
            if v is None or not (0.0 <= v <= 1.0):
                raise BerensonError(
                    f"line {line}: {col} must be in [0, 1] (a fraction of the image size), got {row[col]!r}",
                    path=p,
                )
            vals[col] = v
        tol = _float(row.get("tolerance", ""), path=p, line=line, col="tolerance")
        tol = 0.08 if tol is None else tol
        if not (0.0 < tol <= 0.5):
            raise BerensonError(f"line {line}: tolerance must be in (0, 0.5], got {tol}", path=p)
        goal = row.get("goal", "") or "positive"
        if goal not in labels:
            raise BerensonError(
                f"line {line}: goal {goal!r} is not one of {', '.join(labels)}", path=p
            )
        goals.append(Goal(resolve_ref(ref, p.parent), vals["gx"], vals["gy"], tol, goal))
    return tuple(goals)


def check_images(refs: Iterable[str], *, where: str) -> None:
    """Load every image once so a missing or corrupt file fails before any robot starts."""
    for ref in dict.fromkeys(refs):
        try:
            load_image(ref)
        except BerensonError as exc:
            raise BerensonError(f"{exc} (listed in {where})") from None


# --------------------------------------------------------------------------- writing CSVs


def _fmt(v: float | None) -> str:
    return "" if v is None else f"{v:g}"


def _csv_text(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def database_csv(db: Database) -> str:
    """The CSV text of a database (paths as stored)."""
    return _csv_text(
        ("image", "label", "x", "y", "object", "day"),
        (
            (s.image, s.label, _fmt(s.x), _fmt(s.y), s.object, "" if s.day is None else s.day)
            for s in db.samples
        ),
    )


def goals_csv(goals: Sequence[Goal]) -> str:
    """The CSV text of goal annotations."""
    return _csv_text(
        ("image", "gx", "gy", "tolerance", "goal"),
        ((g.image, f"{g.gx:.4f}", f"{g.gy:.4f}", f"{g.tolerance:g}", g.goal) for g in goals),
    )


# --------------------------------------------------------------------------- goals


def extract_views(
    image: np.ndarray, *, n_points: int | None, learning: bool, params: object = None
) -> object:
    """Front-end focus points and views of ``image``
    (:meth:`berenson.vision.frontend.FrontEnd.extract`)."""
    from berenson.vision.frontend import FrontEnd

    return FrontEnd(params).extract(image, n_points=n_points, learning=learning)  # type: ignore[arg-type]


def focus_points(image: np.ndarray, *, n_points: int = 200) -> np.ndarray:
    """The front end's focus points (x, y) of ``image`` in the 320x240 frame, strongest
    first, as the goal annotations were drawn: the front end with the on-centre saliency.

    The shipped test sets' goal zones (the 106 and the 18) were put on these points before
    the off-centre saliency became the default; pinning the filter keeps a rebuilt annotation
    identical to the shipped one, whatever saliency the robots then scan with."""
    from berenson.vision.frontend import FrontEnd, FrontEndParams

    fe = FrontEnd(FrontEndParams(saliency_filter="on-centre"))
    frame, _ = fe.prepare(image)
    pts, _ = fe.focus_points(fe.saliency(fe.gradient(frame)), n_points)
    return pts


def choose_goals(
    refs: Sequence[str],
    *,
    rng: RngLike = ANNOTATION_SEED,
    among_first: int = 100,
    values: Sequence[str] = ("positive", "negative"),
    tolerance: float = 0.08,
) -> tuple[Goal, ...]:
    """Pick, reproducibly, one focus point of each image as its goal and a random goal value.

    As in the seed: an arbitrary focus point (uniform among the ``among_first`` most salient)
    and an arbitrary value; coordinates as fractions of the image size.
    """
    gen = as_generator(rng)
    goals = []
    for ref in refs:
        pts = focus_points(load_image(ref), n_points=among_first)
        if len(pts) == 0:
            raise BerensonError("no salient point to put a goal on (blank image?)", path=ref)
        x, y = pts[gen.integers(len(pts))]
        value = values[int(gen.integers(len(values)))]
        goals.append(
            Goal(ref, float(x) / FRAME[0], float(y) / FRAME[1], tolerance, value)  # type: ignore[arg-type]
        )
    return tuple(goals)


# --------------------------------------------------------------------------- built-in data

BUILTIN_LAB = ("coins.png", "horse.png", "logo.png", "phantom.png", "clock_motion.png", "cell.png")
BUILTIN_MUSEUM = (
    "astronaut.png",
    "chelsea.png",
    "coffee.png",
    "rocket.jpg",
    "hubble_deep_field.jpg",
    "retina.jpg",
)
BUILTIN_TEST = (
    "camera.png",
    "moon.png",
    "page.png",
    "text.png",
    "brick.png",
    "grass.png",
    "gravel.png",
    "ihc.png",
    "microaneurysms.png",
    "motorcycle_left.png",
    "motorcycle_right.png",
    "color.png",
)


def _view(gen: np.random.Generator, *, big: bool) -> str:
    rot = gen.uniform(-12, 12) if big else gen.uniform(-6, 6)
    zoom = gen.uniform(0.85, 1.2)
    dx, dy = gen.uniform(-0.08, 0.08, size=2)
    gamma = gen.uniform(0.75, 1.3)
    return f"rot={rot:.1f};zoom={zoom:.3f};dx={dx:.3f};dy={dy:.3f};gamma={gamma:.2f}"


def museum_days(
    artworks: Sequence[str],
    day_sizes: Sequence[int],
    *,
    rng: RngLike,
    per_day_artworks: tuple[int, int] = (3, 8),
    flip_prob: float = 0.4,
    ref_of: dict[str, str] | None = None,
) -> tuple[Sample, ...]:
    """Museum days: each day a few artworks, photographed from several views, with that day's
    visitors' values; an artwork's value flips between days with ``flip_prob`` (judged both
    ways), around a per-artwork tendency."""
    gen = as_generator(rng)
    tendency = {a: ("positive" if gen.random() < 0.5 else "negative") for a in artworks}
    samples = []
    seen: set[str] = set()
    for d, size in enumerate(day_sizes, start=1):
        if size < 1:
            raise BerensonError(f"day {d} has no images (size {size})", path="museum days")
        k = int(
            min(len(artworks), size, gen.integers(per_day_artworks[0], per_day_artworks[1] + 1))
        )
        # Artworks not yet seen come first, so every artwork is learned on some day.
        unseen = [a for a in artworks if a not in seen]
        seen_list = [a for a in artworks if a in seen]
        order = [unseen[i] for i in gen.permutation(len(unseen))]
        order += [seen_list[i] for i in gen.permutation(len(seen_list))]
        chosen = order[:k]
        seen.update(chosen)
        value = {
            a: (tendency[a] if gen.random() > flip_prob else _other(tendency[a])) for a in chosen
        }
        for j in range(size):
            a = chosen[j % k]
            base = (ref_of or {}).get(a, a)
            samples.append(Sample(f"{base}#{_view(gen, big=False)}", value[a], object=a, day=d))
    return tuple(samples)


def _other(v: str) -> str:
    return "negative" if v == "positive" else "positive"


def build_builtin(*, rng: RngLike = ANNOTATION_SEED) -> StudyData:
    """The built-in study from scikit-image's bundled pictures (runs on a fresh machine)."""
    gen = as_generator(rng)
    lab = []
    for i, name in enumerate(BUILTIN_LAB):
        value = "positive" if i % 2 == 0 else "negative"
        for _ in range(30):
            lab.append(
                Sample(f"skimage:{name}#{_view(gen, big=True)}", value, object=name.split(".")[0])
            )
    museum = museum_days(
        [n.split(".")[0] for n in BUILTIN_MUSEUM],
        (6, 8, 10, 12),
        rng=gen,
        per_day_artworks=(2, 4),
        ref_of={n.split(".")[0]: f"skimage:{n}" for n in BUILTIN_MUSEUM},
    )
    test_refs = [f"skimage:{n}" for n in BUILTIN_TEST]
    test_refs += [f"skimage:{n}#{_view(gen, big=True)}" for n in BUILTIN_TEST[:6]]
    goals = choose_goals(test_refs, rng=gen)
    return StudyData(
        Database("lab", tuple(lab), "builtin"),
        Database("museum", museum, "builtin"),
        goals,
        "builtin",
    )


def build_dev(dev_dir: Path, *, rng: RngLike = ANNOTATION_SEED, n_objects: int = 60) -> StudyData:
    """The dev-data study: COIL-100 objects 1..60 as the lab (72 views each), 20 paintings
    photographed from several views as the museum (8 days, 128 images, 6-36 a day), and 106
    test images (53 other paintings, 53 Yale faces) with seeded goals."""
    gen = as_generator(rng)
    coil = dev_dir / "coil-100"
    if not coil.is_dir():
        raise BerensonError("COIL-100 folder not found", path=coil)
    lab = []
    values = gen.permutation(np.array(["positive", "negative"] * ((n_objects + 1) // 2)))
    for o in range(1, n_objects + 1):
        files = sorted(coil.glob(f"obj{o}__*.png"), key=lambda f: int(f.stem.split("__")[1]))
        if not files:
            raise BerensonError(f"no images of object {o}", path=coil)
        for f in files:
            lab.append(Sample(f"dev:coil-100/{f.name}", str(values[o - 1]), object=f"obj{o}"))
    art_dir = dev_dir / "aic-paintings"
    names = _painting_names(art_dir)
    perm = gen.permutation(len(names))
    artworks = [names[i] for i in perm[:20]]
    others = [names[i] for i in perm[20:]]
    day_sizes = (6, 10, 12, 14, 16, 18, 22, 30)
    museum = museum_days(
        [a.split(".")[0] for a in artworks],
        day_sizes,
        rng=gen,
        ref_of={a.split(".")[0]: f"dev:aic-paintings/{a}" for a in artworks},
    )
    faces = sorted(p.name for p in (dev_dir / "yale-faces").glob("*.png"))
    if len(others) < 53 or len(faces) < 53:
        raise BerensonError("not enough paintings or faces for 106 test images", path=dev_dir)
    test_refs = [
        f"dev:aic-paintings/{others[i]}" for i in sorted(gen.choice(len(others), 53, replace=False))
    ]
    test_refs += [
        f"dev:yale-faces/{faces[i]}" for i in sorted(gen.choice(len(faces), 53, replace=False))
    ]
    goals = choose_goals(test_refs, rng=gen)
    return StudyData(
        Database("lab", tuple(lab), "dev"), Database("museum", museum, "dev"), goals, "dev"
    )


def build_dev_first_test(
    dev_dir: Path, *, rng: RngLike = ANNOTATION_SEED + 1, n_paintings: int = 9, n_faces: int = 9
) -> tuple[Goal, ...]:
    """Paladyn's first test (18 images, Table 2) built as :func:`build_dev`'s 106: new
    environments (paintings the museum never hung and Yale faces, none of them among the 106
    test images), a goal zone on a salient point and a goal value each (:func:`choose_goals`)."""
    gen = as_generator(rng)
    study = shipped_study("dev")
    used = {s.image.partition("#")[0] for s in study.museum.samples}
    used |= {g.image.partition("#")[0] for g in study.tests}
    art = [
        n
        for n in _painting_names(dev_dir / "aic-paintings")
        if f"dev:aic-paintings/{n}" not in used
    ]
    faces = [
        p.name
        for p in sorted((dev_dir / "yale-faces").glob("*.png"))
        if f"dev:yale-faces/{p.name}" not in used
    ]
    if len(art) < n_paintings or len(faces) < n_faces:
        raise BerensonError("not enough unused paintings or faces for the first test", path=dev_dir)
    refs = [
        f"dev:aic-paintings/{art[i]}"
        for i in sorted(gen.choice(len(art), n_paintings, replace=False))
    ]
    refs += [
        f"dev:yale-faces/{faces[i]}" for i in sorted(gen.choice(len(faces), n_faces, replace=False))
    ]
    return choose_goals(refs, rng=gen)


def _painting_names(art_dir: Path) -> list[str]:
    csv_path = art_dir / "paintings.csv"
    if not csv_path.exists():
        raise BerensonError("paintings.csv not found", path=csv_path)
    with csv_path.open(encoding="utf-8") as fh:
        names = [row["file"] for row in csv.DictReader(fh) if (art_dir / row["file"]).exists()]
    if len(names) < 40:
        raise BerensonError("fewer than 40 paintings", path=csv_path)
    return names


def write_study(
    data: StudyData, folder: str | os.PathLike[str], *, prefix: str = ""
) -> dict[str, Path]:
    """Write the three CSVs (lab, museum, tests) of a study into ``folder``."""
    f = Path(folder)
    out = {k: f / f"{prefix}{k}.csv" for k in ("lab", "museum", "tests")}
    write_text(out["lab"], database_csv(data.lab))
    write_text(out["museum"], database_csv(data.museum))
    write_text(out["tests"], goals_csv(data.tests))
    return out


def load_study(
    lab: str | os.PathLike[str],
    museum: str | os.PathLike[str],
    tests: str | os.PathLike[str],
    *,
    name: str = "user",
) -> StudyData:
    """Read a study from three CSVs (clear errors for every mistake)."""
    return StudyData(
        read_database(lab, name="lab"),
        read_database(museum, need_days=True, name="museum"),
        read_goals(tests),
        name,
    )


def dev_study(dev_dir: str | os.PathLike[str] | None = None, *, tests: str = "tests") -> StudyData:
    """The shipped study on the shared dev data (COIL-100 lab, paintings museum, 106 tests).

    ``dev_dir`` (default :func:`berenson.paths.dev_data_dir`) becomes ``BERENSON_DATA``'s
    ``dev`` for this process and its workers, since the annotations name ``dev:`` images.
    """
    from berenson.paths import ENV_VAR, dev_data_dir

    dev = Path(dev_dir) if dev_dir is not None else dev_data_dir()
    if not dev.is_dir():
        raise BerensonError("dev data folder not found (set --dev-dir or BERENSON_DATA)", path=dev)
    os.environ[ENV_VAR] = str(dev.resolve().parent)
    return shipped_study("dev", tests=tests)


def shipped_study(kind: str, *, tests: str = "tests") -> StudyData:
    """The study whose annotations ship in ``berenson/data`` (``builtin`` or ``dev``);
    ``tests="first_tests"``: the dev study's first test (18 images) instead of its 106."""
    files = [DATA_DIR / f"population_{kind}_{k}.csv" for k in ("lab", "museum", tests)]
    if not all(f.exists() for f in files):
        raise BerensonError(f"no shipped annotations for {kind!r} ({tests})", path=DATA_DIR)
    return load_study(*files, name=kind if tests == "tests" else f"{kind}-{tests}")
