"""The Gymnasium environment passes the checker and renders the map."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

from berenson.world.gym_env import ENV_ID, BerensonMuseumEnv, register_envs


def test_check_env_passes() -> None:
    register_envs()
    env = gym.make(ENV_ID, render_mode="rgb_array")
    check_env(env.unwrapped)
    env.close()


def test_reset_step_render() -> None:
    env = BerensonMuseumEnv(render_mode="rgb_array", max_steps=3)
    obs, info = env.reset(seed=4)
    assert obs["camera"].shape == (240, 320) and obs["camera"].dtype == np.uint8
    assert env.observation_space.contains(obs)
    done = False
    n = 0
    while not done:
        obs, reward, term, trunc, info = env.step(np.array([0.3, 0.1], dtype=np.float32))
        assert isinstance(reward, float)
        done = term or trunc
        n += 1
    assert n == 3 and info["collisions"] == 0
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    again, _ = env.reset(seed=4)
    first, _ = BerensonMuseumEnv().reset(seed=4)
    np.testing.assert_array_equal(again["camera"], first["camera"])
