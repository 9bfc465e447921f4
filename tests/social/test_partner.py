"""The simulated partner: delay, variation, wrong and absent imitations, with a fixed seed."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.social.faces import builtin_faces
from berenson.social.partner import Partner, PartnerParams


@pytest.fixture(scope="module")
def faces():
    return builtin_faces(2, rng=0)


def test_partner_imitates_after_its_delay(faces) -> None:
    p = Partner(faces, "builtin01", PartnerParams(delay_s=0.5, delay_sd_s=0.0), rng=3)
    assert p.expression_at(0.0) == "neutral"  # before any reaction
    p.react(1.0, "surprise")
    assert p.expression_at(1.49) == "neutral"
    assert p.expression_at(1.5) == "surprise"
    p.react(3.0, "positive")
    assert p.expression_at(3.4) == "surprise" and p.expression_at(3.6) == "positive"


def test_partner_fixed_seed_identical_frames(faces) -> None:
    frames = []
    for _ in range(2):
        p = Partner(faces, "builtin02", rng=11)
        p.react(0.0, "negative")
        frames.append([p.frame(t) for t in (0.0, 1.0, 2.5)])
    for a, b in zip(*frames, strict=True):
        assert np.array_equal(a, b)
    other = Partner(faces, "builtin02", rng=12)
    other.react(0.0, "negative")
    assert not np.array_equal(other.frame(1.0), frames[0][1])


def test_partner_variation_is_small(faces) -> None:
    p = Partner(faces, "builtin01", rng=0)
    p.react(0.0, "positive")
    f1, f2 = p.frame(1.0), p.frame(1.5)  # same imitation, sway and noise only
    assert f1.shape == (240, 320) and f1.dtype == np.uint8
    assert 0 < np.abs(f1.astype(int) - f2).mean() < 20
    src = faces.of("builtin01", "positive")[0].image
    # the frame is still the face (correlation with the source image)
    assert np.corrcoef(f1.ravel(), src.ravel())[0, 1] > 0.3


def test_wrong_and_absent_shares(faces) -> None:
    wrong = Partner(faces, "builtin01", PartnerParams(wrong_share=1.0), rng=0)
    absent = Partner(faces, "builtin01", PartnerParams(absent_share=1.0), rng=0)
    for k, v in enumerate(["positive", "negative", "surprise", "neutral"] * 5):
        im = wrong.react(10.0 * k, v)
        assert im.value != v and im.meant == v
        assert absent.react(10.0 * k, v).value is None
    frame = absent.frame(1000.0)
    assert frame.std() < 40  # the background only
    half = Partner(faces, "builtin01", PartnerParams(wrong_share=0.5), rng=0)
    right = sum(half.react(10.0 * k, "positive").value == "positive" for k in range(400))
    assert 160 < right < 240


def test_show_gives_frames(faces) -> None:
    p = Partner(faces, "builtin01", rng=0)
    frames = p.show("surprise", frames=4, frame_hz=10)
    assert len(frames) == 4 and not np.array_equal(frames[0], frames[1])


def test_partner_params_validated(faces) -> None:
    with pytest.raises(ValueError):
        PartnerParams(wrong_share=0.7, absent_share=0.5)
    with pytest.raises(ValueError):
        PartnerParams(delay_s=-1)
    with pytest.raises(ValueError, match="no image"):
        Partner(
            faces.subset(["builtin01"]).__class__(faces.of("builtin01", "positive")), "builtin01"
        )
