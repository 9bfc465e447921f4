"""The scene sets' parameters and records: what a benchmark asks for and what was built."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path

KINDS = ("coil", "paintings", "builtin", "folder")
LABELS = ("positive", "negative", "neutral", "surprise")
FORMAT_VERSION = 1
CSV_HEADER = ("image", "label", "x", "y", "object")

# scikit-image images that ship with the package (no download): artworks for ``builtin``.
BUILTIN_ARTWORKS = (
    "astronaut",
    "camera",
    "coffee",
    "chelsea",
    "rocket",
    "coins",
    "moon",
    "page",
    "text",
    "horse",
    "hubble_deep_field",
    "immunohistochemistry",
    "clock",
    "retina",
    "cell",
    "microaneurysms",
    "shepp_logan_phantom",
    "colorwheel",
    "logo",
    "stereo_motorcycle",
    "checkerboard",
)
BUILTIN_TEXTURES = ("brick", "gravel", "grass")

_COIL_RE = re.compile(r"^obj(\d+)__(\d+)\.png$", re.IGNORECASE)

Range = tuple[float, float]


def _check_range(name: str, value: Sequence[float], *, lo: float | None = None) -> None:
    if len(value) != 2 or not all(math.isfinite(float(v)) for v in value):
        raise ValueError(f"{name}: expected two finite numbers (low, high), got {value!r}")
    if value[0] > value[1]:
        raise ValueError(f"{name}: low {value[0]} is above high {value[1]}")
    if lo is not None and value[0] < lo:
        raise ValueError(f"{name}: must be >= {lo}, got {value!r}")


@dataclass(frozen=True)
class SceneParams:
    """How scenes look: geometry, clutter and camera effects (defaults: see docs/scenes.md).

    Ranges are ``(low, high)`` drawn uniformly per image.
    """

    width_px: int = 320
    height_px: int = 240
    # --- coil: table-top scenes
    coil_frame_px: int = 128  # COIL frames are resampled to this size (some are 32 px)
    learn_scale: float = 1.0  # size of the COIL frame in the view when learning (x coil_frame_px)
    test_scale: Range = (0.85, 1.15)  # relative to learn_scale
    learn_arc_deg: float = 90.0  # learning views spread evenly over this arc of object rotation
    test_arc_margin_deg: float = 20.0  # test views: learning arc widened by this on each side
    test_y_offset_px: float = 40.0  # test centres at most this far above/below the centre row
    distractors: tuple[int, int] = (2, 4)  # other COIL objects per image
    distractor_scale: Range = (0.6, 1.0)
    max_overlap: float = 0.15  # of the target's box a distractor may cover
    # True: an object keeps its place (backdrop, table, neighbours) in every view, seen by a
    # camera that orbits the object by the view's turn of angle (parallax); False: new
    # clutter in each view
    same_place: bool = False
    place_backdrop_depth: float = 1.0  # backdrop behind the object, in camera distances
    place_neighbour_depth: Range = (-0.2, 0.4)  # neighbours behind (+) or before the object
    mask_threshold: float = 12.0  # grey levels above the COIL background level
    # --- paintings: museum walls
    fov_deg: float = 60.0  # horizontal field of view of the camera (seeds: 60 degrees)
    painting_size_m: Range = (0.7, 1.0)  # longest side of a painting
    learn_distance_m: Range = (1.8, 2.2)
    test_distance_m: Range = (1.6, 2.6)
    learn_yaw_deg: float = 10.0  # max |yaw| when learning
    test_yaw_deg: float = 35.0  # max |yaw| when testing
    neighbour_gap_m: Range = (0.3, 0.7)
    neighbours_per_side: tuple[int, int] = (1, 2)
    frame_m: Range = (0.03, 0.08)
    px_per_m: float = 160.0  # resolution of the wall plane
    # True (the seeds' museum: test images recorded where the artworks hang): a painting keeps
    # its wall and neighbours in every view; False: a new wall and neighbours in each view
    same_hanging: bool = True
    # --- camera effects
    learn_jitter_px: float = 0.0  # teacher's centring error (0: exactly centred)
    learn_noise_sd: float = 2.0
    learn_gain: Range = (0.95, 1.05)
    test_noise_sd: Range = (2.0, 6.0)
    test_gain: Range = (0.75, 1.25)
    test_gamma: Range = (0.8, 1.25)
    test_gradient: float = 0.25  # max relative illumination change across the frame
    test_blur_sd_px: Range = (0.0, 1.0)
    # --- museum test views only: varnish glare and visitors walking in front
    glare_prob: float = 0.3
    glare_level: Range = (40.0, 110.0)  # grey levels added at the glare's peak
    occluder_prob: float = 0.25
    occluder_cover: Range = (0.1, 0.35)  # fraction of the painting's width hidden

    def __post_init__(self) -> None:
        for name in ("width_px", "height_px", "coil_frame_px"):
            if not 16 <= int(getattr(self, name)) <= 4096:
                raise ValueError(f"{name}: must be in 16..4096, got {getattr(self, name)}")
        if not self.px_per_m <= 2000:  # the wall plane is drawn at this resolution
            raise ValueError(f"px_per_m: must be <= 2000, got {self.px_per_m}")
        for name in ("learn_scale", "fov_deg", "px_per_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        if not self.fov_deg < 150:
            raise ValueError(f"fov_deg: must be < 150, got {self.fov_deg}")
        for name in (
            "learn_arc_deg",
            "test_arc_margin_deg",
            "test_y_offset_px",
            "learn_jitter_px",
            "learn_noise_sd",
            "test_gradient",
            "mask_threshold",
        ):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)}")
        if self.learn_arc_deg > 360:
            raise ValueError(f"learn_arc_deg: must be <= 360, got {self.learn_arc_deg}")
        if not self.place_backdrop_depth >= 0:
            raise ValueError(f"place_backdrop_depth: must be >= 0, got {self.place_backdrop_depth}")
        _check_range("place_neighbour_depth", self.place_neighbour_depth, lo=-0.5)
        if not 0 <= self.max_overlap <= 1:
            raise ValueError(f"max_overlap: must be in [0, 1], got {self.max_overlap}")
        for name in ("glare_prob", "occluder_prob"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"{name}: must be in [0, 1], got {getattr(self, name)}")
        _check_range("glare_level", self.glare_level, lo=0)
        _check_range("occluder_cover", self.occluder_cover, lo=0)
        if self.occluder_cover[1] > 1:
            raise ValueError(f"occluder_cover: must be <= 1, got {self.occluder_cover}")
        if self.test_gradient >= 1:
            raise ValueError(f"test_gradient: must be < 1, got {self.test_gradient}")
        for name in ("learn_yaw_deg", "test_yaw_deg"):
            if not 0 <= getattr(self, name) < 55:
                raise ValueError(f"{name}: must be in [0, 55) degrees, got {getattr(self, name)}")
        for name in (
            "test_scale",
            "distractor_scale",
            "painting_size_m",
            "test_gain",
            "learn_gain",
        ):
            _check_range(name, getattr(self, name), lo=1e-3)
        for name in ("learn_distance_m", "test_distance_m"):
            _check_range(name, getattr(self, name), lo=0.3)
        for name in ("test_gamma",):
            _check_range(name, getattr(self, name), lo=0.1)
        for name in (
            "neighbour_gap_m",
            "frame_m",
            "test_noise_sd",
            "test_blur_sd_px",
            "distractors",
            "neighbours_per_side",
        ):
            _check_range(name, getattr(self, name), lo=0)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> SceneParams:
        """Parameters from a mapping, e.g. the ``params`` of a ``scenes.json`` (lists -> ranges)."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ValueError(f"{unknown[0]}: not a scene parameter")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})  # type: ignore[arg-type]

    @property
    def focal_px(self) -> float:
        """Focal length in pixels of the pinhole camera (from the field of view)."""
        return (self.width_px / 2) / math.tan(math.radians(self.fov_deg) / 2)


@dataclass(frozen=True)
class SceneObject:
    """One object of a benchmark: its name (the CSV ``object`` column), label and source."""

    name: str
    label: str
    source: str


@dataclass(frozen=True)
class SceneSet:
    """What :func:`build_scenes` wrote: the CSVs, the description and the objects."""

    out_dir: Path
    learn_csv: Path
    test_csv: Path
    json_path: Path
    objects: tuple[SceneObject, ...]
    n_learn: int
    n_test: int
    labels: tuple[str, ...] = field(default=LABELS)
