"""Vision benchmarks: the full per-frame loop and SAW learning (vs artlib's FuzzyART).

The per-frame loop is what the robot runs on every camera frame: front end (gradient, DoG,
15 focus points, log-polar views) + what (SAW of 500 neurons, value LMS) + where (voting,
normalisation, competition). Inputs are scikit-image's bundled photographs, so the figures
are comparable across machines without extra data.
"""

from __future__ import annotations

import time

import cv2
import numpy as np

from berenson.bench import rate, register


def _frames() -> list[np.ndarray]:
    from skimage import data

    imgs = [data.camera(), data.astronaut(), data.coffee(), data.chelsea(), data.rocket()]
    out = []
    for im in imgs:
        g = cv2.cvtColor(im, cv2.COLOR_RGB2GRAY) if im.ndim == 3 else im
        out.append(cv2.resize(g, (320, 240), interpolation=cv2.INTER_AREA))
    return out


def _full_brain(frames: list[np.ndarray]):
    """A brain with all 500 SAW neurons recruited (learned on rotated, scaled, shifted frames)."""
    from berenson.brain import Brain

    brain = Brain()
    rng = np.random.default_rng(0)
    for k in range(5000):
        if brain.n_neurons >= brain.params.saw.n_max:
            break
        brain.learn(_warp(frames[k % len(frames)], rng), brain.labels[k % 4])
    return brain


