"""``gollum sim`` and ``gollum video``: drive a robot with a fixed policy or a
run's trained network, optionally filmed; any robot of the env contract
(docs/robots.md) that renders ``rgb_array``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import gollum.envs  # noqa: F401 - registers the robots
from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.conditions import Condition
from gollum.envs.contract import has
from gollum.envs.rollout import drive, timed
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


FIXED = ("stand", "gait")
"""The policies that are no network."""


def fixed_policy(name: str, env: Any) -> Policy:  # noqa: ANN401 - a robot env
    """``stand`` (the robot's standing posture) or ``gait`` (the env's
    scripted gait, where it has one: MORF's tripod, the amputated MORF's trot)."""
    if name == "stand":
        posture = env.output_spec.offsets.copy()
        return lambda obs, t: posture
    if name != "gait":
        raise ValueError(f"unknown policy {name!r}: {', '.join(FIXED)} or a network .npz")
    if not has(env, "scripted_gait"):
        name = getattr(env.spec, "id", type(env).__name__)
        raise ValueError(f"{name} has no scripted gait; give --policy stand or a network")
    gait = env.scripted_gait()
    return lambda obs, t: gait(t)


def robot(env_id: str, condition: Condition, n_feedback: int | None, **render: Any) -> Any:  # noqa: ANN401
    """The robot ``env_id`` on ``condition``, with the command inputs if a
    network reading ``n_feedback`` signals needs them (a clear error if it
    reads neither count)."""
    env = make_env(env_id, condition, False, **render)
    plain = env.observation_space.shape[0]
    if n_feedback in (None, plain):
        return env
    env.close()
    commanded = make_env(env_id, condition, True, **render)
    if commanded.observation_space.shape[0] != n_feedback:
        raise ValueError(
            f"the network reads {n_feedback} feedback signals; {env_id} gives {plain} "
            f"(or {commanded.observation_space.shape[0]} with its command inputs)"
        )
    return commanded


def _render_options(size: tuple[int, int]) -> dict[str, Any]:
    """Offscreen rendering at ``size`` (MORF and the Gymnasium adapters)."""
    return {"render_mode": "rgb_array", "width": size[0], "height": size[1]}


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
    policy: str = "gait",
    seconds: float = 5.0,
    video: Path | None = None,
    size: tuple[int, int] = (480, 360),
    env_id: str = DEFAULT_ROBOT,
) -> SimResult:
    """Run ``policy`` on ``condition`` for ``seconds`` on the robot
    ``env_id``; film it if ``video``."""
    if seconds <= 0:
        raise ValueError(f"seconds must be positive, got {seconds}")
    check_frame_size(size)
    from gollum.network import Policy

    learned = None if policy in FIXED else Policy.load(policy)
    render = _render_options(size) if video else {}
    env = robot(env_id, condition, learned.n_feedback if learned else None, **render)
    obs, _ = env.reset(seed=0)
    if learned is None:
        act = fixed_policy(policy, env)
    else:
        act = lambda o, t: learned.act(o)  # noqa: E731
    if video:
        frames, progress = record_policy(env, act, seconds, obs)
        write_video(frames, video, env.dt)
    else:
        walked = drive(env, timed(act, env.dt), obs, int(seconds / env.dt))
        progress = sum(info["velocity"] * env.dt for _, info in walked)
    env.close()
    return SimResult(seconds, float(np.asarray(progress)), video)


def film_run(
    run_dir: Path, seconds: float = 5.0, out: Path | None = None, activity: bool = False
) -> Path:
    """Film a run's trained network (no learning) on the run's last condition
    and robot; with ``activity``, its C and B activity scrolls beside it."""
    from gollum.learning.loop import RunConfig
    from gollum.runs import read_config

    network = run_dir / "network.npz"
    if not run_dir.is_dir():
        raise FileNotFoundError(f"{run_dir}: no such run directory")
    if not network.exists():
        raise FileNotFoundError(
            f"{run_dir}: no network.npz: the run is not finished (`gollum resume {run_dir}`)"
        )
    config = RunConfig.from_json(read_config(run_dir))
    condition = config.schedule.at(config.schedule.episodes - 1)
    out = out or run_dir / "video.mp4"
    if not activity:
        simulate(condition, str(network), seconds, out, env_id=config.env_id)
        return out
    from gollum.network import Policy
    from gollum.viz.video import record_with_activity

    learned = Policy.load(network)
    env = robot(config.env_id, condition, learned.n_feedback, **_render_options((480, 360)))
    obs, _ = env.reset(seed=0)
    learned.reset(obs)
    write_video(record_with_activity(env, learned, seconds, obs), out, env.dt)
    env.close()
    return out


def terrain_gallery(
    path: str | Path, seconds: float = 1.0, size: tuple[int, int] = (320, 240)
) -> Path:
    """One still per terrain (MORF's scripted tripod gait after ``seconds``),
    as a PNG grid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gollum.envs.arena.terrains import TERRAINS
    from gollum.viz.plots import save_figure

    fig, axes = plt.subplots(2, 3, figsize=(12, 6.4))
    for ax, name in zip(axes.ravel(), TERRAINS, strict=True):
        env = make_env(
            DEFAULT_ROBOT, Condition(name), render_mode="rgb_array", width=size[0], height=size[1]
        )
        obs, _ = env.reset(seed=0)
        frames, _ = record_policy(env, fixed_policy("gait", env), seconds, obs)
        env.close()
        ax.imshow(frames[-1])
        ax.set_title(name)
        ax.axis("off")
    return save_figure(fig, Path(path))
