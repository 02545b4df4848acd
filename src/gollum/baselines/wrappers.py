"""Gymnasium wrappers that give the deep-RL baselines GOLLUM's protocol.

- :class:`StanceActions`: actions a ∈ [−1, 1]^N_a are offsets from the same
  standing posture GOLLUM uses (q = q₀ + a, clipped to the joint limits of
  the env's ``output_spec``), as GOLLUM's motor layer M ∈ (−1, 1) is
  (Stable-Baselines3 documentation: position targets in [−1, 1] around a
  nominal stance).
- :class:`ProprioceptiveObservation`: the env's feedback signals (21 on MORF)
  plus its joint angles and velocities (``joint_state()``, 18 + 18 on MORF),
  where the env has them. A feed-forward DNN needs the joint state to produce
  a rhythm; GOLLUM's rings make their own.
- :class:`ContinualEpisodes`: 30-step episodes truncated, but reset() after
  the first does not reset the simulation, so every method walks the same
  uninterrupted 6 000 steps (the paper's protocol).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from gollum.envs import DEFAULT_ROBOT
from gollum.envs.contract import optional


class StanceActions(gym.ActionWrapper):
    """a ∈ [−1, 1]^N_a → q = clip(q₀ + a, limits) of the env's output spec."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.spec_out = env.unwrapped.output_spec  # type: ignore[attr-defined]
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.spec_out.n_joints,), np.float32)

    def action(self, action: np.ndarray) -> np.ndarray:
        return self.spec_out.stance_targets(action)


class ProprioceptiveObservation(gym.ObservationWrapper):
    """[FB, joint angles, joint velocities] (the env's ``joint_state()``;
    FB alone for an env without one)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        base: Any = env.unwrapped
        self._joints = optional(base, "joint_state")
        extra = len(self._joints()) if self._joints is not None else 0
        n = int(np.prod(env.observation_space.shape or (0,))) + extra
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float64)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        if self._joints is None:
            return np.asarray(observation, dtype=float)
        return np.concatenate([observation, self._joints()])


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


def baseline_env(steps: int = 30, env_id: str = DEFAULT_ROBOT) -> gym.Env:
    """The robot ``env_id`` on the level floor with the three wrappers
    (speed reward = the env's reward)."""
    from gollum.envs import make_env

    env = make_env(env_id)
    return ContinualEpisodes(ProprioceptiveObservation(StanceActions(env)), steps)
