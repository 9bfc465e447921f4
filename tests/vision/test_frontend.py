"""Vision front end: resampling, focus points (5 central / 15), inhibition, log-polar views."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import _images as IM  # tests/_images.py (tests/ is on pythonpath)
from berenson.vision.frontend import FrontEnd, FrontEndParams, extract_views


def test_seed_defaults():
    p = FrontEndParams()
    assert (p.width_px, p.height_px) == (320, 240)
    assert (p.dog_sigma1_px, p.dog_sigma2_px) == (2.0, 4.0)
    assert p.inhibition_radius_px == 20.0 and p.view_radius_px == 60.0
    assert (p.n_rings, p.n_angles, p.n_view) == (20, 20, 400)
    assert (p.n_learn, p.n_test) == (5, 15)


@pytest.mark.parametrize(
    "kw,field",
    [({"width_px": 0}, "width_px"), ({"inhibition_radius_px": -1.0}, "inhibition_radius_px"),
     ({"dog_sigma2_px": 1.0}, "dog_sigma2_px"), ({"min_radius_px": 70.0}, "min_radius_px"),
     ({"view_source": "rgb"}, "view_source"), ({"view_blur_px": -1.0}, "view_blur_px"),
     ({"n_test": 0}, "n_test")],
)  # fmt: skip
def test_params_validated(kw, field):
    with pytest.raises(ValueError, match=field):
        FrontEndParams(**kw)


@pytest.mark.parametrize("w,h", [(640, 480), (160, 120), (320, 240), (451, 300)])
def test_resampling_to_320x240_and_scale(w, h):
    frame, scale = FrontEnd().prepare(np.zeros((h, w), np.uint8))
    assert frame.shape == (240, 320) and frame.dtype == np.float32
    np.testing.assert_allclose(scale, [320 / w, 240 / h])
    v = extract_views(np.zeros((h, w), np.uint8))
    np.testing.assert_allclose(v.scale, [320 / w, 240 / h])


def test_colour_and_float_images_are_accepted():
    rgb = np.dstack([IM.textured()] * 3)
    g = extract_views(IM.textured())
    c = extract_views(rgb)
    f = extract_views(IM.textured().astype(np.float64) / 255.0)
    np.testing.assert_allclose(c.points, g.points)
    np.testing.assert_allclose(f.points, g.points)


def test_bad_image_shape_raises():
    with pytest.raises(ValueError):
        FrontEnd().prepare(np.zeros(10))


def test_learning_mode_takes_five_central_points():
    p = FrontEndParams()
    v = extract_views(IM.textured(), learning=True)
    assert len(v) == 5
    cx, cy = (p.width_px - 1) / 2, (p.height_px - 1) / 2
    assert np.all(np.abs(v.points[:, 0] - cx) <= p.central_half_width_px)
    assert np.all(np.abs(v.points[:, 1] - cy) <= p.central_half_height_px)
    # the full image has more salient points outside the box: they were excluded
    t = extract_views(IM.textured(), n_points=200)
    outside = (np.abs(t.points[:, 0] - cx) > p.central_half_width_px) | (
        np.abs(t.points[:, 1] - cy) > p.central_half_height_px
    )
    assert outside.any()


def test_test_mode_takes_fifteen_points_in_decreasing_saliency():
    v = extract_views(IM.textured())
    assert len(v) == 15
    assert np.all(np.diff(v.saliency) <= 0)
    assert v.views.shape == (15, 400) and v.views.dtype == np.float32


def test_central_box_option_is_respected():
    p = FrontEndParams(central_half_width_px=30.0, central_half_height_px=20.0)
    v = extract_views(IM.textured(), learning=True, params=p)
    assert len(v) >= 1
    assert np.all(np.abs(v.points[:, 0] - 159.5) <= 30) and np.all(
        np.abs(v.points[:, 1] - 119.5) <= 20
    )


def _min_pair_distance(points: np.ndarray) -> float:
    d = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1))
    d[np.diag_indices(len(points))] = np.inf
    return float(d.min())


@pytest.mark.parametrize("radius", [20.0, 35.0])
def test_inhibition_radius_between_any_two_points(radius):
    p = FrontEndParams(inhibition_radius_px=radius)
    v = extract_views(IM.textured(), n_points=200, params=p)
    assert len(v) > 15
    assert _min_pair_distance(v.points) > radius


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_views_and_inhibition_on_random_images(seed):
    img = np.random.default_rng(seed).integers(0, 256, (120, 160), dtype=np.uint8)
    img = cv2.GaussianBlur(img, (0, 0), 1.5)
    v = extract_views(img, n_points=40)
    assert 1 <= len(v) <= 40
    assert v.views.shape == (len(v), 400)
    assert v.views.min() >= 0.0 and v.views.max() <= 1.0
    if len(v) > 1:
        assert _min_pair_distance(v.points) > 20.0
    assert np.all((v.points >= 0) & (v.points < [320, 240]))


def test_blank_image_has_no_focus_point():
    v = extract_views(np.full((240, 320), 77, np.uint8))
    assert len(v) == 0 and v.views.shape == (0, 400)


def test_views_span_zero_to_one():
    v = extract_views(IM.textured())
    np.testing.assert_allclose(v.views.min(axis=1), 0.0, atol=1e-6)
    np.testing.assert_allclose(v.views.max(axis=1), 1.0, atol=1e-6)


@pytest.mark.parametrize("source", ["gradient", "gray"])
@pytest.mark.parametrize("dx,dy", [(40, 20), (-50, -30), (17, -9)])
def test_translated_image_translates_focus_points_and_keeps_views(dx, dy, source):
    p = FrontEndParams(view_source=source)
    a = extract_views(IM.scene("cameraman", 160, 120), params=p)
    b = extract_views(IM.scene("cameraman", 160 + dx, 120 + dy), params=p)
    assert len(a) == len(b) == 15
    np.testing.assert_allclose(b.points, a.points + [dx, dy])
    np.testing.assert_allclose(b.saliency, a.saliency, rtol=1e-4)
    # views whose disc stays inside both frames are the same views
    r = p.view_radius_px + 2 * p.view_blur_px + 1
    inside = np.all((a.points - r >= 0) & (a.points + r <= [319, 239]), axis=1) & np.all(
        (b.points - r >= 0) & (b.points + r <= [319, 239]), axis=1
    )
    if source == "gradient":  # a plain background has no gradient: padding changes nothing
        inside[:] = True
    assert inside.sum() >= 3
    np.testing.assert_allclose(b.views[inside], a.views[inside], atol=2e-3)


@pytest.mark.parametrize("saliency", ["off-centre", "on-centre"])
def test_scaled_image_keeps_focus_points_in_frame_pixels(saliency):
    small = IM.scene("coins", 160, 120)
    big = cv2.resize(small, (640, 480), interpolation=cv2.INTER_LINEAR)
    p = FrontEndParams(saliency_filter=saliency)
    a, b = extract_views(small, params=p), extract_views(big, params=p)
    # the same frame after resampling: the strongest points agree within a couple of pixels
    d = np.hypot(*(a.points[:5, None, :] - b.points[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    # off-centre maxima sit in the flat gaps between edges, where a broad maximum may move
    # with the resampling: four of the five strongest agree
    assert np.sum(d <= 3.0) >= (5 if saliency == "on-centre" else 4)


def test_gray_view_source_option():
    g = extract_views(IM.textured(), params=FrontEndParams(view_source="gray"))
    d = extract_views(IM.textured(), params=FrontEndParams(view_source="gradient"))
    np.testing.assert_array_equal(g.points, d.points)
    assert not np.allclose(g.views, d.views)


@pytest.mark.parametrize("which", ["textured", "coins"])
def test_extraction_is_deterministic(which):
    """Same image, same bits: repeated extractions agree exactly (the gradient included)."""
    img = IM.textured() if which == "textured" else IM.scene("coins", 170, 130)
    fe = FrontEnd()
    first = fe.extract(img)
    frame, _ = fe.prepare(img)
    grad = fe.gradient(frame)
    for _ in range(20):
        again = fe.extract(img)
        np.testing.assert_array_equal(again.points, first.points)
        np.testing.assert_array_equal(again.views, first.views)
        np.testing.assert_array_equal(fe.gradient(frame.copy()), grad)


def _at_offset(a: np.ndarray, offset: int) -> np.ndarray:
    """A copy of ``a`` starting ``offset`` bytes into a fresh buffer (another alignment)."""
    buf = np.zeros(a.nbytes + 64, np.uint8)
    v = np.frombuffer(buf.data, dtype=a.dtype, count=a.size, offset=offset).reshape(a.shape)
    v[...] = a
    return v


def test_gradient_does_not_depend_on_memory_alignment():
    """Same frame, same gradient bits, wherever the frame lies in memory (determinism)."""
    fe = FrontEnd()
    frame, _ = fe.prepare(IM.scene("coins", 170, 130))
    grads = [fe.gradient(_at_offset(frame, off)) for off in range(0, 36, 4)]
    for off, g in zip(range(0, 36, 4), grads, strict=True):
        np.testing.assert_array_equal(g, grads[0], err_msg=f"byte offset {off}")
    gx = cv2.Sobel(frame, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(frame, cv2.CV_32F, 0, 1, ksize=3)
    np.testing.assert_allclose(grads[0], np.hypot(gx, gy), rtol=1e-6)


def _reference_focus_points(sal: np.ndarray, n: int, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Plain greedy local competition over every 3x3 local maximum (raster order on ties)."""
    dil = cv2.dilate(sal, np.ones((3, 3), np.uint8))
    ys, xs = np.nonzero((sal >= dil) & (sal > 0))
    vals = sal[ys, xs]
    order = np.argsort(-vals, kind="stable")
    xs, ys, vals = xs[order], ys[order], vals[order]
    alive = np.ones(len(xs), bool)
    chosen: list[int] = []
    while len(chosen) < n and alive.any():
        i = int(np.argmax(alive))  # strongest candidate not yet suppressed
        chosen.append(i)
        alive &= (xs - xs[i]) ** 2 + (ys - ys[i]) ** 2 > r * r
    idx = np.array(chosen, dtype=int)
    return np.stack([xs[idx], ys[idx]], axis=1).astype(float), vals[idx]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 60), st.sampled_from([1.0, 3.0, 8.0]), st.booleans())
