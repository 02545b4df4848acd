"""``gollum sim``: drive the MORF env with a fixed policy, optionally filmed."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import gollum.envs  # noqa: F401 - registers the robots
from gollum.envs.conditions import Condition
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import COMMAND_NAMES, OBSERVATION_NAMES, MorfEnv
from gollum.envs.morf.gaits import Tripod
from gollum.viz.video import Policy, record_policy, write_video


@dataclass(frozen=True)
class SimResult:
    """What a fixed-policy run measured."""

    seconds: float
    progress_m: float
    video: Path | None

    @property
    def speed_cm_s(self) -> float:
        """Mean progress along the command (cm/s)."""
        return 100.0 * self.progress_m / self.seconds


def make_policy(name: str) -> tuple[Policy, int | None]:
    """``tripod``, ``stand``, or the path of a saved GOLLUM network (run as
    is); with the number of feedback signals the policy reads (None: any)."""
    if name == "tripod":
        gait = Tripod()
        return (lambda obs, t: gait(t)), None
    if name == "stand":
        return (lambda obs, t: K.standing_pose()), None
    from gollum.network import load

    net = load(name)
    net.reset()
    return (lambda obs, t: net.step(obs)), net.n_feedback


def _env(
    condition: Condition, n_feedback: int | None, env_id: str = "gollum/MORF-v0", **render: Any
) -> MorfEnv:
    """The robot ``env_id`` on ``condition``, with the command inputs if the
    policy reads them."""
    plain = len(OBSERVATION_NAMES)
    commands = n_feedback == plain + len(COMMAND_NAMES)
    if n_feedback not in (None, plain) and not commands:
        raise ValueError(
            f"the network reads {n_feedback} feedback signals; MORF gives {plain} "
            f"(or {plain + len(COMMAND_NAMES)} with its command inputs)"
        )
    env = gym.make(env_id, **condition.to_dict(), commands=commands, **render).unwrapped
    if not isinstance(env, MorfEnv):
        raise ValueError(f"gollum sim and video drive MORF robots; {env_id} is not one")
    return env


MAX_FRAME = 4096
"""Largest video frame side (pixels) the offscreen renderer is asked for."""


def check_frame_size(size: tuple[int, int]) -> None:
    """A ``ValueError`` unless both sides are within 16 … ``MAX_FRAME`` pixels."""
    if not all(16 <= s <= MAX_FRAME for s in size):
        raise ValueError(
            f"video size must be 16 … {MAX_FRAME} pixels per side, got {size[0]} × {size[1]}"
        )


def simulate(
    condition: Condition,
    policy: str = "tripod",
    seconds: float = 5.0,
    video: Path | None = None,
    size: tuple[int, int] = (480, 360),
    env_id: str = "gollum/MORF-v0",
) -> SimResult:
    """Run ``policy`` on ``condition`` for ``seconds`` on the robot
    ``env_id``; film it if ``video``."""
    if seconds <= 0:
        raise ValueError(f"seconds must be positive, got {seconds}")
    check_frame_size(size)
    act, n_feedback = make_policy(policy)
    env = _env(
        condition,
        n_feedback,
        env_id,
        render_mode="rgb_array" if video else None,
        width=size[0],
        height=size[1],
    )
    obs, _ = env.reset(seed=0)
    if video:
        frames, progress = record_policy(env, act, seconds)
        write_video(frames, video)
    else:
        progress = 0.0
        for i in range(int(seconds * 20)):
            obs, reward, *_ = env.step(act(obs, i * env.dt))
            progress += reward * env.dt
    env.close()
    return SimResult(seconds, float(np.asarray(progress)), video)


def film_run(
    run_dir: Path, seconds: float = 5.0, out: Path | None = None, activity: bool = False
) -> Path:
    """Film a run's trained network (no learning) on the run's last condition;
    with ``activity``, its C and B activity scrolls beside the robot."""
    from gollum.learning.loop import RunConfig
    from gollum.runs import read_config

    network = run_dir / "network.npz"
    if not network.exists():
        raise FileNotFoundError(f"{run_dir}: no network.npz (is the run finished?)")
    config = RunConfig.from_json(read_config(run_dir))
    condition = config.schedule.at(config.schedule.episodes - 1)
    out = out or run_dir / "video.mp4"
    if not activity:
        simulate(condition, str(network), seconds, out, env_id=config.env_id)
        return out
    from gollum.network import load
    from gollum.viz.video import record_with_activity

    net = load(network)
    env = _env(condition, net.n_feedback, config.env_id, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    net.reset(obs)
    write_video(record_with_activity(env, net, seconds), out)
    env.close()
    return out
