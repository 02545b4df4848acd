"""A synthetic task whose optimum is reachable only through supplementary W_PM.

Two skills on two feedback signals; the robot stays on skill 1. The reward of
a step is −min over the target cycle of the squared distance of M to it,
where the target cycle is what skill 1 draws when it borrows skill 0's
action patterns through W_PM[0:4, 4:8] = 0.3 I. Primary learning of W_M can
approach it only partly; supplementary learning of the cross-subnetwork
W_PM can reach it exactly. Used by ``benchmarks/growth_health.py`` and the
tests to check that supplementary learning helps where the paper says it
should (combining learned skills).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.network import GollumNetwork, OutputSpec, fit_selection

FROZEN_PRIMARY: dict[str, Any] = {
    "primary": {"lr": 1e-9, "sigma": 1e-3, "sigma_min": 1e-3, "sigma_max": 1e-3}
}
"""LearnerConfig overrides that freeze primary learning (W_M stays put)."""


def supplementary_task(seed: int) -> tuple[GollumNetwork, np.ndarray, np.ndarray]:
    """The two-skill network on skill 1, its feedback, and the target cycle."""
    rng = np.random.default_rng(seed)
    templates = np.eye(2) * 0.3
    net = GollumNetwork(2, OutputSpec.uniform(18))
    net.params.W_O[:4] = templates[0]
    net.grow(0)
    net.params.W_O[4:8] = templates[1]
    net.params.W_M[:] = rng.normal(0, 0.4, net.params.W_M.shape)
    fit_selection(net.params, net.structure)
    net.reset(templates[0])
    for _ in range(200):
        net.step(templates[1])
    state = net.state
    net.params.W_PM[0:4, 4:8] = 0.3 * np.eye(4)
    target = []
    for _ in range(22):
        net.step(templates[1])
        target.append(net.signals_M.copy())
    net.params.W_PM[0:4, 4:8] = 0.0
    net.state = state
    return net, templates[1], np.array(target)


def supplementary_task_reward(
    overrides: dict[str, Any], seed: int, episodes: int = 400, steps: int = 30
) -> float:
    """Mean reward of the last 10 episodes of learning the task with
    ``LearnerConfig.from_dict({"neurogenesis": False, **overrides})``."""
    net, fb, target = supplementary_task(seed)
    learner = GollumLearner(
        net, LearnerConfig.from_dict({"neurogenesis": False, **overrides}), seed=seed
    )
    rewards = []
    for _ in range(episodes):
        learner.begin_episode(fb)
        total = 0.0
        for _ in range(steps):
            learner.act(fb)
            r = -float(np.min(((target - net.signals_M) ** 2).mean(axis=1)))
            learner.reward(r)
            total += r
        learner.end_episode()
        rewards.append(total / steps)
    return float(np.mean(rewards[-10:]))
