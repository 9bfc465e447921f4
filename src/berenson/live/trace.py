"""What the live pages and the visit's video draw of the motor loop: the heading field's
activity, the recent compass headings and the path walked."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class MotorTrace:
    """The motor loop as drawn: ``activity`` (the field, averaged over 5 neurons when it
    divides), every compass heading in degrees and every position (x_m, y_m)."""

    activity: np.ndarray = field(default_factory=lambda: np.zeros(0))
    headings: list[float] = field(default_factory=list)
    path: list[tuple[float, float]] = field(default_factory=list)

    def add(self, output: Any, robot: Any) -> None:
        """One motor tick: ``output.activity`` and ``robot.pose``."""
        a = np.asarray(output.activity, float)
        self.activity = a.reshape(-1, 5).mean(axis=1) if a.size % 5 == 0 else a
        p = robot.pose
        self.headings.append(math.degrees(p.theta_rad))
        self.path.append((p.x_m, p.y_m))
