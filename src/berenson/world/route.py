"""Is a museum's route followable? Each leg of the tour checked against the walls.

The route follower heads straight for the next waypoint by compass (MODEL section 5), so a
leg that runs through a wall, or grazes a wall's end closer than the body can pass, leaves
the robot pushing against the obstacles' repulsion: a local minimum of the heading field.
The follower's stall rule (``BehaviourParams.route_stall_s``) gets it out on any museum;
this check says where a route needs it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from berenson.world.museum import ROBOT_RADIUS_M

#: A leg must keep this far from every wall, obstacle and pedestal: the body's radius and
#: 0.3 m for the range sensors' repulsion (active within 1 m) to let it pass.
ROUTE_CLEARANCE_M = ROBOT_RADIUS_M + 0.3


def leg_clearance_m(
    museum: Any, route: np.ndarray | None = None, *, step_m: float = 0.05
) -> np.ndarray:
    """The smallest distance from each leg of the cyclic route to the museum's solids.

    Leg ``k`` runs from waypoint ``k`` to waypoint ``k + 1`` (the last back to the first);
    it is sampled every ``step_m``, so a leg through a thin wall reads about 0.
    """
    w = np.asarray(museum.route if route is None else route, dtype=float).reshape(-1, 2)
    if len(w) < 2:
        return np.zeros(0)
    if not (math.isfinite(step_m) and step_m > 0):
        raise ValueError("step_m must be > 0")
    out = np.empty(len(w))
    for k in range(len(w)):
        a, b = w[k], w[(k + 1) % len(w)]
        n = max(2, int(math.ceil(float(np.hypot(*(b - a))) / step_m)) + 1)
        pts = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        out[k] = float(museum.clearance(pts).min())
    return out


def route_problems(
    museum: Any, route: np.ndarray | None = None, *, min_clearance_m: float = ROUTE_CLEARANCE_M
) -> list[str]:
    """One line per waypoint outside the museum and per leg closer than ``min_clearance_m``
    to a solid (empty when every leg is clear in a straight line)."""
    w = np.asarray(museum.route if route is None else route, dtype=float).reshape(-1, 2)
    problems = [
        f"waypoint {k} ({x:g}, {y:g}) is outside the museum or inside an obstacle"
        for k, (x, y) in enumerate(w)
        if not museum.inside(np.array([[x, y]]))[0]
    ]
    for k, c in enumerate(leg_clearance_m(museum, w)):
        if c < min_clearance_m:
            a, b = w[k], w[(k + 1) % len(w)]
            problems.append(
                f"leg {k} ({a[0]:g}, {a[1]:g}) -> ({b[0]:g}, {b[1]:g}) passes {c:.2f} m from a "
                f"wall or obstacle (< {min_clearance_m:g} m)"
            )
    return problems
