"""SAW, the selective adaptive winner: an online k-means with a vigilance threshold.

Equations (MODEL.md section 3, RO-MAN seed eq. 1-3)::

    net_j = 1 - (1/N) sum_i |W_ij - I_i|
    VF_j  = net_j * H_gamma(net_j),       H_gamma(x) = 1 if x > gamma else 0
    if max_j net_j < gamma:  recruit a neuron with W_j = I            (a_j = 1)
    else:                    dW_ij = eps * (I_i - W_ij) * (1 - VF_j)  (winner only)

A view exactly at the boundary (``net == gamma``) is *not* recognised (H is strict) and is
*not* recruited either (recruitment needs ``net < gamma``): the winner adapts with
``VF = 0``, i.e. by the full ``eps * (I - W)``. Tests pin this down.

When all ``n_max`` neurons are used (the seeds' cap is 500), ``when_full`` decides:

- ``"redundant"`` (default): the most redundant neuron is recycled for the new view: the one
  whose nearest other neuron is closest (L1 on the 8-bit weights; ties to the lowest index).
  Its associations elsewhere (LMS weights) must be reset by the owner: see
  ``SAWStep.recycled``. The memory stays spread over what was seen, whatever the order of
  teaching. Chosen as the default on measurements (dev scenes, seed 0, 1300 test images;
  simulated visit, seeds 0-7): with shuffled learning (the recognition protocol, 650 views)
  NM label / located rose from 46.2/28.5 % ("adapt") to 47.0/29.3 on COIL and from
  54.9/40.1 to 60.2/44.5 on paintings; under sequential teaching (the visit, ~845 views,
  artwork after artwork) the face agreed with the taught value in 96.2 % of 769 frames
  (0.87-0.99 per seed) against 95.5 % of 650 (0.25-0.99) with "adapt", and the robot was
  near liked artworks in every visit.
- ``"adapt"``: no recruitment; the nearest neuron adapts as a k-means centre,
  ``dW = eps * (I - W) * (1 - net)`` (the vigilance gate is ignored, so a far input moves the
  prototype by at most the share ``1 - net`` of its mismatch instead of overwriting it).
  Old categories drift rather than disappear. The step reports ``vf = net`` (the nearest
  neuron stands in as the winner, so its associations, e.g. the value LMS, still learn).
  About 150 of the 500 neurons end up with mixed values and positions.
- ``"replace"``: the least recently winning neuron is recycled for the new view (associations
  reset by the owner). With shuffled learning it scores like "redundant", but a sequential
  teaching loses whole early objects (label 5-6 % on the first three objects taught, against
  40-48 % with "redundant").
- ``"associate"``: the prototypes stay as they are; the nearest neuron stands in as the
  winner (``vf = net``) so its associations (value, learned position) keep learning. What
  the seeds' population study assumes of a long-trained robot: relearning known objects
  "only reinforces the weights", so the answers stay; new values retune the associations.
- ``"freeze"``: nothing is learned; the view is only categorised.

Distances are searched on an 8-bit copy of the weights with OpenCV (fast); the three nearest
candidates are then re-ranked with the exact ``net`` of the float weights, so the winner is the
exact one unless more than three neurons lie within quantisation error (2/255) of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

WhenFull = Literal["adapt", "replace", "redundant", "associate", "freeze"]


@dataclass(frozen=True)
class SAWParams:
    """Parameters of a SAW group.

    Parameters
    ----------
    n_inputs : int
        Size N of an input pattern (20 x 20 log-polar view = 400).
    n_max : int
        Maximum number of neurons (seeds: 500).
    eps : float
        Adaptation rate of the winner (the seeds' eq. 3 has none, i.e. 1).
    vigilance_learn, vigilance_test : float
        gamma in learning mode (0.98) and test mode (0.78).
    when_full : {"adapt", "replace", "redundant", "associate", "freeze"}
        Behaviour once ``n_max`` neurons are recruited (see module doc).
    """

    n_inputs: int = 400
    n_max: int = 500
    eps: float = 1.0
    vigilance_learn: float = 0.98
    vigilance_test: float = 0.78
    when_full: WhenFull = "redundant"

    def __post_init__(self) -> None:
        if self.n_inputs < 1:
            raise ValueError(f"n_inputs must be >= 1, got {self.n_inputs}")
        if self.n_max < 1:
            raise ValueError(f"n_max must be >= 1, got {self.n_max}")
        if not 0.0 < self.eps <= 1.0:
            raise ValueError(f"eps must be in (0, 1], got {self.eps}")
        for name in ("vigilance_learn", "vigilance_test"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {v}")
        if self.when_full not in ("adapt", "replace", "redundant", "associate", "freeze"):
            raise ValueError(
                "when_full must be adapt, replace, redundant, associate or freeze, "
                f"got {self.when_full!r}"
            )


def net_activity(weights: np.ndarray, pattern: np.ndarray) -> np.ndarray:
    """``net_j = 1 - mean_i |W_ij - I_i|`` for every neuron (rows of ``weights``).

    ``pattern`` may be one pattern ``(N,)`` (result ``(n,)``) or a batch ``(k, N)``
    (result ``(k, n)``). Plain numpy; :class:`SAW` uses a faster 8-bit search.
    """
    w = np.asarray(weights, dtype=float)
    p = np.asarray(pattern, dtype=float)
    if p.ndim == 1:
        return 1.0 - np.abs(w - p).mean(axis=1)
    return 1.0 - np.abs(w[None, :, :] - p[:, None, :]).mean(axis=2)


def visual_feature(net: np.ndarray, vigilance: float) -> np.ndarray:
    """``VF_j = net_j * H_gamma(net_j)`` with a strict Heaviside (``net > gamma``)."""
    n = np.asarray(net, dtype=float)
    return np.where(n > vigilance, n, 0.0)


@dataclass
class SAWStep:
    """What one learning step did: the winning neuron, its activity, and how it learned."""

    winner: int
    net: float
    vf: float
    recruited: bool
    recycled: bool = False


class SAW:
    """A SAW group: weights of the recruited neurons and their learning rule.

    Parameters
    ----------
    params : SAWParams
    """

    def __init__(self, params: SAWParams | None = None) -> None:
        self.params = params or SAWParams()
        p = self.params
        self.weights_ = np.zeros((p.n_max, p.n_inputs), dtype=np.float32)
        self._w8 = np.zeros((p.n_max, p.n_inputs), dtype=np.uint8)
        self.n_used_ = 0
        self.last_win_ = np.zeros(p.n_max, dtype=np.int64)  # step of last win (for "replace")
        self.step_ = 0
        # "redundant": 8-bit L1 distance of each neuron to its nearest other neuron, and which
        # neuron that is; built when first needed, then kept up to date weight change by change
        self._nn_dist: np.ndarray | None = None
        self._nn_idx: np.ndarray | None = None

    # -- state -------------------------------------------------------------------------
    @property
    def n_used(self) -> int:
        """Number of recruited neurons."""
        return self.n_used_

    @property
    def full(self) -> bool:
        """True when all ``n_max`` neurons are recruited."""
        return self.n_used_ >= self.params.n_max

    def set_weights(self, weights: np.ndarray) -> None:
        """Replace the recruited neurons by ``weights`` (rows), e.g. when loading."""
        w = np.asarray(weights, dtype=np.float32)
        if w.ndim != 2 or w.shape[1] != self.params.n_inputs or w.shape[0] > self.params.n_max:
            raise ValueError(f"weights must be (<= {self.params.n_max}, {self.params.n_inputs})")
        self.weights_[:] = 0
        self.weights_[: len(w)] = w
        self.n_used_ = len(w)
        self._w8[: len(w)] = _quantise(w)
        self._nn_dist = self._nn_idx = None

    # -- recognition -------------------------------------------------------------------
    def nearest(self, patterns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Winner index and exact ``net`` of the winner for each pattern ``(k, N)``.

        With no neuron recruited the winner is -1 and ``net`` is 0.
        """
        win, net, _, _ = self._nearest(patterns, runner_up=False)
        return win, net

    def nearest_two(
        self, patterns: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`nearest` plus the runner-up: ``(winner, net, second, net_second)``.

        The runner-up is the best of the other candidates of the 8-bit search (the three
        nearest there), so it is exact unless it is within about 2/255 of a fourth neuron.
        With fewer than two neurons ``second`` is -1 and ``net_second`` is 0.
        """
        return self._nearest(patterns, runner_up=True)

    def _nearest(
        self, patterns: np.ndarray, *, runner_up: bool
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        x = np.atleast_2d(np.asarray(patterns, dtype=np.float32))
        k = len(x)
        if self.n_used_ == 0:
            none = np.full(k, -1, dtype=np.int64)
            return none, np.zeros(k), none.copy(), np.zeros(k)
        kk = min(3, self.n_used_)
        _, idx = cv2.batchDistance(
            _quantise(x), self._w8[: self.n_used_], cv2.CV_32S, normType=cv2.NORM_L1, K=kk
        )
        cand = idx.astype(np.int64)  # (k, kk)
        diff = self.weights_.take(cand, axis=0)  # (k, kk, N), a fresh array
        np.subtract(diff, x[:, None, :], out=diff)
        # = 1 - mean |w - x| (ndarray.mean is this float64 sum over n, without its overhead)
        nets = 1.0 - np.add.reduce(np.abs(diff, out=diff), axis=2, dtype=np.float64) / x.shape[1]
        order = nets - 1e-12 * cand  # ties: lowest index
        best = order.argmax(axis=1)
        rows = np.arange(k)
        win, net = cand[rows, best], nets[rows, best]
        if not runner_up or kk < 2:
            return win, net, np.full(k, -1, dtype=np.int64), np.zeros(k)
        order[rows, best] = -np.inf
        second = order.argmax(axis=1)
        return win, net, cand[rows, second], nets[rows, second]

    def activity(self, patterns: np.ndarray, vigilance: float | None = None) -> np.ndarray:
        """Full ``VF`` activity ``(k, n_used)`` (plain numpy, for inspection and tests)."""
        gamma = self.params.vigilance_test if vigilance is None else vigilance
        net = net_activity(self.weights_[: self.n_used_], np.atleast_2d(patterns))
        return visual_feature(net, gamma)

    def recognise(
        self, patterns: np.ndarray, vigilance: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Categorise without learning: WTA winner and its ``VF`` (0 if below vigilance).

        Returns ``(winner (k,), vf (k,))``; ``winner`` is -1 where nothing is recognised.
        """
        win, net = self.nearest(patterns)
        return self._gate(win, net, vigilance)

    def recognise_two(
        self, patterns: np.ndarray, vigilance: float | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`recognise` plus the runner-up of :meth:`nearest_two` (ungated):
        ``(winner, vf, second, net_second)``."""
        win, net, second, net2 = self.nearest_two(patterns)
        win, vf = self._gate(win, net, vigilance)
        return win, vf, second, net2

    def _gate(
        self, win: np.ndarray, net: np.ndarray, vigilance: float | None
    ) -> tuple[np.ndarray, np.ndarray]:
        gamma = self.params.vigilance_test if vigilance is None else vigilance
        vf = visual_feature(net, gamma)
        return np.where(vf > 0, win, -1), vf

    # -- learning ----------------------------------------------------------------------
    def learn(self, pattern: np.ndarray, vigilance: float | None = None) -> SAWStep:
        """One online learning step on one pattern ``(N,)`` (recruit or adapt)."""
        p = self.params
        gamma = p.vigilance_learn if vigilance is None else vigilance
        x = np.asarray(pattern, dtype=np.float32).reshape(-1)
        if x.shape[0] != p.n_inputs:
            raise ValueError(f"pattern has {x.shape[0]} values, expected {p.n_inputs}")
        self.step_ += 1
        win_a, net_a = self.nearest(x[None])
        win, net = int(win_a[0]), float(net_a[0])
        if win < 0 or net < gamma:
            if not self.full:
                j = self.n_used_
                self.n_used_ += 1
                self._store(j, x)
                self.last_win_[j] = self.step_
                return SAWStep(winner=j, net=1.0, vf=1.0, recruited=True)
            if p.when_full in ("replace", "redundant"):
                if p.when_full == "replace":
                    j = int(np.argmin(self.last_win_[: self.n_used_]))
                else:
                    j = self._most_redundant()
                self._store(j, x)
                self.last_win_[j] = self.step_
                return SAWStep(winner=j, net=1.0, vf=1.0, recruited=True, recycled=True)
            if p.when_full == "freeze":
                return SAWStep(winner=win, net=net, vf=0.0, recruited=False)
            if p.when_full == "associate":
                self.last_win_[win] = self.step_
                return SAWStep(winner=win, net=net, vf=net, recruited=False)
            # "adapt": k-means step of the nearest neuron, gate ignored
            self._adapt(win, x, 1.0 - net)
            return SAWStep(winner=win, net=net, vf=net, recruited=False)
        vf = float(visual_feature(net, gamma))
        self._adapt(win, x, 1.0 - vf)
        return SAWStep(winner=win, net=net, vf=vf, recruited=False)

    def _adapt(self, win: int, x: np.ndarray, gain: float) -> None:
        w = self.weights_[win]
        w += (self.params.eps * (x - w) * gain).astype(np.float32)
        self._w8[win] = _quantise(w)
        self.last_win_[win] = self.step_
        self._moved(win)

    def _store(self, j: int, x: np.ndarray) -> None:
        self.weights_[j] = x
        self._w8[j] = _quantise(x)
        self._moved(j)

    # -- "redundant": nearest-neighbour distances between neurons ----------------------
    def _nearest_other(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """8-bit L1 distance and index of the nearest other neuron of each neuron in ``rows``."""
        n = self.n_used_
        if n < 2:
            return np.full(len(rows), np.iinfo(np.int64).max), np.full(len(rows), -1)
        d, idx = cv2.batchDistance(
            self._w8[rows], self._w8[:n], cv2.CV_32S, normType=cv2.NORM_L1, K=2
        )
        d, idx = d.astype(np.int64), idx.astype(np.int64)
        # the nearest is the neuron itself unless another one is identical to it
        first_self = idx[:, 0] == rows
        return np.where(first_self, d[:, 1], d[:, 0]), np.where(first_self, idx[:, 1], idx[:, 0])

    def _moved(self, j: int) -> None:
        """Keep the nearest-neighbour table right after neuron ``j`` changed."""
        if self._nn_dist is None:  # built only once the memory is full (n stays n_max)
            return
        n = self.n_used_
        w8 = self._w8[:n]
        diff = cv2.absdiff(w8, np.broadcast_to(self._w8[j], w8.shape).copy())
        row = cv2.reduce(diff, 1, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[:, 0].astype(np.int64)
        row[j] = np.iinfo(np.int64).max
        lost = np.flatnonzero(self._nn_idx == j)  # their nearest moved: search again
        closer = row < self._nn_dist
        self._nn_dist = np.where(closer, row, self._nn_dist)
        self._nn_idx = np.where(closer, j, self._nn_idx)
        fix = np.union1d(lost, [j])
        self._nn_dist[fix], self._nn_idx[fix] = self._nearest_other(fix)

    def _most_redundant(self) -> int:
        if self._nn_dist is None:
            rows = np.arange(self.n_used_)
            self._nn_dist, self._nn_idx = self._nearest_other(rows)
        return int(np.argmin(self._nn_dist))

    def copy(self) -> SAW:
        """An independent copy (same parameters, copied state)."""
        new = SAW(self.params)
        new.weights_ = self.weights_.copy()
        new._w8 = self._w8.copy()
        new.n_used_ = self.n_used_
        new.last_win_ = self.last_win_.copy()
        new.step_ = self.step_
        if self._nn_dist is not None:
            new._nn_dist, new._nn_idx = self._nn_dist.copy(), self._nn_idx.copy()
        return new


def _quantise(x: np.ndarray) -> np.ndarray:
    y = np.multiply(np.asarray(x), 255.0)
    np.rint(y, out=y)
    # np.clip's Python wrapper costs more than the work on a frame's 15 views
    np.maximum(y, 0, out=y)
    np.minimum(y, 255, out=y)
    return y.astype(np.uint8)
