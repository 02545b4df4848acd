"""Frozen evaluation: a network's skill on a condition, learning and exploration off.

The continual-learning field measures forgetting this way (e.g. Continual
World, Wołczyk et al., NeurIPS 2021): after each new task, every earlier task
is evaluated with the current weights frozen. Here a copy of the network
(its mean weights θ, no exploration noise) walks ``steps`` control steps on
a separate env instance set to the condition, so the run being evaluated —
its env, network state, learner and RNG — is left exactly as it was.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import gollum.envs  # noqa: F401 - registers the envs
from gollum.envs.conditions import Condition, Schedule
from gollum.learning.loop import RunConfig, advance, make_env, start
from gollum.network.control import GollumNetwork
from gollum.rewards import RewardName, reward

EVALUATION_STEPS = 100
"""5 s of walking at 20 Hz."""


@dataclass(frozen=True)
class Evaluation:
    """Mean per-step reward and forward speed of one frozen rollout."""

    reward: float
    speed_cm_s: float


def frozen(
    network: GollumNetwork,
    condition: Condition,
    reward_name: RewardName,
    env_id: str = "gollum/MORF-v0",
    steps: int = EVALUATION_STEPS,
    seed: int = 0,
) -> Evaluation:
    """Walk a copy of ``network`` on ``condition`` with learning off."""
    net = copy.deepcopy(network)
    env = make_env(env_id, condition)
    try:
        obs, _ = env.reset(seed=seed)
        net.reset(obs)
        rewards, speeds = [], []
        for _ in range(steps):
            obs, _, _, _, info = env.step(net.step(obs))
            rewards.append(reward(reward_name, info))
            speeds.append(info["velocity"])
    finally:
        env.close()
    return Evaluation(float(np.mean(rewards)), 100.0 * float(np.mean(speeds)))


def distinct_conditions(schedule: Schedule) -> list[Condition]:
    """The schedule's conditions, each once, in order of first appearance."""
    out: list[Condition] = []
    for _, c in schedule.changes:
        if c not in out:
            out.append(c)
    return out


def segment_ends(schedule: Schedule) -> list[int]:
    """Episodes done at the end of each segment of ``schedule``."""
    return [e for e, _ in schedule.changes[1:]] + [schedule.episodes]


def learn_evaluated(
    config: RunConfig, directory: str | Path, steps: int = EVALUATION_STEPS
) -> tuple[list[dict[str, Any]], list[list[Evaluation]]]:
    """Learn ``config``'s schedule in ``directory``; at the end of every
    segment evaluate the frozen network on every distinct condition.

    Returns the records and the matrix R[segment][condition] (conditions in
    :func:`distinct_conditions` order). The run itself is the same as
    :func:`gollum.learning.loop.learn`'s.
    """
    conditions = distinct_conditions(config.schedule)
    ends = set(segment_ends(config.schedule))
    records: list[dict[str, Any]] = []
    matrix: list[list[Evaluation]] = []

    def on_record(record: dict[str, Any]) -> None:
        records.append(record)
        if record["episode"] + 1 in ends:
            net = run.learner.net
            matrix.append(
                [
                    frozen(net, c, config.learner.reward, config.env_id, steps, config.seed)
                    for c in conditions
                ]
            )

    run = start(config, directory)
    try:
        advance(run, progress=False, on_record=on_record)
    finally:
        run.close()
    return records, matrix