def _warp(frame: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    m = cv2.getRotationMatrix2D(
        (float(rng.uniform(100, 220)), float(rng.uniform(80, 160))),
        float(rng.uniform(-180, 180)),
        float(rng.uniform(0.6, 1.6)),
    )
    return cv2.warpAffine(frame, m, (320, 240), borderMode=cv2.BORDER_REFLECT)


def _views(frames: list[np.ndarray], n: int) -> np.ndarray:
    from berenson.vision import FrontEnd

    fe = FrontEnd()
    rng = np.random.default_rng(1)
    out = []
    while sum(len(v) for v in out) < n:
        out.append(fe.extract(_warp(frames[len(out) % len(frames)], rng), n_points=15).views)
    return np.concatenate(out)[:n]


def opencv_floor_per_s(brain, frames: list[np.ndarray], *, min_time_s: float = 0.5) -> float:
    """Frames/s of the OpenCV calls alone that the model prescribes per frame: two Sobel
    filters, the DoG's two Gaussian blurs, the 3x3 dilation of the local-maximum test, the
    views' blur and log-polar remap, and the SAW's L1 search of 15 views in 500 neurons.

    A ceiling for the per-frame loop: everything else (numpy, Python) costs nothing there.
    """
    from berenson.neural.saw import _quantise
    from berenson.vision.frontend import _ksize

    fe = brain.frontend
    p = fe.params
    prepared = []
    for img in frames:
        frame, _ = fe.prepare(img)
        grad = fe.gradient(frame)
        pts, _ = fe.focus_points(fe.saliency(grad), p.n_test)
        dx, dy = fe._offsets
        mapx = (pts[:, 0:1].astype(np.float32) + dx[None, :]).astype(np.float32)
        mapy = (pts[:, 1:2].astype(np.float32) + dy[None, :]).astype(np.float32)
        q = _quantise(fe.local_views(frame, pts))
        prepared.append((frame, grad, mapx, mapy, q))
    w8 = brain.saw._w8[: brain.saw.n_used]
    k1, k2 = _ksize(p.dog_sigma1_px), _ksize(p.dog_sigma2_px)
    kernel = np.ones((3, 3), np.uint8)
    i = [0]

    def calls() -> None:
        frame, grad, mapx, mapy, q = prepared[i[0] % len(prepared)]
        i[0] += 1
        cv2.Sobel(frame, cv2.CV_32F, 1, 0, ksize=3)
        cv2.Sobel(frame, cv2.CV_32F, 0, 1, ksize=3)
        c = cv2.GaussianBlur(grad, k1, p.dog_sigma1_px, borderType=cv2.BORDER_REFLECT)
        cv2.GaussianBlur(grad, k2, p.dog_sigma2_px, borderType=cv2.BORDER_REFLECT)
        cv2.dilate(c, kernel)
        src = cv2.GaussianBlur(frame, (0, 0), p.view_blur_px) if p.view_blur_px > 0 else frame
        cv2.remap(src, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
        cv2.batchDistance(q, w8, cv2.CV_32S, normType=cv2.NORM_L1, K=3)

    return rate(calls, min_time_s=min_time_s)


@register("vision")
def bench_vision(quick: bool) -> dict[str, float | int | str]:
    """frames/s of the per-frame loop (15 points, 500 neurons, one core) and SAW learning speed.

    ``opencv_floor_frames_per_s`` is the rate of the frame's prescribed OpenCV calls alone
    (:func:`opencv_floor_per_s`), ``opencv_share_of_frame`` their share of the frame's time;
    ``opencv_share_of_frame_interleaved`` the median of the same ratio over five pairs of
    short windows taken one right after the other (steadier on a shared machine).
    """
    from berenson.neural.saw import SAW, SAWParams
    from berenson.vision import FrontEnd, compiled

    frames = _frames()
    brain = _full_brain(frames)
    fe = FrontEnd()
    min_t = 0.3 if quick else 2.0
    i = [0]

    def frame_loop() -> None:
        brain.answer(frames[i[0] % len(frames)])
        i[0] += 1

    def front_only() -> None:
        fe.extract(frames[i[0] % len(frames)], n_points=15)
        i[0] += 1

    threads = cv2.getNumThreads()
    fps_all = rate(frame_loop, min_time_s=min_t)
    cv2.setNumThreads(1)  # "on one core": OpenCV would otherwise use every core
    try:
        fps = rate(frame_loop, min_time_s=min_t)
        fe_fps = rate(front_only, min_time_s=min_t)
        floor_fps = opencv_floor_per_s(brain, frames, min_time_s=min_t)
        # The same ratio from short alternating windows (frame, floor, frame, floor, ...):
        # on a shared machine the load moves between two long windows, less within a pair.
        pairs = [
            (rate(frame_loop, min_time_s=min_t / 5), opencv_floor_per_s(brain, frames, min_time_s=min_t / 5))
            for _ in range(5)
        ]  # fmt: skip
    finally:
        cv2.setNumThreads(threads)

    n_views = 300 if quick else 2000
    views = _views(frames, n_views)
    t0 = time.perf_counter()
    saw = SAW(SAWParams(n_max=500))
    for v in views:
        saw.learn(v)
    saw_rate = n_views / (time.perf_counter() - t0)
    out: dict[str, float | int | str] = {
        "frames_per_s": fps,
        "frames_per_s_all_cores": fps_all,
        "opencv_threads": threads,
        "frontend_frames_per_s": fe_fps,
        "what_where_share_of_frame": 1.0 - fps / fe_fps if fe_fps > 0 else 0.0,
        "opencv_floor_frames_per_s": floor_fps,
        "opencv_share_of_frame": fps / floor_fps if floor_fps > 0 else 0.0,
        "opencv_share_of_frame_interleaved": float(np.median([a / b for a, b in pairs])),
        "frames_per_s_per_core": fps,  # one OpenCV thread, one core
        "numba_kernels": compiled.available(),  # berenson[fast]: the compiled focus points
        "frames_per_s_per_core_all_cores": fps_all / max(threads, 1),
        "saw_learn_per_s": saw_rate,
        "saw_neurons_after_learning": saw.n_used,
        "saw_learn_views": n_views,
        "seeds_frames_per_s": "16-20",
    }
    try:
        from artlib import FuzzyART
    except ImportError:
        out["artlib"] = "not installed (pip install 'berenson[artlib]')"
        return out
    # FuzzyART on the same views (complement coding by artlib), one online sample at a time
    n_art = min(n_views, 10 if quick else 100)
    art = FuzzyART(rho=0.9, alpha=1e-3, beta=1.0)
    x = np.asarray(views[:n_art], dtype=float)
    art.set_data_bounds(np.zeros(x.shape[1]), np.ones(x.shape[1]))
    xp = art.prepare_data(x)
    t0 = time.perf_counter()
    for row in xp:
        art.partial_fit(row[None, :])
    art_rate = n_art / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    saw2 = SAW(SAWParams(n_max=500))
    for v in views[:n_art]:
        saw2.learn(v)
    saw_same = n_art / (time.perf_counter() - t0)
    out.update({
        "artlib_fuzzyart_learn_per_s": art_rate,
        "saw_learn_per_s_same_inputs": saw_same,
        "saw_vs_fuzzyart_speedup": saw_same / art_rate if art_rate > 0 else float("inf"),
        "artlib_fuzzyart_clusters": int(art.n_clusters),
        "artlib_views": n_art,
    })  # fmt: skip
    return out