def test_focus_points_equal_the_plain_greedy(seed: int, n: int, blob_sd: float, quantised: bool):
    """The prefix-and-bitmask selection gives exactly the plain greedy result, ties included."""
    rng = np.random.default_rng(seed)
    sal = cv2.GaussianBlur(rng.random((90, 120), dtype=np.float32), (0, 0), blob_sd)
    if quantised:  # many equal values: ties decided by raster order
        sal = np.round(sal * 20).astype(np.float32) / 20
    fe = FrontEnd(FrontEndParams(inhibition_radius_px=12.0))
    pts, vals = fe.focus_points(sal, n)
    ref_pts, ref_vals = _reference_focus_points(sal, n, 12.0)
    np.testing.assert_array_equal(pts, ref_pts)
    np.testing.assert_array_equal(vals, ref_vals)


def _ring_gradient(radius_px: float = 5.0) -> np.ndarray:
    """A gradient image that is a thin bright ring around (60, 40) and zero elsewhere."""
    yy, xx = np.mgrid[0:80, 0:120]
    r = np.hypot(xx - 60, yy - 40)
    return np.exp(-((r - radius_px) ** 2) / 2.0).astype(np.float32)


def test_off_centre_saliency_peaks_inside_the_ring_of_edges():
    """The seeds' off-centre filter (surround sigma2 minus centre sigma1 on the gradient):
    strongest where the gradient is low and its surround high, i.e. at the centre of a
    ring of edges; on-centre (the option) peaks on the ring itself and is zero at its centre."""
    g = _ring_gradient()
    off = FrontEnd(FrontEndParams(saliency_filter="off-centre")).saliency(g.copy())
    on = FrontEnd(FrontEndParams(saliency_filter="on-centre")).saliency(g.copy())
    assert np.unravel_index(int(np.argmax(off)), off.shape) == (40, 60)
    assert on[40, 60] == 0.0
    iy, ix = np.unravel_index(int(np.argmax(on)), on.shape)
    assert abs(np.hypot(ix - 60, iy - 40) - 5.0) <= 1.0
    # the two are the rectified halves of one DoG: off - on = surround - centre
    s2 = cv2.GaussianBlur(g, (25, 25), 4.0, borderType=cv2.BORDER_REFLECT)
    s1 = cv2.GaussianBlur(g, (13, 13), 2.0, borderType=cv2.BORDER_REFLECT)
    np.testing.assert_allclose(off - on, s2 - s1, atol=1e-6)
    assert FrontEndParams().saliency_filter == "off-centre"
