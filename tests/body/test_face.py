"""The simulated head draws the face from servo positions."""

from __future__ import annotations

import numpy as np
import pytest

from berenson.body.face import draw_face, mouth_curvature
from berenson.body.head import DOFS, EXPRESSIONS, pose_us


def _face(e: str) -> np.ndarray:
    return draw_face(dict(zip(DOFS, pose_us(e), strict=True)), size_px=120)


def test_each_expression_draws_a_different_face() -> None:
    faces = {e: _face(e) for e in EXPRESSIONS}
    for f in faces.values():
        assert f.shape == (120, 120, 3) and f.dtype == np.uint8
    for a in EXPRESSIONS:
        for b in EXPRESSIONS:
            if a < b:
                assert np.abs(faces[a].astype(int) - faces[b].astype(int)).sum() > 0
    assert mouth_curvature(dict(zip(DOFS, pose_us("joy"), strict=True))) > 0
    assert mouth_curvature(dict(zip(DOFS, pose_us("sadness"), strict=True))) < 0


def test_face_is_deterministic_and_checks_input() -> None:
    np.testing.assert_array_equal(_face("joy"), _face("joy"))
    with pytest.raises(ValueError, match="jaw"):
        draw_face({d: 1500 for d in DOFS if d != "jaw"})
