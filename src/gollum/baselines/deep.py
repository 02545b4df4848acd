"""DNN + PPO and DNN + DroQ on any robot (default MORF), sized to a 6 000-step
budget; the networks are sized from the wrapped env's spaces.

Settings and their sources (Stable-Baselines3 documentation; the GOLLUM paper's baseline settings):

PPO (stable-baselines3): ``n_steps`` 300 (10 episodes per update, so 6 000
steps give 20 updates, and the rollout divides the budget — §3.3; a budget
it does not divide trains to the next whole rollout and records its first
``episodes``),
``batch_size`` 100, ``n_epochs`` 10, lr 3e-4 constant (the zoo's 2e-5 is for
1e6 steps), γ 0.95 (1.5 s episodes), λ 0.95, clip 0.2, VecNormalize on
observations and rewards (SB3 tips), ``log_std_init`` −1 (std ≈ 0.37 in
action units, for position control), MlpPolicy [64, 64] tanh.

DroQ (:mod:`gollum.baselines.droq`): 2 critics [256, 256], Dropout 0.01 +
LayerNorm, 20 critic updates per env step, one actor/temperature update per
env step, mean-Q actor loss, Adam 3e-4, batch 256, γ 0.99, τ 0.005; warm-up
300 random steps (10 episodes; the published 5 000 would eat the budget),
target entropy −|A|/2 (Walk in the Park; −9 on MORF's 18 joints), initial
temperature 0.1 (§1.6).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from gollum.baselines import saved
from gollum.baselines.wrappers import baseline_env
from gollum.envs import DEFAULT_ROBOT
from gollum.rewards import total_power


class EpisodeMeter(gym.Wrapper):
    """Keeps the mean forward speed (cm/s) and the mean power drawn (W, all
    motors) of every 30-step episode."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.speeds: list[float] = []
        self.powers: list[float] = []
        self._v: list[float] = []
        self._p: list[float] = []

    def step(self, action: np.ndarray) -> Any:  # noqa: ANN401
        out = self.env.step(action)
        self._v.append(out[4]["velocity"])
        self._p.append(total_power(out[4]))
        if out[3]:
            self.speeds.append(100.0 * float(np.mean(self._v)))
            self.powers.append(float(np.mean(self._p)))
            self._v, self._p = [], []
        return out

    def episodes(self, n: int) -> tuple[list[float], list[float]]:
        """The first ``n`` episodes' speeds (cm/s) and powers (W)."""
        return self.speeds[:n], self.powers[:n]


PPO_SETTINGS: dict[str, Any] = {
    "batch_size": 100,
    "n_epochs": 10,
    "learning_rate": 3e-4,
    "gamma": 0.95,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
    "log_std_init": -1.0,
}
"""PPO's settings (module docstring); ``n_steps`` is 10 episodes."""

DROQ_SETTINGS: dict[str, Any] = {
    "utd": 20,
    "batch_size": 256,
    "learning_rate": 3e-4,
    "tau": 0.005,
    "gamma": 0.99,
    "target_entropy": None,
    "ent_coef": "auto_0.1",
    "dropout_rate": 0.01,
}
"""DroQ's settings (module docstring); warm-up is 10 episodes;
``target_entropy`` None is −|A|/2 of the robot's action space."""


