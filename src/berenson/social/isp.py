"""The ISP group: human face views -> the robot's internal state IS (Cond.1), and the fer file.

Equation (Paladyn seed, appendix)::

    dW_ij = eps1 * VF_i * (IS_j - ISP_j),      ISP_j = sum_i W_ij VF_i

The views are those of the museum front end, taken over the whole frame (no face detector,
no framing, as in the seeds' cited work): a SAW group categorises them (learning vigilance
while the game is played) and an LMS group (:class:`berenson.neural.lms.LMS`, no constant
neutral input: neutral is an internal state the robot shows) learns IS from the winner.
Views of the background are seen with every IS, so their ISP spreads over the four values;
views of the face dissociate by expression.

Use mode (test vigilance): each recognised view gives ``ISP = W . VF``; a frame's reading is
the sum over its views (``vote="sum"``, the what channel's summed votes) or one vote per view
for its strongest value (``vote="wta"``); :class:`FaceReader` integrates frames, like the
head's integration of EI, and the recognised expression FE is the WTA of the integral.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from berenson.brain.archive import check_numeric, read_archive, write_archive
from berenson.errors import BerensonError
from berenson.neural.lms import LMS, LMSParams
from berenson.neural.saw import SAW, SAWParams
from berenson.social.expressions import VALUES
from berenson.vision.frontend import FrontEnd, FrontEndParams, Views

FORMAT = "berenson-fer"
KIND = "fer"
FORMAT_VERSION = 1


def face_frontend() -> FrontEndParams:
    """The ISP's front end: the museum's, with the on-centre saliency filter."""
    return FrontEndParams(saliency_filter="on-centre")


@dataclass(frozen=True)
class ISPParams:
    """The ISP group and its reading.

    Parameters
    ----------
    eps1 : float
        LMS learning rate (the seeds' first-learning 0.3).
    n_learn : int
        Focus points per frame while the game is played (over the whole frame).
    n_test : int
        Focus points per frame in use mode (the front end's 15).
    vote : {"sum", "wta"}
        A frame's reading: the sum of its views' ISP (default), or one vote per view.
    region : {"whole", "central"}
        Where focus points are taken: over the whole frame (the seeds' cited work, default)
        or only in the front end's central area (its learning-mode box, 160 x 120 px by
        default; ``frontend.central_half_width_px`` / ``central_half_height_px`` 50 / 60 hold
        the eyes, nose and mouth of a face at arm's length), an option for a partner who
        keeps the face in the middle of the camera.
    frontend : the museum's front end with an on-centre saliency filter (:func:`face_frontend`):
        the seeds do not say which filter their face work used, and on the built-in kiosk
        case on-centre teaches as meant 82 % against 63 % for the museum's off-centre
        default (docs/social-referencing.md); ``saliency_filter="off-centre"`` stays
        selectable.
    saw : the SAW (the seeds' 500 neurons).
    """

    eps1: float = 0.3
    n_learn: int = 10
    n_test: int = 15
    vote: Literal["sum", "wta"] = "sum"
    region: Literal["whole", "central"] = "whole"
    frontend: FrontEndParams = field(default_factory=face_frontend)
    saw: SAWParams = field(default_factory=SAWParams)

    def __post_init__(self) -> None:
        if not 0.0 < self.eps1 <= 1.0:
            raise ValueError(f"eps1 must be in (0, 1], got {self.eps1}")
        if self.n_learn < 1 or self.n_test < 1:
            raise ValueError("n_learn and n_test must be >= 1")
        if self.vote not in ("sum", "wta"):
            raise ValueError(f"vote must be sum or wta, got {self.vote!r}")
        if self.region not in ("whole", "central"):
            raise ValueError(f"region must be whole or central, got {self.region!r}")
        if self.saw.n_inputs != self.frontend.n_view:
            raise ValueError("saw.n_inputs must equal the front end's view size")

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able dict."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ISPParams:
        """Inverse of :meth:`to_dict`."""
        d = dict(d)
        fe = dataclasses.replace(face_frontend(), **d.pop("frontend", {}))
        saw = SAWParams(**d.pop("saw", {}))
        return cls(frontend=fe, saw=saw, **d)


def isp_update(weights: np.ndarray, vf: np.ndarray, is_: np.ndarray, eps1: float) -> np.ndarray:
    """One step of the seeds' rule, dense: ``W + eps1 * VF (IS - W^T VF)`` (a new array)."""
    w = np.asarray(weights, dtype=float)
    v = np.asarray(vf, dtype=float)
    return w + eps1 * np.outer(v, np.asarray(is_, dtype=float) - v @ w)


class ISP:
    """The face-expression group: SAW over face views and the LMS towards IS."""

    def __init__(self, params: ISPParams | None = None) -> None:
        self.params = params or ISPParams()
        p = self.params
        self.frontend = FrontEnd(p.frontend)
        self.saw = SAW(p.saw)
        self.lms = LMS(LMSParams(p.saw.n_max, len(VALUES), p.eps1, None))
        self.n_frames_ = 0
        self.info: dict[str, Any] = {}

    @property
    def n_neurons(self) -> int:
        """Recruited SAW neurons."""
        return self.saw.n_used

    def views(self, frame: np.ndarray, *, learning: bool) -> Views:
        """The frame's focus-point views (``n_learn`` or ``n_test`` of them, in ``region``)."""
        p = self.params
        n = p.n_learn if learning else p.n_test
        return self.frontend.extract(frame, n_points=n, learning=p.region == "central")

    # -- learning (the game) -----------------------------------------------------------
    def learn_frame(self, frame: np.ndarray, is_value: str) -> int:
        """Learn one frame seen while the robot's IS is ``is_value``; neurons recruited."""
        return self.learn_views(self.views(frame, learning=True), VALUES.index(is_value))

    def learn_views(self, views: Views, is_index: int) -> int:
        """:meth:`learn_frame` on views already extracted."""
        target = np.zeros(len(VALUES))
        target[is_index] = 1.0
        recruited = 0
        for v in views.views:
            step = self.saw.learn(v)
            if step.recycled:
                self.lms.weights_[step.winner] = 0.0
            recruited += step.recruited
            self.lms.learn_sparse(step.winner, step.vf, target=target)
        self.n_frames_ += 1
        return recruited

    # -- use mode ----------------------------------------------------------------------
    def view_isp(self, views: Views) -> np.ndarray:
        """``ISP`` of each view ``(k, 4)`` (0 where the view is not recognised)."""
        win, vf = self.saw.recognise(views.views)
        return self.lms.output_sparse(win, vf)

    def frame_votes(self, frame: np.ndarray | Views) -> np.ndarray:
        """A frame's reading ``(4,)``: summed ISP of its views, or one vote per view."""
        views = frame if isinstance(frame, Views) else self.views(frame, learning=False)
        isp = self.view_isp(views)
        if self.params.vote == "wta":
            ok = np.abs(isp).sum(axis=1) > 0
            return np.bincount(np.argmax(isp[ok], axis=1), minlength=len(VALUES)).astype(float)
        return isp.sum(axis=0)

    def read(self, frames: list[np.ndarray]) -> str:
        """The recognised expression FE over ``frames`` (WTA of the summed readings)."""
        r = FaceReader(self)
        for f in frames:
            r.observe(f)
        return r.value

    # -- persistence -------------------------------------------------------------------
    def save(self, path: str | Path) -> None:
        """Write the ISP brain to ``path`` (.npz, no pickle, JSON metadata), atomically."""
        n = self.saw.n_used
        meta = {
            "format": FORMAT,
            "kind": KIND,
            "format_version": FORMAT_VERSION,
            "values": list(VALUES),
            "params": self.params.to_dict(),
            "n_neurons": n,
            "n_frames": self.n_frames_,
            "info": self.info,
        }
        arrays = {
            "saw_weights": self.saw.weights_[:n],
            "saw_last_win": self.saw.last_win_[:n],
            "isp_weights": self.lms.weights_[:n],
        }
        write_archive(path, meta, arrays)

    @classmethod
    def load(cls, path: str | Path) -> ISP:
        """Read a fer file written by :meth:`save`; one-line BerensonError on any problem."""
        p = Path(path)
        if not p.exists():
            raise BerensonError("no such fer file", path=p)
        if p.is_dir():
            raise BerensonError("is a folder, not a fer file", path=p)
        meta, arrays = read_archive(p, kind="fer")
        if not isinstance(meta, dict):
            raise BerensonError("not a fer file", path=p)
        if meta.get("format") == "berenson-brain":
            raise BerensonError(
                "is a brain file (berenson learn), not a fer file (berenson imitation)", path=p
            )
        if meta.get("format") != FORMAT or meta.get("kind") != KIND:
            raise BerensonError(f"not a fer file (kind {meta.get('kind')!r})", path=p)
        if meta.get("format_version") != FORMAT_VERSION:
            raise BerensonError(
                f"fer format version {meta.get('format_version')} is not supported "
                f"(this berenson reads version {FORMAT_VERSION})",
                path=p,
            )
        try:
            if tuple(meta["values"]) != VALUES:
                raise ValueError(f"values {meta['values']}")
            isp = cls(ISPParams.from_dict(meta["params"]))
            n = int(meta["n_neurons"])
            check_numeric(arrays, ("saw_weights", "saw_last_win", "isp_weights"))
            isp.saw.set_weights(arrays["saw_weights"])
            if isp.saw.n_used != n or arrays["isp_weights"].shape != (n, len(VALUES)):
                raise ValueError("neuron count mismatch")
            isp.saw.last_win_[:n] = arrays["saw_last_win"]
            isp.saw.step_ = int(arrays["saw_last_win"].max(initial=0))
            isp.lms.weights_[:n] = arrays["isp_weights"]
            isp.n_frames_ = int(meta.get("n_frames", 0))
            isp.info = dict(meta.get("info") or {})
        except (KeyError, TypeError, ValueError) as exc:
            raise BerensonError(f"inconsistent fer file ({exc})", path=p) from None
        return isp


class FaceReader:
    """Use mode, frame by frame: integrates the ISP readings of the frames it observes.

    ``tau_frames`` None sums every frame since :meth:`reset` (default); a number makes a
    leaky integrator with that time constant in frames (a live reading that follows changes).
    """

    def __init__(self, isp: ISP, *, tau_frames: float | None = None) -> None:
        if tau_frames is not None and not tau_frames > 0:
            raise ValueError("tau_frames must be > 0")
        self.isp = isp
        self.tau_frames = tau_frames
        self.reset()

    def reset(self) -> None:
        """Forget the frames seen."""
        self.integral = np.zeros(len(VALUES))
        self.n_frames = 0

    def observe(self, frame: np.ndarray | Views) -> str:
        """Add one frame; return the expression recognised so far."""
        votes = self.isp.frame_votes(frame)
        if self.tau_frames is None:
            self.integral += votes
        else:
            a = 1.0 / self.tau_frames
            self.integral = (1.0 - a) * self.integral + a * votes
        self.n_frames += 1
        return self.value

    @property
    def value(self) -> str:
        """The recognised expression FE (WTA over the integral; neutral when nothing seen)."""
        if not np.any(self.integral > 0):
            return "neutral"
        return VALUES[int(np.argmax(self.integral))]
