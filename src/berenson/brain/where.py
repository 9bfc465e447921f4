"""The where channel: pose by voting (MODEL.md section 4, RO-MAN seed eq. 5-16).

Each recognised view ``t`` seen at position ``d_t`` (neuron index of its focus point) was
learned at ``l_t = argmax(theta_L)`` (learned as if the object were centred). Its shifted
position ``theta_S`` peaks at the displacement ``ds_t = Circ(d_t - l_t)``; the object's
centre is the image centre moved by that displacement. This module builds the fields directly
over object-centre positions ``c_t = Circ(ref + d_t - l_t)`` (``ref`` is the image-centre
index), which is the seeds' ``PI`` re-indexed so that index means "pixel column".

- position integration ``PI(x) = sum_t G(x - c_t)`` (circular Gaussian ``G`` of peak 1)
- valence modulation ``PVI_e(x) = sum_t V_t(e) G(x - c_t)``
- normalisation ``NPVI_e(x) = PVI_e(x) / (sum_t G(x - c_t) + A)``
- competition ``C_e(x) = NPVI_e(x) - max_{a != e} NPVI_a(x)``
The readouts (MODEL.md section 4, corrected 2026-12-14):

- the label is the what channel's answer (WTA over the summed OEV of the recognised views),
  one label for every model; each model's position is the peak of its field in the label's
  row (:func:`fields` then :func:`position_in_row`), the steps of the ablation being
  ``pi`` (the seeds' old model, OM: ``PI`` weighted by the views' what activity ``VF``),
  ``pvi`` (+ value modulation), ``npvi`` (+ normalisation) and ``nm`` (+ competition);
- the ``where-winner`` readout (an option, the first implementation's): the ``(e, x)`` of
  highest competition activity (NM) or of highest ``PVI`` (``om-valence``) gives both the
  label and the position (:func:`decide`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from berenson.neural.population_code import bump

Model = Literal["pi", "pvi", "npvi", "nm", "om-valence"]
#: The steps of the ablation, in order (each adds one stage of MODEL.md section 4).
STEPS: tuple[str, ...] = ("pi", "pvi", "npvi", "nm")
#: Every model name a user may give (``om`` is the seeds' old model: an alias of ``pi``).
MODELS: tuple[str, ...] = (*STEPS, "om-valence", "om")
Readout = Literal["what", "where-winner"]
READOUTS: tuple[str, ...] = ("what", "where-winner")


def canonical_model(model: str) -> str:
    """The model's canonical name (``om`` -> ``pi``); ValueError when unknown."""
    if model == "om":
        return "pi"
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    return model


@dataclass(frozen=True)
class WhereParams:
    """Parameters of the where channel.

    Parameters
    ----------
    m_x, m_y : int
        Neurons across the image width (60: one per camera degree) and height (45: the
        same pixels per neuron on a 240-pixel height).
    sigma : float
        Standard deviation of the position-integration Gaussian, in neurons (1.5 neurons =
        8 px; the seeds give no value).
    normalisation_a : float
        The constant A of the normalisation, in votes of peak 1 (the seeds give no value).
        A view taught once votes with a value of about 0.3 (eps1), so A = 20 makes a lone
        vote weigh about 0.3 / 21 against a cluster of n agreeing views' 0.3 n / (n + 20).
        Chosen on dev scenes: NM fell well below OM for A <= 5 and met or passed it from 20.
    circular : bool
        Wrap the fields around (the seeds' ``Circ``). False drops votes for centres off
        the image instead (an option, not the seeds').
    field : {"separable", "joint"}
        ``"separable"`` (the seeds: "the same model is used for the y coordinates"): one
        competition over x picks the value and x, then the y field of that value gives y.
        ``"joint"`` (an option): each view votes with a 2-D bump ``G(x) G(y)`` and the
        normalisation, competition and winner are computed over (value, y, x) at once, so
        votes from different heights of the same column do not mix.
    """

    m_x: int = 60
    m_y: int = 45
    sigma: float = 1.5
    normalisation_a: float = 20.0
    circular: bool = True
    field: Literal["separable", "joint"] = "separable"

    def __post_init__(self) -> None:
        if self.field not in ("separable", "joint"):
            raise ValueError(f"field must be separable or joint, got {self.field!r}")
        if self.m_x < 2 or self.m_y < 2:
            raise ValueError(f"m_x and m_y must be >= 2, got {self.m_x}, {self.m_y}")
        if not self.sigma > 0:
            raise ValueError(f"sigma must be > 0, got {self.sigma}")
        if self.normalisation_a < 0:
            raise ValueError(f"normalisation_a must be >= 0, got {self.normalisation_a}")


