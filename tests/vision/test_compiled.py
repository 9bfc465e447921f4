"""The optional numba kernels (``berenson[fast]``) give the numpy path's answers, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.vision import compiled
from berenson.vision.frontend import FrontEnd

needs_numba = pytest.mark.skipif(
    not compiled.available(),
    reason="numba kernels off: numba not installed (pip install 'berenson[fast]') or "
    "BERENSON_NUMBA=0",
)


def _both(monkeypatch: pytest.MonkeyPatch, fn):
    k = compiled.kernels()
    monkeypatch.setattr(compiled, "kernels", lambda: None)
    plain = fn()
    monkeypatch.setattr(compiled, "kernels", lambda: k)
    return plain, fn()


@needs_numba
@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("n", [1, 5, 15, 200])
@pytest.mark.parametrize("central", [False, True])
def test_greedy_focus_points_equal_the_numpy_path(monkeypatch, seed: int, n: int, central: bool):
    rng = np.random.default_rng(seed)
    # coarse levels make many ties (raster order decides them), zeros make flat areas
    sal = np.floor(rng.uniform(-2, 6, (120, 160))).astype(np.float32)
    if seed % 2:
        sal = np.maximum(rng.normal(size=(120, 160)), 0).astype(np.float32)
    fe = FrontEnd()
    plain, fast = _both(monkeypatch, lambda: fe.focus_points(sal, n, central_only=central))
    for a, b in zip(plain, fast, strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)


@needs_numba
def test_no_candidate_and_no_point_asked(monkeypatch):
    fe = FrontEnd()
    for sal, n in ((np.zeros((40, 50), np.float32), 15), (np.ones((40, 50), np.float32), 0)):
        plain, fast = _both(monkeypatch, lambda s=sal, k=n: fe.focus_points(s, k))
        assert [a.shape for a in plain] == [b.shape for b in fast] == [(0, 2), (0,)]


@needs_numba
def test_brain_answers_equal_the_numpy_path(monkeypatch):
    from berenson.brain import Brain

    brain = Brain()
    imgs = [IM.textured(), *(IM.scene(n, 160 + dx, 120 + dy) for n, (dx, dy) in
            zip(("cameraman", "coins", "clock"), IM.TEST_SHIFTS[1:], strict=True))]  # fmt: skip
    for k, img in enumerate(imgs):
        brain.learn(img, brain.labels[k % 4])

    def answers():
        out = []
        for img in imgs:
            for a in brain.answer_models(img, models=("nm", "pi")).values():
                out.append((a.label, a.position, a.activity, a.points, a.competition, a.votes))
        return out

    plain, fast = _both(monkeypatch, answers)
    for a, b in zip(plain, fast, strict=True):
        assert a[:3] == b[:3]
        for x, y in zip(a[3:], b[3:], strict=True):
            np.testing.assert_array_equal(x, y)


def test_kernels_off_by_environment(monkeypatch):
    compiled.kernels.cache_clear()
    try:
        monkeypatch.setenv("BERENSON_NUMBA", "0")
        assert compiled.kernels() is None and not compiled.available()
    finally:
        monkeypatch.delenv("BERENSON_NUMBA")
        compiled.kernels.cache_clear()


@needs_numba
def test_kernels_off_when_numba_is_unusable(monkeypatch):
    """numba importable but the kernels not (no cache folder, ...): the numpy path runs."""
    import sys

    compiled.kernels.cache_clear()
    try:
        import berenson.vision

        monkeypatch.setitem(sys.modules, "berenson.vision._kernels", None)  # import fails
        monkeypatch.delattr(berenson.vision, "_kernels", raising=False)
        assert compiled.kernels() is None
        fe = FrontEnd()
        pts, _ = fe.focus_points(np.maximum(np.random.default_rng(0).normal(size=(60, 80)), 0)
                                 .astype(np.float32), 5)  # fmt: skip
        assert len(pts) == 5
    finally:
        monkeypatch.undo()
        compiled.kernels.cache_clear()
    assert compiled.kernels() is not None
