"""The brain: what (SAW + value LMS) and where (theta_L LMS + voting) on focus-point views.

A :class:`Brain` learns from (image, value, optional centre) and answers for an image with
the winning value, the winning position and the per-view details. It is saved to a single
``.npz`` file (no pickle) with JSON metadata carrying a format version.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from berenson.brain.archive import (  # noqa: F401  (check_archive, limits: served here too)
    MAX_BRAIN_ARRAY_BYTES,
    MAX_BRAIN_ARRAYS,
    check_archive,
    check_numeric,
    read_archive,
    write_archive,
)
from berenson.brain.where import (
    READOUTS,
    Fields,
    Model,
    Readout,
    WhereParams,
    canonical_model,
    centre_index,
    fields,
    fields_joint,
    position_in_row,
    vote_table,
    what_label,
)
from berenson.errors import BerensonError
from berenson.neural.lms import LMS, LMSParams
from berenson.neural.population_code import PopulationCode
from berenson.neural.saw import SAW, SAWParams
from berenson.vision.frontend import FrontEnd, FrontEndParams, Views

FORMAT = "berenson-brain"
FORMAT_VERSION = 1
EMOTIONAL_VALUES = ("positive", "negative", "neutral", "surprise")


@dataclass(frozen=True)
class BrainParams:
    """Everything a brain needs besides what it learned.

    Parameters
    ----------
    model : {"nm", "npvi", "pvi", "pi", "om-valence"}
        Where the position comes from (MODEL.md section 4): ``nm`` (the seeds' new model:
        value modulation, normalisation and competition), the ablation steps ``npvi``
        (without competition) and ``pvi`` (value modulation only), ``pi`` (the seeds' old
        model OM: the position integration weighted by the views' what activity, no value;
        ``om`` is accepted as its alias) and ``om-valence`` (the first implementation's OM:
        ``PVI`` read by its overall winner, whatever ``readout`` says).
    readout : {"what", "where-winner"}
        ``what`` (the seeds): the label is the what channel's answer (WTA over the summed
        OEV of the recognised views), the same for every model, and the position is the
        peak of the model's field in the label's row. ``where-winner`` (the first
        implementation): the overall (value, position) winner of the model's field gives
        both (``pi`` carries no value and keeps the what label).
    eps1 : float
        Learning rate of the value and position LMS (0.3 for a first learning).
    neutral_factor : float
        The constant neutral input learns this much slower (1e-4: 10 000 times).
    value_readout : {"oev", "wta"}
        What a view votes with: its value vector ``OEV`` (rectified), or the one-hot ``EI``
        after the WTA.
    ambiguity_margin : float
        A recognised view is *ambiguous* when its runner-up neuron is recognised too, within
        this much ``net`` of the winner, and carries another value (the seeds' future work:
        "several near-equal VF activities"); see :attr:`Answer.ambiguity`.
    """

    model: Model = "nm"
    readout: Readout = "what"
    eps1: float = 0.3
    neutral_factor: float = 1e-4
    value_readout: Literal["oev", "wta"] = "oev"
    ambiguity_margin: float = 0.01
    frontend: FrontEndParams = field(default_factory=FrontEndParams)
    saw: SAWParams = field(default_factory=SAWParams)
    where: WhereParams = field(default_factory=WhereParams)

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", canonical_model(self.model))
        if self.readout not in READOUTS:
            raise ValueError(f"readout must be one of {', '.join(READOUTS)}, got {self.readout!r}")
        if not 0.0 < self.eps1 <= 1.0:
            raise ValueError(f"eps1 must be in (0, 1], got {self.eps1}")
        if not 0.0 <= self.neutral_factor <= 1.0:
            raise ValueError(f"neutral_factor must be in [0, 1], got {self.neutral_factor}")
        if not self.ambiguity_margin >= 0.0:
            raise ValueError(f"ambiguity_margin must be >= 0, got {self.ambiguity_margin}")
        if self.value_readout not in ("oev", "wta"):
            raise ValueError(f"value_readout must be oev or wta, got {self.value_readout!r}")
        if self.saw.n_inputs != self.frontend.n_view:
            raise ValueError(
                f"saw.n_inputs ({self.saw.n_inputs}) must equal the view size "
                f"({self.frontend.n_view} = n_rings x n_angles)"
            )

    def replace(self, **changes: object) -> BrainParams:
        """A copy with some fields changed (nested: ``where=WhereParams(...)``)."""
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]

    def to_dict(self) -> dict:
        """Plain JSON-able dict."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> BrainParams:
        """Inverse of :meth:`to_dict` (unknown keys are an error)."""
        d = dict(d)
        fe = FrontEndParams(**d.pop("frontend", {}))
        saw = SAWParams(**d.pop("saw", {}))
        where = WhereParams(**d.pop("where", {}))
        return cls(frontend=fe, saw=saw, where=where, **d)