@dataclass
class WhereResult:
    """Outcome of one competition over one axis (x or y)."""

    pvi: np.ndarray  # (E, M) valence-modulated position integration
    npvi: np.ndarray  # (E, M) normalised
    competition: np.ndarray  # (E, M) NM: competition field; OM: pvi
    label_index: int  # winning value (-1 when no vote)
    position_index: int  # winning neuron (-1 when no vote)
    activity: float  # competition activity at the winner


def centre_index(
    d: np.ndarray, learned: np.ndarray, m: int, *, circular: bool = True
) -> np.ndarray:
    """Object-centre index voted by each view: ``Circ(ref + d - learned)`` (``ref`` = centre).

    ``d`` is the view's current (continuous) neuron index, ``learned`` the argmax of its
    ``theta_L``. Without ``circular``, centres off the field are returned as NaN.
    """
    ref = (m - 1) / 2.0
    c = ref + np.asarray(d, dtype=float) - np.asarray(learned, dtype=float)
    if circular:
        return np.mod(c, m)
    return np.where((c >= -0.5) & (c <= m - 0.5), c, np.nan)


def integrate(
    centres: np.ndarray, values: np.ndarray, m: int, sigma: float, *, circular: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """``PVI (E, M)`` and ``sum_t G (M,)`` from the views' voted centres and values ``(k, E)``."""
    c = np.asarray(centres, dtype=float)
    v = np.asarray(values, dtype=float)
    ok = ~np.isnan(c)
    if not ok.all():
        c, v = c[ok], v[ok]
    g = bump(c, m, sigma, circular=circular)  # (k, M)
    return v.T @ g, g.sum(axis=0)


def normalise(pvi: np.ndarray, support: np.ndarray, a: float) -> np.ndarray:
    """``NPVI_e(x) = PVI_e(x) / (sum_t G_t(x) + A)``."""
    denom = np.asarray(support, dtype=float) + a
    if a > 0:  # support >= 0, so the denominator is positive everywhere
        return pvi / denom
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(denom > 0, pvi / np.where(denom > 0, denom, 1.0), 0.0)
    return out


def compete(npvi: np.ndarray) -> np.ndarray:
    """``C_e(x) = NPVI_e(x) - max_{a != e} NPVI_a(x)`` (with one value: ``NPVI`` itself)."""
    f = np.asarray(npvi, dtype=float)
    if f.shape[0] == 1:
        return f.copy()
    order = np.sort(f, axis=0)
    best, second = order[-1], order[-2]
    # for the row holding the max, the rival is the second best; for the others, the best
    rival = np.where(f >= best[None, :], second[None, :], best[None, :])
    # ties: two rows equal to the max each see the other as rival (C = 0), as required
    return f - rival


def decide(
    centres: np.ndarray,
    values: np.ndarray,
    m: int,
    params: WhereParams,
    model: str = "nm",
) -> WhereResult:
    """One axis of the where channel read by its overall winner (the ``where-winner``
    readout): ``model`` ``"nm"`` reads the competition field, ``"om"`` (``om-valence``)
    the valence-modulated ``PVI``."""
    n_values = np.asarray(values).shape[1] if np.ndim(values) == 2 else 0
    pvi, support = integrate(centres, values, m, params.sigma, circular=params.circular)
    if n_values == 0:
        pvi = np.zeros((0, m))
    npvi = normalise(pvi, support, params.normalisation_a)
    field = compete(npvi) if model == "nm" else pvi
    if field.size == 0 or not (support > 0).any() or not (pvi > 0).any():
        return WhereResult(pvi, npvi, field, -1, -1, 0.0)
    e, x = divmod(int(field.argmax()), field.shape[1])
    return WhereResult(pvi, npvi, field, e, x, float(field[e, x]))


@dataclass
class JointResult:
    """Outcome of the joint (2-D) competition."""

    pvi: np.ndarray  # (E, My, Mx)
    competition: np.ndarray  # (E, My, Mx)
    label_index: int
    position_index: tuple[int, int]  # (ix, iy), (-1, -1) when no vote
    activity: float


def decide_joint(
    cx: np.ndarray,
    cy: np.ndarray,
    values: np.ndarray,
    m_x: int,
    m_y: int,
    params: WhereParams,
    model: str = "nm",
) -> JointResult:
    """The where channel over (value, y, x) at once (``WhereParams.field = "joint"``)."""
    cx = np.asarray(cx, dtype=float)
    cy = np.asarray(cy, dtype=float)
    v = np.asarray(values, dtype=float).reshape(len(cx), -1)
    ok = ~(np.isnan(cx) | np.isnan(cy))
    gx = bump(cx[ok], m_x, params.sigma, circular=params.circular)  # (k, Mx)
    gy = bump(cy[ok], m_y, params.sigma, circular=params.circular)  # (k, My)
    pvi = np.einsum("ke,ky,kx->eyx", v[ok], gy, gx)
    support = np.einsum("ky,kx->yx", gy, gx)
    if model == "nm":
        npvi = normalise(pvi, support[None], params.normalisation_a)
        field = compete(npvi.reshape(len(pvi), -1)).reshape(pvi.shape) if len(pvi) else npvi
    else:
        field = pvi
    if field.size == 0 or not ok.any() or not np.any(pvi > 0):
        return JointResult(pvi, field, -1, (-1, -1), 0.0)
    e, iy, ix = np.unravel_index(int(np.argmax(field)), field.shape)
    return JointResult(pvi, field, int(e), (int(ix), int(iy)), float(field[e, iy, ix]))


class Fields:
    """Every field of the chain over one axis (``(M,)``/``(E, M)``) or over (y, x) jointly
    (``(My, Mx)``/``(E, My, Mx)``), from one set of votes; each is computed when first read
    (a single model's answer computes only what it needs) and kept."""

    # plain properties over a dict, not functools.cached_property: on Python 3.11 its lock
    # costs more than a frame's small fields
    def __init__(self, pi: Callable[[], np.ndarray], pvi: Callable[[], np.ndarray],
                 support: Callable[[], np.ndarray], a: float, n_votes: int) -> None:  # fmt: skip
        self._pi, self._pvi, self._support, self._a = pi, pvi, support, a
        self.voted = n_votes > 0
        self._cache: dict[str, np.ndarray] = {}

    @property
    def pi(self) -> np.ndarray:
        """Position integration weighted by what activity (no value)."""
        f = self._cache.get("pi")
        if f is None:
            f = self._cache["pi"] = self._pi()
        return f

    @property
    def pvi(self) -> np.ndarray:
        """+ valence modulation."""
        f = self._cache.get("pvi")
        if f is None:
            f = self._cache["pvi"] = self._pvi()
        return f

    @property
    def npvi(self) -> np.ndarray:
        """+ normalisation."""
        f = self._cache.get("npvi")
        if f is None:
            f = self._cache["npvi"] = normalise(self.pvi, self._support(), self._a)
        return f

    @property
    def competition(self) -> np.ndarray:
        """+ competition."""
        f = self._cache.get("competition")
        if f is None:
            f = self.npvi
            if len(f):
                f = compete(f.reshape(len(f), -1)).reshape(f.shape)
            self._cache["competition"] = f
        return f

    def field(self, model: str) -> np.ndarray:
        """The field a step of the ablation reads its position from (``pi`` has one row)."""
        if model == "nm":
            return self.competition
        if model in ("pvi", "om-valence"):
            return self.pvi
        if model == "npvi":
            return self.npvi
        if canonical_model(model) == "pi":
            return self.pi[None]
        raise AssertionError(model)  # canonical_model raised for unknown names


def fields(
    centres: np.ndarray,
    weights: np.ndarray,
    values: np.ndarray,
    m: int,
    params: WhereParams,
    *,
    bumps: np.ndarray | None = None,
) -> Fields:
    """The four fields of one axis from the votes: centres ``(k,)`` (NaN: no vote), the
    views' what activity ``weights`` ``(k,)`` (``VF``, for ``PI``) and values ``(k, E)``.

    ``bumps`` ``(k, M)``, optional: each view's vote bump, already looked up (a
    :class:`VoteTable`'s rows; rows of views without a vote are not read).
    """
    c = np.asarray(centres, dtype=float)
    wt = np.asarray(weights, dtype=float).reshape(-1)
    v = np.asarray(values, dtype=float).reshape(len(c), -1)
    ok = ~np.isnan(c)
    if bumps is None:
        g = bump(c[ok], m, params.sigma, circular=params.circular)  # (k, M)
    else:
        g = bumps[ok]
    return Fields(lambda: wt[ok] @ g, lambda: v[ok].T @ g, lambda: g.sum(axis=0),
                  params.normalisation_a, int(ok.sum()))  # fmt: skip


def fields_joint(
    cx: np.ndarray,
    cy: np.ndarray,
    weights: np.ndarray,
    values: np.ndarray,
    m_x: int,
    m_y: int,
    params: WhereParams,
    *,
    bumps_x: np.ndarray | None = None,
    bumps_y: np.ndarray | None = None,
) -> Fields:
    """:func:`fields` over (y, x) at once (``WhereParams.field = "joint"``)."""
    cx = np.asarray(cx, dtype=float)
    cy = np.asarray(cy, dtype=float)
    wt = np.asarray(weights, dtype=float).reshape(-1)
    v = np.asarray(values, dtype=float).reshape(len(cx), -1)
    ok = ~(np.isnan(cx) | np.isnan(cy))
    if bumps_x is None or bumps_y is None:
        gx = bump(cx[ok], m_x, params.sigma, circular=params.circular)
        gy = bump(cy[ok], m_y, params.sigma, circular=params.circular)
    else:
        gx, gy = bumps_x[ok], bumps_y[ok]
    return Fields(
        lambda: np.einsum("k,ky,kx->yx", wt[ok], gy, gx),
        lambda: np.einsum("ke,ky,kx->eyx", v[ok], gy, gx),
        lambda: np.einsum("ky,kx->yx", gy, gx)[None],
        params.normalisation_a,
        int(ok.sum()),
    )


class VoteTable:
    """The votes of one axis for every integer pixel position and learned index, computed
    once: ``centre[x * M + l]`` is :func:`centre_index` of a view seen at pixel ``x`` and
    learned at index ``l`` (NaN: off the field), ``bump[x * M + l]`` the :func:`bump` it
    votes with.

    A lookup gives the same bits as computing them (the same elementwise operations on the
    same values), without a frame's dozen small numpy calls. Get one through
    :func:`vote_table` (shared by every brain with the same axis).
    """

    def __init__(self, m: int, extent_px: float, n_px: int, sigma: float, circular: bool) -> None:
        from berenson.neural.population_code import PopulationCode

        code = PopulationCode(m, extent_px, sigma)
        d = code.to_index(np.arange(n_px, dtype=float))
        c = centre_index(d[:, None], np.arange(m)[None, :], m, circular=circular)  # (n_px, m)
        self.n_px = n_px
        self.m = m
        self.centre = c.ravel()  # row x * m + l
        b = np.full((n_px * m, m), np.nan)
        ok = ~np.isnan(self.centre)
        b[ok] = bump(self.centre[ok], m, sigma, circular=circular)
        self.bump = b
        self.centre.flags.writeable = False
        self.bump.flags.writeable = False

    def lookup(self, x_px: np.ndarray, learned: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(centre (k,), bump (k, M))`` for integer pixels ``x_px`` and learned indices."""
        row = x_px * self.m
        row += learned
        return self.centre.take(row), self.bump.take(row, axis=0)

    def pixels(self, pos_px: np.ndarray) -> np.ndarray | None:
        """``pos_px`` as table rows, or None when a position is not an integer pixel of the
        table (then the votes are computed, not looked up)."""
        if len(pos_px) and not (pos_px.min() >= 0 and pos_px.max() < self.n_px):
            return None  # off the table, or NaN
        i = pos_px.astype(np.intp)
        return None if (i != pos_px).any() else i


@functools.lru_cache(maxsize=8)
def vote_table(m: int, extent_px: float, n_px: int, sigma: float, circular: bool) -> VoteTable:
    """The :class:`VoteTable` of an axis of ``m`` neurons over ``n_px`` pixels (cached:
    about ``8 m^2 n_px`` bytes, 9 MB for the default x axis, 4 MB for y)."""
    return VoteTable(m, extent_px, n_px, sigma, circular)


def what_label(oev: np.ndarray, recognised: np.ndarray) -> int:
    """The what channel's answer: WTA over the summed ``OEV`` of the recognised views
    (-1 when none is recognised)."""
    ok = np.asarray(recognised, dtype=bool)
    if not ok.any():
        return -1
    return int(np.argmax(np.asarray(oev, dtype=float)[ok].sum(axis=0)))


def position_in_row(f: Fields, model: str, label: int) -> tuple[int, ...] | None:
    """Index of the peak of ``model``'s field in the row of ``label`` (``pi``: its only
    row); None when there is no label or no vote. One-axis fields give ``(x,)``, joint
    fields ``(ix, iy)``."""
    if label < 0 or not f.voted:
        return None
    field = f.field(model)
    row = field[0] if len(field) == 1 and model in ("pi", "om") else field[label]
    i = int(np.argmax(row))
    if row.ndim == 1:
        return (i,)
    iy, ix = divmod(i, row.shape[1])
    return (ix, iy)
