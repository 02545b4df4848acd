"""The one control loop of every rollout without learning (a film, a frozen
evaluation, a demo, an XAI trace, a baseline's episode, a robot run): a
policy acts on each observation, the env steps; the loop that learns is
:func:`gollum.learning.loop.run_episode`."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

Act = Callable[[np.ndarray], np.ndarray]
"""observation → action (joint targets)."""


def drive(
    env: Any,  # noqa: ANN401 - any robot env
    act: Act,
    obs: np.ndarray | None,
    steps: int,
) -> Iterator[tuple[np.ndarray, dict[str, Any]]]:
    """``steps`` control steps of ``act`` on ``env`` from the observation
    ``obs`` (no reset): after each, the new observation and the step's info."""
    for _ in range(steps):
        obs, _, _, _, info = env.step(act(obs))  # type: ignore[arg-type]
        yield obs, info


def timed(policy: Callable[[np.ndarray, float], np.ndarray], dt: float) -> Act:
    """A policy of (observation, time since the start in s) as an :data:`Act`
    called once per control step of ``dt`` seconds."""
    step = itertools.count()
    return lambda obs: policy(obs, next(step) * dt)
