"""Gymnasium wrappers that give the deep-RL baselines GOLLUM's protocol.

- :class:`StanceActions`: actions a ∈ [−1, 1]^18 are offsets from the same
  standing posture GOLLUM uses (q = q₀ + a, clipped to the joint limits), as
  GOLLUM's motor layer M ∈ (−1, 1) is (Stable-Baselines3 documentation: position
  targets in [−1, 1] around a nominal stance).
- :class:`ProprioceptiveObservation`: the paper's 21 feedback signals plus
  joint angles and velocities (18 + 18). A feed-forward DNN needs the joint
  state to produce a rhythm; GOLLUM's rings make their own.
- :class:`ContinualEpisodes`: 30-step episodes truncated, but reset() after
  the first does not reset the simulation, so every method walks the same
  uninterrupted 6 000 steps (the paper's protocol).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from gollum.envs.morf import constants as K
from gollum.envs.morf.env import stance_targets


class StanceActions(gym.ActionWrapper):
    """a ∈ [−1, 1]^18 → q = clip(q₀ + a, limits)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (len(K.JOINTS),), np.float32)

    def action(self, action: np.ndarray) -> np.ndarray:
        return stance_targets(action)


class ProprioceptiveObservation(gym.ObservationWrapper):
    """[FB (21), joint angles (18), joint velocities (18)]."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        n = int(np.prod(env.observation_space.shape or (0,))) + 2 * len(K.JOINTS)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float64)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        base: Any = self.env.unwrapped
        return np.concatenate([observation, base.joint_state()])


class ContinualEpisodes(gym.Wrapper):
    """Truncate every ``steps`` steps; only the very first reset resets the sim."""

    def __init__(self, env: gym.Env, steps: int = 30) -> None:
        super().__init__(env)
        self.steps = steps
        self._t = 0
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:  # noqa: ANN401
        self._t = 0
        if self._obs is None:
            self._obs, info = self.env.reset(**kwargs)
            return self._obs, info
        return self._obs, {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, _, info = self.env.step(action)
        self._obs = obs
        self._t += 1
        return obs, float(reward), terminated, self._t >= self.steps, info


def baseline_env(steps: int = 30, **kwargs: Any) -> gym.Env:  # noqa: ANN401
    """MORF with the three wrappers (speed reward = the env's reward)."""
    from gollum.envs.morf.env import MorfEnv

    return ContinualEpisodes(ProprioceptiveObservation(StanceActions(MorfEnv(**kwargs))), steps)
