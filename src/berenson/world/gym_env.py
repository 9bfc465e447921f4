"""A Gymnasium environment around :class:`SimRobot`: ``BerensonMuseum-v0``.

Observation: the camera image, every range reading and the compass. Action: linear and
angular speed (one 10 Hz command period per step). Reward: the share of the view covered by
artworks, minus a penalty for each blocked move, so a policy learns to look at art without
bumping into anything. ``render()`` returns the top-down map (``rgb_array``).

Importing this module registers the id; :func:`register_envs` does the same explicitly.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from berenson.body.robot import Pose
from berenson.world.museum import Museum, default_museum
from berenson.world.sim import SimParams, SimRobot

ENV_ID = "BerensonMuseum-v0"


class BerensonMuseumEnv(gym.Env):
    """Berenson in a simulated museum, for reinforcement-learning users."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        museum: Museum | None = None,
        *,
        params: SimParams | None = None,
        render_mode: str | None = None,
        max_steps: int = 600,
        collision_penalty: float = 1.0,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}"
            )
        self.museum = museum if museum is not None else default_museum()
        self.params = params = params if params is not None else SimParams()
        self.render_mode = render_mode
        self.max_steps = int(max_steps)
        self.collision_penalty = float(collision_penalty)
        cam, sp, base = params.camera, params.sensors, params.base
        highs = np.concatenate(
            [
                np.full(sp.n_infrared, sp.infrared_max_m),
                np.full(sp.n_ultrasonic, sp.ultrasonic_max_m),
                np.full(sp.laser_beams, sp.laser_max_m),
            ]
        ).astype(np.float32)
        self.observation_space = spaces.Dict(
            {
                "camera": spaces.Box(0, 255, (cam.height_px, cam.width_px), np.uint8),
                "ranges": spaces.Box(np.zeros_like(highs), highs, dtype=np.float32),
                "compass": spaces.Box(-np.pi, np.pi, (1,), np.float32),
            }
        )
        self.action_space = spaces.Box(
            np.array([-base.max_linear_m_s, -base.max_angular_rad_s], dtype=np.float32),
            np.array([base.max_linear_m_s, base.max_angular_rad_s], dtype=np.float32),
            dtype=np.float32,
        )
        self.robot: SimRobot | None = None
        self._steps = 0

    def _obs(self) -> dict[str, np.ndarray]:
        assert self.robot is not None
        scan = self.robot.read_ranges()
        ranges = np.concatenate([scan.infrared_m, scan.ultrasonic_m, scan.laser_m]).astype(
            np.float32
        )
        ranges = np.clip(ranges, 0.0, self.observation_space["ranges"].high)
        heading = np.float32(np.clip(self.robot.read_compass(), -np.pi, np.pi))
        return {
            "camera": self.robot.read_camera(),
            "ranges": ranges,
            "compass": np.array([heading], dtype=np.float32),
        }

    def _info(self) -> dict[str, Any]:
        assert self.robot is not None
        p = self.robot.pose
        return {
            "pose": (p.x_m, p.y_m, p.theta_rad),
            "collisions": self.robot.collisions,
            "time_s": self.robot.time_s,
        }

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Start a new episode (``options={"start": Pose}`` to choose the start pose)."""
        super().reset(seed=seed)
        start = (options or {}).get("start", self.museum.start)
        if not isinstance(start, Pose):
            raise ValueError("options['start'] must be a Pose")
        self.robot = SimRobot(self.museum, start, rng=self.np_random, params=self.params)
        self._steps = 0
        return self._obs(), self._info()

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Hold the action for one command period (0.1 s) and advance the world."""
        if self.robot is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=np.float64).reshape(2)
        before = self.robot.collisions
        self.robot.command(float(a[0]), float(a[1]))
        self.robot.step(1.0 / self.params.base.command_rate_hz)
        self._steps += 1
        seen = sum(t.fraction_of_view for t in self.robot.ground_truth())
        reward = float(seen - self.collision_penalty * (self.robot.collisions - before))
        truncated = self._steps >= self.max_steps
        return self._obs(), reward, False, truncated, self._info()

    def render(self) -> np.ndarray | None:
        """The top-down map as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from berenson.world.render import draw_map

        r = self.robot
        if r is None:
            return draw_map(self.museum)
        ids = [t.artwork_id for t in r.ground_truth()]
        return draw_map(
            self.museum,
            pose=r.pose,
            visitors=r.visitors.circles(),
            trajectory=r.trajectory,
            highlight=ids,
        )


def register_envs() -> None:
    """Register ``BerensonMuseum-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(
            id=ENV_ID, entry_point="berenson.world.gym_env:BerensonMuseumEnv", max_episode_steps=600
        )


register_envs()
