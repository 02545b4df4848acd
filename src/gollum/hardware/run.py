"""``gollum ros-learn`` and ``gollum ros-run``: a run directory over ROS, as
``gollum learn`` writes one, and a trained network driving the robot."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from gollum.envs.conditions import Condition, Schedule
from gollum.envs.rollout import drive
from gollum.logs import NO_LOGS, Logs
from gollum.network import Policy

ENV_ID = "gollum/MORF-ros-v0"


def ros_learn(directory: Path, episodes: int, seed: int = 0, logs: Logs = NO_LOGS) -> Path:
    """Learn ``episodes`` on the robot over ROS into ``directory`` (resumed if
    it holds a started run). No frozen evaluation: it would need a second
    robot in the state of the first. Ctrl-C leaves the robot standing."""
    from gollum.experiments.runner import run_one
    from gollum.learning.loop import RunConfig

    config = RunConfig(
        Schedule.constant(Condition(), episodes), seed=seed, env_id=ENV_ID, evaluation_steps=0
    )
    with standing_on_exit():
        return run_one(config, directory, logs=logs)


def ros_run(policy: Policy, seconds: float) -> float:
    """Drive the robot with a learned ``policy`` (frozen) for ``seconds``;
    its mean progress (cm/s). Leaves it standing."""
    import gymnasium as gym

    import gollum.envs  # noqa: F401 - registers the robots

    if seconds <= 0:
        raise ValueError(f"seconds must be positive, got {seconds}")
    env: Any = gym.make(ENV_ID).unwrapped
    with standing_on_exit():
        obs, _ = env.reset()
        policy.reset(obs)
        print(f"gollum: driving the robot for {seconds:g} s", file=sys.stderr, flush=True)
        walked = drive(env, policy.act, obs, int(seconds / env.dt))
        speeds = [info["velocity"] for _, info in walked]
    return 100.0 * float(np.mean(speeds))


@contextmanager
def standing_on_exit() -> Iterator[None]:
    """However the block ends (done, an error, Ctrl-C), every robot env of
    this process sends the standing posture."""
    from gollum.envs.morf.ros import RosMorfEnv

    try:
        yield
    finally:
        for env in list(RosMorfEnv.live):
            env.stand()
