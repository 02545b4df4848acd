"""Trained controllers as XAI rollouts (the protocol of :mod:`gollum.interpret.metrics`).

Every controller of ``gollum compare`` is saved in a folder
``<method>_seed<s>/`` (:func:`gollum.experiments.compare.controller_dir`):

- GOLLUM ``network.npz``; hidden = C, B, PM; tree inputs = B.
- CPG-RBF ``cpg_rbf.npz`` (3 × 20 weights, CPG period); hidden = the 2 CPG and 40
  kernel neurons; tree inputs = the 40 kernels.
- DNN + PPO ``ppo.pt`` (+ ``ppo.json``, ``ppo_normalization.npz``); DNN +
  DroQ ``droq.pt`` (+ ``droq.json``), saved without pickles
  (:mod:`gollum.baselines.saved`);
  hidden = both hidden layers of the policy (actor) network; tree inputs =
  the last hidden layer. The deterministic action (PPO: the Gaussian's
  mean, clipped; DroQ: tanh of the mean) is mapped to joint targets as in
  training (standing posture + action, clipped to the limits).

A rollout ``rollout(index)`` walks 120 control steps on the level floor of
the robot ``env_id`` (MORF by default; any robot of ``gollum compare
--env``) without learning, after ``7 · index`` warm-up steps (so the test
rollout, index 1, starts at another phase of the gait).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.rollout import drive
from gollum.interpret.metrics import Trace, trace

STEPS = 120
OFFSET = 7

Rollout = Callable[[int], Trace]
Step = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]
"""observation → (hidden, tree inputs, joint targets)."""


def _walk(make: Callable[[], tuple[Any, Step]], index: int, steps: int) -> Trace:
    env, step = make()
    obs, _ = env.reset(seed=index)
    rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    def act(o: np.ndarray) -> np.ndarray:
        rows.append(step(o))
        return rows[-1][2]

    for _ in drive(env, act, obs, index * OFFSET + steps):
        pass
    return trace(rows[index * OFFSET :])


def gollum_rollout(
    net_path: str | Path, steps: int = STEPS, env_id: str = DEFAULT_ROBOT
) -> Rollout:
    """Rollouts of a saved GOLLUM network."""
    from gollum.network import load

    def make() -> tuple[Any, Step]:
        net = load(net_path)

        def step(obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            q = net.step(obs)
            s = net.signals
            return np.concatenate([s["C"], s["B"], s["PM"]]), s["B"], q

        return make_env(env_id), step

    return lambda index: _walk(make, index, steps)


def cpg_rbf_rollout(
    weights: np.ndarray, period: int = 30, steps: int = STEPS, env_id: str = DEFAULT_ROBOT
) -> Rollout:
    """Rollouts of a CPG-RBF controller with ``weights`` (MORF: 3 × 20)."""
    from gollum.baselines.cpg_rbf_pibb import for_body

    def make() -> tuple[Any, Step]:
        env = make_env(env_id)
        c = for_body(env, period, np.array(weights, dtype=float))

        def step(obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            q = c.step(obs)
            return np.concatenate([c.o, c.activity]), c.activity, q

        return env, step

    return lambda index: _walk(make, index, steps)


def _layers(sequential: Any, x: Any) -> tuple[Any, list[np.ndarray]]:  # noqa: ANN401
    """Run an MLP ``Sequential``; its output and every activation layer's output."""
    from torch import nn

    hidden = []
    for module in sequential:
        x = module(x)
        if not isinstance(module, nn.Linear):
            hidden.append(x.detach().numpy()[0].copy())
    return x, hidden


def dnn_rollout(
    folder: str | Path, method: str, steps: int = STEPS, env_id: str = DEFAULT_ROBOT
) -> Rollout:
    """Rollouts of a saved DNN + PPO or DNN + DroQ policy."""
    import torch

    from gollum.baselines import saved
    from gollum.baselines.wrappers import ProprioceptiveObservation, baseline_env

    policy, normalize = saved.load(Path(folder), method, baseline_env(env_id=env_id))
    body, head = saved.actor(method, policy)

    def make() -> tuple[Any, Step]:
        robot = make_env(env_id)
        stance_targets = robot.output_spec.stance_targets
        env = ProprioceptiveObservation(robot)

        def step(obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            x = torch.as_tensor(normalize(obs), dtype=torch.float32)[None]
            with torch.no_grad():
                latent, hidden = _layers(body, x)
                a = head(latent).numpy()[0]
            return np.concatenate(hidden), hidden[-1], stance_targets(a)

        # the policy sees the training observation; the env takes joint targets
        return env, step

    return lambda index: _walk(make, index, steps)