@dataclass
class Answer:
    """What the brain says of one image (positions in pixels of the working frame).

    Attributes
    ----------
    label : str or None
        Winning value (None when no view was recognised).
    label_index : int
    position : (x, y) or None
        Winning position.
    activity : float
        Activity of the model's field at the position.
    competition, competition_y : (E, M) arrays
        The model's fields on x and y (NM: competition; NPVI, PVI; PI: in the label's row).
    points : (k, 2) focus points; views : (k, N) their log-polar views
    point_labels : (k,) int, value index of each view after the WTA (-1: not recognised)
    point_values : (k, E) the value vector each view votes with
    votes : (k, 2) the object centre (x, y) each view votes for (NaN: no vote)
    neurons : (k,) recognised SAW neuron (-1: none)
    feeling : (E,) share of the recognised views whose feeling state (EI) is each value
    ambiguous : (k,) bool, views whose runner-up neuron is as good (within
        ``BrainParams.ambiguity_margin``) and carries another value
    ambiguity : share of the recognised views that are ambiguous (0 when none is recognised)
    """

    label: str | None
    label_index: int
    position: tuple[float, float] | None
    activity: float
    competition: np.ndarray
    competition_y: np.ndarray
    points: np.ndarray
    views: np.ndarray
    point_labels: np.ndarray
    point_values: np.ndarray
    votes: np.ndarray
    neurons: np.ndarray
    feeling: np.ndarray
    labels: tuple[str, ...] = ()
    ambiguous: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    ambiguity: float = 0.0

    def point_label_names(self) -> list[str | None]:
        """Value name of each focus point (None where not recognised)."""
        return [self.labels[i] if i >= 0 else None for i in self.point_labels]


@dataclass
class _Perception:
    views: Views
    neurons: np.ndarray
    vf: np.ndarray
    oev: np.ndarray  # (k, E)
    ei: np.ndarray  # (k,) WTA of OEV, -1 where not recognised
    cx: np.ndarray  # voted centre index on x (NaN when not recognised)
    cy: np.ndarray
    ambiguous: np.ndarray  # (k,) bool
    fields: tuple | None = None  # (values, x Fields, y Fields or None, label), built once
    gx: np.ndarray | None = None  # (k, M_x) vote bumps looked up (None: computed from cx)
    gy: np.ndarray | None = None