def _settings(defaults: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    unknown = set(overrides) - set(defaults)
    if unknown:
        raise ValueError(f"unknown settings {sorted(unknown)}; known: {sorted(defaults)}")
    return {**defaults, **overrides}


def _target_entropy(value: float | None, env: gym.Env) -> float:
    """The setting, or −|A|/2 of ``env``'s action space."""
    return float(value) if value is not None else -float(np.prod(env.action_space.shape or ())) / 2


def _logger(model: Any, log_dir: Path | None) -> None:  # noqa: ANN401 - an SB3 algorithm
    """Give ``model`` stable-baselines3's own TensorBoard logger in
    ``log_dir``, or one that writes nothing: without one, SB3's ``learn``
    makes an empty ``SB3-<date>`` folder in the temp directory on every call
    (``configure`` with no folder)."""
    from stable_baselines3.common.logger import Logger, configure

    if log_dir is None:
        model.set_logger(Logger(folder=None, output_formats=[]))
    else:
        model.set_logger(configure(str(log_dir), ["tensorboard"]))


def ppo(
    episodes: int,
    seed: int = 0,
    steps: int = 30,
    save: Path | None = None,
    env_id: str = DEFAULT_ROBOT,
    log_dir: Path | None = None,
    **overrides: Any,  # noqa: ANN401
) -> tuple[list[float], list[float]]:
    """Train DNN + PPO for ``episodes`` × ``steps``; per-episode speeds
    (cm/s) and powers (W).

    ``overrides`` replace entries of :data:`PPO_SETTINGS`; ``save`` is a
    folder that receives the policy and its observation normalisation
    (:mod:`gollum.baselines.saved`: no pickles); ``log_dir`` receives SB3's
    own TensorBoard logs (losses, entropy, …).
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    torch.set_num_threads(1)  # one core per seed; seeds run in parallel

    s = _settings(PPO_SETTINGS, overrides)
    env = EpisodeMeter(baseline_env(steps, env_id))
    vec = VecNormalize(
        DummyVecEnv([lambda: env]), norm_obs=True, norm_reward=True, gamma=s["gamma"]
    )
    rollout = 10 * steps
    model = PPO(
        "MlpPolicy",
        vec,
        n_steps=rollout,
        batch_size=s["batch_size"],
        n_epochs=s["n_epochs"],
        learning_rate=s["learning_rate"],
        gamma=s["gamma"],
        gae_lambda=s["gae_lambda"],
        clip_range=s["clip_range"],
        seed=seed,
        device="cpu",
        verbose=0,
        policy_kwargs={"log_std_init": s["log_std_init"]},
    )
    budget = episodes * steps
    _logger(model, log_dir)
    model.learn(total_timesteps=-(-budget // rollout) * rollout)  # whole rollouts, budget met
    if save is not None:
        saved.save(save, "ppo", model, vec)
    return env.episodes(episodes)


def droq(
    episodes: int,
    seed: int = 0,
    steps: int = 30,
    save: Path | None = None,
    env_id: str = DEFAULT_ROBOT,
    log_dir: Path | None = None,
    **overrides: Any,  # noqa: ANN401
) -> tuple[list[float], list[float]]:
    """Train DNN + DroQ for ``episodes`` × ``steps``; per-episode speeds
    (cm/s) and powers (W).

    ``overrides`` replace entries of :data:`DROQ_SETTINGS`; ``save`` is a
    folder that receives the policy (:mod:`gollum.baselines.saved`);
    ``log_dir`` receives SB3's own TensorBoard logs.
    """
    import torch

    from gollum.baselines.droq import DroQ, DroQPolicy

    torch.set_num_threads(1)

    s = _settings(DROQ_SETTINGS, overrides)
    env = EpisodeMeter(baseline_env(steps, env_id))
    model = DroQ(
        DroQPolicy,
        env,
        learning_starts=min(10 * steps, episodes * steps // 2),
        gradient_steps=s["utd"],
        policy_delay=s["utd"],
        batch_size=s["batch_size"],
        learning_rate=s["learning_rate"],
        tau=s["tau"],
        gamma=s["gamma"],
        target_entropy=_target_entropy(s["target_entropy"], env),
        ent_coef=s["ent_coef"],
        seed=seed,
        device="cpu",
        verbose=0,
        policy_kwargs={"net_arch": [256, 256], "dropout_rate": s["dropout_rate"]},
    )
    _logger(model, log_dir)
    model.learn(total_timesteps=episodes * steps)
    if save is not None:
        saved.save(save, "droq", model)
    return env.episodes(episodes)
