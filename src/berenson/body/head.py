"""The expressive head: 9 servos, four expression poses, smooth timed transitions.

9 degrees of freedom (seeds): 4 eyebrows, 3 mouth, head (front) tilt, eyes tilt. The face
shows the temporal integration of the feeling state EI (MODEL section 3): a leaky integrator
over the brain's per-value feeling vectors; the expression is its strongest value once above
a threshold (neutral otherwise), and a change starts a smooth timed move to the new pose.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

#: The nine degrees of freedom, in SSC-32 channel order by default.
DOFS = (
    "brow_left_inner",
    "brow_left_outer",
    "brow_right_inner",
    "brow_right_outer",
    "mouth_left",
    "mouth_right",
    "jaw",
    "head_tilt",
    "eyes_tilt",
)
EXPRESSIONS = ("joy", "sadness", "neutral", "surprise")
#: Emotional value (brain label) -> expression shown.
VALUE_TO_EXPRESSION = {
    "positive": "joy",
    "negative": "sadness",
    "neutral": "neutral",
    "surprise": "surprise",
}
EXPRESSION_TO_VALUE = {v: k for k, v in VALUE_TO_EXPRESSION.items()}

# Servo pulses (us), 1500 = centre. Brows: larger = raised; mouth corners: larger = up;
# jaw: larger = open; head/eyes tilt: larger = up.
POSES: dict[str, tuple[int, ...]] = {
    "neutral": (1500, 1500, 1500, 1500, 1500, 1500, 1500, 1500, 1500),
    "joy": (1600, 1650, 1600, 1650, 1900, 1900, 1650, 1600, 1550),
    "sadness": (1750, 1200, 1750, 1200, 1100, 1100, 1450, 1250, 1300),
    "surprise": (1950, 1950, 1950, 1950, 1500, 1500, 2100, 1650, 1700),
}


@dataclass(frozen=True)
class HeadParams:
    """Head wiring, limits and dynamics.

    Attributes
    ----------
    channels : SSC-32 channel of each DoF (in ``DOFS`` order).
    min_us, max_us : servo pulse limits (commands are clamped into them).
    transition_s : duration of a move from one pose to the next.
    feeling_tau_s : time constant of the feeling integration.
    threshold : integrated strength a value needs to show (below it: neutral).
    show_doubt : show when the views are ambiguous (the seeds' future work): while the
        integrated ambiguity (share of ambiguous views, same time constant) is at least
        ``doubt_threshold``, the brows go asymmetric by ``doubt_us`` over the expression.
    """

    channels: tuple[int, ...] = tuple(range(9))
    min_us: int = 900
    max_us: int = 2100
    transition_s: float = 0.6
    feeling_tau_s: float = 1.0
    threshold: float = 0.35
    show_doubt: bool = False
    doubt_threshold: float = 0.15
    doubt_us: int = 250

    def __post_init__(self) -> None:
        if len(self.channels) != len(DOFS):
            raise ValueError(f"channels must list {len(DOFS)} channels")
        if len(set(self.channels)) != len(self.channels) or not all(
            0 <= c <= 31 for c in self.channels
        ):
            raise ValueError("channels must be distinct SSC-32 channels 0..31")
        if not 500 <= self.min_us < self.max_us <= 2500:
            raise ValueError("min_us/max_us must satisfy 500 <= min_us < max_us <= 2500")
        for name in ("transition_s", "feeling_tau_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if not 0 <= self.threshold <= 1:
            raise ValueError("threshold must be in [0, 1]")
        if not 0 < self.doubt_threshold <= 1:
            raise ValueError("doubt_threshold must be in (0, 1]")
        if not 0 <= self.doubt_us <= 500:
            raise ValueError("doubt_us must be in [0, 500]")


#: The doubt cue added over any expression (x doubt_us): one brow up, the other down.
DOUBT = np.array((1.0, 1.0, -1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0))


def pose_us(expression: str) -> np.ndarray:
    """Servo pulses of an expression, in ``DOFS`` order."""
    if expression not in POSES:
        raise ValueError(f"unknown expression {expression!r}; expected one of {EXPRESSIONS}")
    return np.array(POSES[expression], dtype=float)


def smoothstep(s: float) -> float:
    """Minimum-jerk profile on [0, 1] (zero speed and acceleration at both ends)."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


@dataclass
class Head:
    """Head state: integrated feeling, shown expression and the move in progress."""

    params: HeadParams = field(default_factory=HeadParams)
    labels: Sequence[str] = ("positive", "negative", "neutral", "surprise")
    expression: str = "neutral"
    feeling: np.ndarray = field(default=None)  # type: ignore[assignment]
    _from: np.ndarray = field(default=None, repr=False)  # type: ignore[assignment]
    _to: np.ndarray = field(default=None, repr=False)  # type: ignore[assignment]
    _t_start: float = 0.0
    _t: float = 0.0
    doubt: float = 0.0  # integrated ambiguity
    doubtful: bool = False  # the doubt level is at its threshold (shown if show_doubt)
    _doubt_from: float = 0.0
    _doubt_t0: float = 0.0

    def __post_init__(self) -> None:
        if self.feeling is None:
            self.feeling = np.zeros(len(self.labels))
        self._from = pose_us(self.expression)
        self._to = self._from.copy()

    def set_expression(self, expression: str) -> bool:
        """Start a timed move to ``expression``; return True when it changed."""
        if expression == self.expression:
            return False
        self._from = self.positions_us()
        self._to = pose_us(expression)
        self._t_start = self._t
        self.expression = expression
        return True

    def update(
        self, feeling: np.ndarray | None, dt_s: float, *, ambiguity: float | None = None
    ) -> bool:
        """Integrate one feeling vector over ``dt_s`` (None: no new view) and the views'
        ambiguity (share of ambiguous views; None: none); True if the face changes."""
        p = self.params
        self._t += dt_s
        k = 1.0 - math.exp(-dt_s / p.feeling_tau_s)
        target = (
            np.zeros_like(self.feeling) if feeling is None else np.asarray(feeling, dtype=float)
        )
        self.feeling += k * (target - self.feeling)
        self.doubt += k * ((0.0 if ambiguity is None else float(ambiguity)) - self.doubt)
        doubtful = self.doubt >= p.doubt_threshold
        cue = False
        if doubtful != self.doubtful:
            self._doubt_from = self._doubt_weight()
            self._doubt_t0 = self._t
            self.doubtful = doubtful
            cue = p.show_doubt
        i = int(np.argmax(self.feeling))
        value = self.labels[i] if self.feeling[i] >= p.threshold else "neutral"
        return self.set_expression(VALUE_TO_EXPRESSION.get(value, "neutral")) or cue

    def _doubt_weight(self) -> float:
        """How much of the doubt cue is shown now (0..1, on its way in or out)."""
        if not self.params.show_doubt:
            return 0.0
        s = smoothstep((self._t - self._doubt_t0) / self.params.transition_s)
        to = 1.0 if self.doubtful else 0.0
        return self._doubt_from + (to - self._doubt_from) * s

    @property
    def value(self) -> str:
        """The emotional value the face shows now."""
        return EXPRESSION_TO_VALUE[self.expression]

    def positions_us(self) -> np.ndarray:
        """Servo pulses now (on the way along the current move), clamped to the limits."""
        s = smoothstep((self._t - self._t_start) / self.params.transition_s)
        pos = self._from + (self._to - self._from) * s
        if self.params.show_doubt:
            pos = pos + self._doubt_weight() * self.params.doubt_us * DOUBT
        return np.clip(pos, self.params.min_us, self.params.max_us)

    def servo_command(self) -> dict[int, int]:
        """Channel -> target pulse of the current pose (what the SSC-32 is sent)."""
        tgt = self._to
        if self.params.show_doubt and self.doubtful:
            tgt = tgt + self.params.doubt_us * DOUBT
        tgt = np.clip(tgt, self.params.min_us, self.params.max_us)
        return {int(c): int(round(v)) for c, v in zip(self.params.channels, tgt, strict=True)}

    def dof_positions(self) -> Mapping[str, float]:
        """DoF name -> pulse now (for drawing the face)."""
        return dict(zip(DOFS, map(float, self.positions_us()), strict=True))