class Brain:
    """Berenson's visual brain: learns values and positions of local views, answers images.

    Parameters
    ----------
    params : BrainParams, optional
    labels : sequence of str
        The values to learn (default: positive, negative, neutral, surprise). Any strings
        work (object names, for instance); "neutral", if present, gets the constant input.
    """

    def __init__(
        self, params: BrainParams | None = None, labels: Sequence[str] = EMOTIONAL_VALUES
    ) -> None:
        self.params = params or BrainParams()
        labels = tuple(str(x) for x in labels)
        if not labels:
            raise ValueError("labels must not be empty")
        if len(set(labels)) != len(labels):
            raise ValueError(f"labels must be unique, got {labels}")
        self.labels = labels
        p = self.params
        self.frontend = FrontEnd(p.frontend)
        self.saw = SAW(p.saw)
        neutral = labels.index("neutral") if "neutral" in labels else None
        n = p.saw.n_max
        self.values = LMS(LMSParams(n, len(labels), p.eps1, neutral, p.neutral_factor))
        self.code_x = PopulationCode(p.where.m_x, p.frontend.width_px, p.where.sigma)
        self.code_y = PopulationCode(p.where.m_y, p.frontend.height_px, p.where.sigma)
        self.theta_lx = LMS(LMSParams(n, p.where.m_x, p.eps1))
        self.theta_ly = LMS(LMSParams(n, p.where.m_y, p.eps1))
        self.n_learned_ = 0  # learning images seen

    # -- helpers -----------------------------------------------------------------------
    @property
    def n_neurons(self) -> int:
        """Recruited SAW neurons."""
        return self.saw.n_used

    def label_index(self, label: str) -> int:
        """Index of a value; ValueError if unknown."""
        try:
            return self.labels.index(label)
        except ValueError:
            raise ValueError(f"unknown label {label!r}; known: {', '.join(self.labels)}") from None

    def copy(self) -> Brain:
        """An independent deep copy (for robot populations)."""
        new = Brain(self.params, self.labels)
        new.saw = self.saw.copy()
        new.values = self.values.copy()
        new.theta_lx = self.theta_lx.copy()
        new.theta_ly = self.theta_ly.copy()
        new.n_learned_ = self.n_learned_
        return new

    # -- learning ----------------------------------------------------------------------
    def learn(
        self,
        image: np.ndarray,
        label: str,
        centre: tuple[float, float] | None = None,
        *,
        eps1: float | None = None,
        neutral_speedup: float = 1.0,
    ) -> int:
        """Learn one teaching image: its central views get ``label`` and their positions.

        Parameters
        ----------
        image : array
            The camera image (any size; resampled to the working frame).
        label : str
            The value to associate (one of ``labels``).
        centre : (x, y), optional
            The object's centre in pixels of ``image`` (None: the image centre, i.e. the
            teacher centred the object).
        eps1 : float, optional
            Learning rate for this image (default ``params.eps1``).
        neutral_speedup : float
            Multiplies the constant neutral association (the operator's speed-up).

        Returns
        -------
        int
            Number of neurons recruited by this image.
        """
        e = self.label_index(label)
        views = self.frontend.extract(image, learning=True)
        return self.learn_views(views, e, centre, eps1=eps1, neutral_speedup=neutral_speedup)

    def learn_views(
        self,
        views: Views,
        label_index: int,
        centre: tuple[float, float] | None = None,
        *,
        eps1: float | None = None,
        neutral_speedup: float = 1.0,
    ) -> int:
        """:meth:`learn` on views already extracted (``centre`` in original-image pixels)."""
        fp = self.params.frontend
        if centre is None:
            cx, cy = (fp.width_px - 1) / 2.0, (fp.height_px - 1) / 2.0
        else:
            cx, cy = float(centre[0]) * views.scale[0], float(centre[1]) * views.scale[1]
        target_ev = np.zeros(len(self.labels))
        target_ev[label_index] = 1.0
        # positions as if the object had been centred
        rel_x = views.points[:, 0] - cx + (fp.width_px - 1) / 2.0
        rel_y = views.points[:, 1] - cy + (fp.height_px - 1) / 2.0
        tx = self.code_x.encode(rel_x)
        ty = self.code_y.encode(rel_y)
        recruited = 0
        for i in range(len(views)):
            step = self.saw.learn(views.views[i])
            if step.recycled:
                for g in (self.values, self.theta_lx, self.theta_ly):
                    g.weights_[step.winner] = 0.0
            recruited += step.recruited
            self.values.learn_sparse(
                step.winner, step.vf, target=target_ev, eps=eps1, neutral_speedup=neutral_speedup
            )
            self.theta_lx.learn_sparse(step.winner, step.vf, target=tx[i], eps=eps1)
            self.theta_ly.learn_sparse(step.winner, step.vf, target=ty[i], eps=eps1)
        self.n_learned_ += 1
        return recruited

    # -- perception --------------------------------------------------------------------
    def _perceive(self, image: np.ndarray, n_points: int | None) -> _Perception:
        views = self.frontend.extract(image, n_points=n_points, learning=False)
        return self._perceive_views(views)

    def _perceive_views(self, views: Views) -> _Perception:
        gamma = self.saw.params.vigilance_test
        neurons, vf, second, net2 = self.saw.recognise_two(views.views)
        oev = self.values.output_sparse(neurons, vf)
        ok = neurons >= 0
        ei = np.where(ok, oev.argmax(axis=1), -1) if len(oev) else np.zeros(0, np.int64)
        # vf is the winner's net wherever it is recognised (the only views that can be ambiguous)
        rival = (second >= 0) & (net2 > gamma) & (vf - net2 <= self.params.ambiguity_margin)
        if rival.any():
            e2 = self.values.weights_[np.maximum(second, 0)].argmax(axis=1)
            ambiguous = ok & rival & (e2 != ei)
        else:
            ambiguous = np.zeros(len(ei), dtype=bool)
        j = np.maximum(neurons, 0)
        lx = self.theta_lx.weights_[j].argmax(axis=1)
        ly = self.theta_ly.weights_[j].argmax(axis=1)
        w = self.params.where
        if not len(views):
            nan = np.zeros(0)
            return _Perception(views, neurons, vf, oev, ei, nan, nan.copy(), ambiguous)
        fp = self.params.frontend
        tx = vote_table(w.m_x, self.code_x.extent_px, fp.width_px, w.sigma, w.circular)
        ty = vote_table(w.m_y, self.code_y.extent_px, fp.height_px, w.sigma, w.circular)
        xi, yi = tx.pixels(views.points[:, 0]), ty.pixels(views.points[:, 1])
        if xi is not None and yi is not None:  # focus points: integer pixels of the frame
            cx, gx = tx.lookup(xi, lx)
            cy, gy = ty.lookup(yi, ly)
            cx, cy = np.where(ok, cx, np.nan), np.where(ok, cy, np.nan)
            return _Perception(views, neurons, vf, oev, ei, cx, cy, ambiguous, None, gx, gy)
        dx = self.code_x.to_index(views.points[:, 0])
        dy = self.code_y.to_index(views.points[:, 1])
        cx = np.where(ok, centre_index(dx, lx, w.m_x, circular=w.circular), np.nan)
        cy = np.where(ok, centre_index(dy, ly, w.m_y, circular=w.circular), np.nan)
        return _Perception(views, neurons, vf, oev, ei, cx, cy, ambiguous)

    def _vote_values(self, per: _Perception) -> np.ndarray:
        if self.params.value_readout == "wta":
            v = np.zeros_like(per.oev)
            ok = per.ei >= 0
            v[np.flatnonzero(ok), per.ei[ok]] = np.maximum(per.oev[ok, per.ei[ok]], 0.0)
            return v
        return np.maximum(per.oev, 0.0)

    def answer(
        self, image: np.ndarray, *, n_points: int | None = None, model: str | None = None
    ) -> Answer:
        """Test mode (vigilance 0.78, 15 points): the winning value and position."""
        return self.answer_models(image, n_points=n_points, models=(model or self.params.model,))[
            model or self.params.model
        ]

    def answer_models(
        self,
        image: np.ndarray,
        *,
        n_points: int | None = None,
        models: Sequence[str] = ("nm", "pi"),
    ) -> dict[str, Answer]:
        """Answers of several models from one perception of ``image`` (same views, votes,
        fields: the fields are computed once and each model reads its own).

        A model may name its readout too, ``"MODEL/READOUT"`` (``"nm/where-winner"``);
        otherwise ``params.readout`` applies. The answers are keyed by the names given.
        """
        return self.decide_models(self._perceive(image, n_points), models)

    def decide_models(self, per: _Perception, models: Sequence[str]) -> dict[str, Answer]:
        """:meth:`answer_models` on a perception already made."""
        out = {}
        for spec in models:
            model, _, readout = spec.partition("/")
            out[spec] = self._decide(per, model, readout or None)
        return out

    def _fields(self, per: _Perception) -> tuple:
        if per.fields is None:
            w = self.params.where
            values = self._vote_values(per)
            ok = per.ei >= 0
            act = np.where(ok, per.vf, 0.0)
            if w.field == "joint":
                fx = fields_joint(per.cx, per.cy, act, values, w.m_x, w.m_y, w,
                                  bumps_x=per.gx, bumps_y=per.gy)  # fmt: skip
                fy = None
            else:
                fx = fields(per.cx, act, values, w.m_x, w, bumps=per.gx)
                fy = fields(per.cy, act, values, w.m_y, w, bumps=per.gy)
            per.fields = (values, fx, fy, what_label(per.oev, ok))
        return per.fields

    def _decide(self, per: _Perception, model: str, readout: str | None = None) -> Answer:
        w = self.params.where
        model = canonical_model(model)
        readout = readout or self.params.readout
        if readout not in READOUTS:
            raise ValueError(f"readout must be one of {', '.join(READOUTS)}, got {readout!r}")
        values, fx, fy, what = self._fields(per)
        n_e = len(self.labels)
        where_winner = model == "om-valence" or (readout == "where-winner" and model != "pi")
        voted = fx.voted
        e, pos, activity = -1, None, 0.0
        fieldx = fx.field(model)
        if voted and where_winner and np.any(fx.pvi > 0):
            if fy is None:
                e, iy, ix = np.unravel_index(int(np.argmax(fieldx)), fieldx.shape)
            else:
                e, ix = divmod(int(fieldx.argmax()), fieldx.shape[1])
                iy = int(np.argmax(fy.field(model)[e]))
            e, idx = int(e), (int(ix), int(iy))
        elif voted and not where_winner and what >= 0:
            e = what
            if fy is None:
                idx = position_in_row(fx, model, e)
            else:
                px, py = position_in_row(fx, model, e), position_in_row(fy, model, e)
                idx = None if px is None or py is None else (px[0], py[0])
        else:
            idx = None
        if e >= 0 and idx is not None:
            ix, iy = idx
            pos = (float(self.code_x.to_px(ix)), float(self.code_y.to_px(iy)))
            row = 0 if model == "pi" else e
            activity = float(fieldx[row, iy, ix] if fy is None else fieldx[row, ix])
        label = self.labels[e] if e >= 0 else None

        def shown(f: Fields, m: int, axis: int) -> np.ndarray:
            out = f.field(model)
            if fy is None:  # marginal views of the 2-D field
                out = out.max(axis=axis)
            if model == "pi":
                full = np.zeros((n_e, m))
                if e >= 0:
                    full[e] = out[0]
                out = full
            return out if out.size else np.zeros((n_e, m))

        comp_x = shown(fx, w.m_x, 1)
        comp_y = shown(fy if fy is not None else fx, w.m_y, 2)
        k = len(per.views)
        ok = per.ei >= 0
        n_ok = int(np.count_nonzero(ok))
        feeling = np.zeros(len(self.labels))
        if n_ok:
            feeling = np.bincount(per.ei[ok], minlength=len(self.labels)) / n_ok
        if k:  # code_x.to_px(cx) and code_y.to_px(cy) side by side, in three calls
            votes = np.stack((per.cx, per.cy), axis=1)
            votes += 0.5
            votes *= (self.code_x.px_per_neuron, self.code_y.px_per_neuron)
        else:
            votes = np.zeros((0, 2))
        return Answer(
            label=label,
            label_index=e,
            position=pos,
            activity=activity,
            competition=comp_x,
            competition_y=comp_y,
            points=per.views.points,
            views=per.views.views,
            point_labels=per.ei,
            point_values=values,
            votes=votes,
            neurons=per.neurons,
            feeling=feeling,
            labels=self.labels,
            ambiguous=per.ambiguous,
            ambiguity=float(np.count_nonzero(per.ambiguous) / n_ok) if n_ok else 0.0,
        )

    def answer_views(self, views: Views, *, model: str | None = None) -> Answer:
        """:meth:`answer` on views already extracted (views depend on the image only, so a
        population of brains can share one extraction)."""
        return self._decide(self._perceive_views(views), model or self.params.model)

    def view_labels(self, views: Views) -> np.ndarray:
        """Value index of each view after the WTA (-1: not recognised), without voting."""
        return self._perceive_views(views).ei

    def scan(self, image: np.ndarray, *, n_points: int = 200) -> Answer:
        """Scan up to ``n_points`` focus points in saliency order (population study).

        The per-point values are in ``point_labels`` (the WTA of each view's value).
        """
        return self.answer(image, n_points=n_points)

    def observe(self, image: np.ndarray, *, neutral_speedup: float = 1.0) -> Answer:
        """Answer, and let the recognised views drift to neutral (no teaching signal)."""
        per = self._perceive(image, None)
        for j, a in zip(per.neurons, per.vf, strict=True):
            self.values.learn_sparse(int(j), float(a), target=None, neutral_speedup=neutral_speedup)
        return self._decide(per, self.params.model)

    # -- persistence -------------------------------------------------------------------
    def save(self, path: str | Path) -> None:
        """Write the brain to ``path`` (.npz, no pickle), atomically."""
        n = self.saw.n_used
        meta = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "labels": list(self.labels),
            "params": self.params.to_dict(),
            "n_neurons": n,
            "n_learned": self.n_learned_,
        }
        arrays = {
            "saw_weights": self.saw.weights_[:n],
            "saw_last_win": self.saw.last_win_[:n],
            "value_weights": self.values.weights_[:n],
            "theta_lx": self.theta_lx.weights_[:n],
            "theta_ly": self.theta_ly.weights_[:n],
        }
        write_archive(path, meta, arrays)

    @classmethod
    def load(cls, path: str | Path) -> Brain:
        """Read a brain written by :meth:`save`; one-line BerensonError on any problem."""
        p = Path(path)
        if not p.exists():
            raise BerensonError("no such brain file", path=p)
        meta, arrays = read_archive(p, kind="brain")
        if not isinstance(meta, dict) or meta.get("format") != FORMAT:
            raise BerensonError("not a berenson brain file", path=p)
        version = meta.get("format_version")
        if isinstance(version, bool) or not isinstance(version, int):
            raise BerensonError(f"brain format_version must be an integer, got {version!r}", path=p)
        if version != FORMAT_VERSION:
            raise BerensonError(
                f"brain format version {meta.get('format_version')} is not supported "
                f"(this berenson reads version {FORMAT_VERSION})",
                path=p,
            )
        try:
            params = BrainParams.from_dict(meta["params"])
            brain = cls(params, meta["labels"])
            n = int(meta["n_neurons"])
            need = ("saw_weights", "saw_last_win", "value_weights", "theta_lx", "theta_ly")
            missing = [k for k in need if k not in arrays]
            if missing:
                raise ValueError(f"missing arrays {missing}")
            check_numeric(arrays, need)
            brain.saw.set_weights(arrays["saw_weights"])
            brain.saw.last_win_[:n] = arrays["saw_last_win"]
            brain.saw.step_ = int(arrays["saw_last_win"].max(initial=0))
            for grp, key in (
                (brain.values, "value_weights"),
                (brain.theta_lx, "theta_lx"),
                (brain.theta_ly, "theta_ly"),
            ):
                a = arrays[key]
                if a.shape != (n, grp.weights_.shape[1]):
                    raise ValueError(f"{key} has shape {a.shape}")
                grp.weights_[:n] = a
            if brain.saw.n_used != n:
                raise ValueError("neuron count mismatch")
            brain.n_learned_ = int(meta.get("n_learned", 0))
        except (KeyError, TypeError, ValueError) as exc:
            raise BerensonError(f"inconsistent brain file ({exc})", path=p) from None
        return brain
