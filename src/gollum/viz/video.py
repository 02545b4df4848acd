"""Videos of the robot from the tracking camera (GIF or MP4)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import numpy as np

from gollum.envs.rollout import drive, timed

Policy = Callable[[np.ndarray, float], np.ndarray]
"""(observation, time in s) → joint targets."""


def write_video(frames: list[Any], path: str | Path, dt: float) -> Path:
    """Write RGB frames, one every ``dt`` seconds (a robot's control step),
    as ``.gif`` or ``.mp4`` (chosen by the suffix)."""
    path, fps = Path(path), round(1.0 / dt)
    if not frames:
        raise ValueError("no frames to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".gif":
        imageio.mimsave(path, frames, duration=1000 / fps, loop=0)
    elif path.suffix == ".mp4":
        imageio.mimsave(path, frames, fps=fps, codec="libx264", macro_block_size=8)
    else:
        raise ValueError(f"video must end in .gif or .mp4, got {path.name!r}")
    return path


def record_policy(
    env: Any,  # noqa: ANN401 - any robot env made with render_mode="rgb_array"
    policy: Policy,
    seconds: float,
    obs: np.ndarray,
) -> tuple[list[np.ndarray], float]:
    """Run ``policy`` from the env's current state and observation ``obs``;
    return frames and the progress (m)."""
    if env.render_mode != "rgb_array":
        raise ValueError("record_policy needs an env made with render_mode='rgb_array'")
    frames, progress = [env.render().copy()], 0.0
    for _, info in drive(env, timed(policy, env.dt), obs, int(seconds / env.dt)):
        progress += info["velocity"] * env.dt
        frames.append(env.render().copy())
    return frames, progress


def activity_strip(history: np.ndarray, height: int, width: int) -> np.ndarray:
    """RGB image of the last steps of activity (rows: neurons, columns: time)."""
    from matplotlib import colormaps

    rows = np.clip(history.T, 0.0, 1.0)  # neurons × time
    rgb = (colormaps["magma"](rows)[..., :3] * 255).astype(np.uint8)
    ys = np.linspace(0, rgb.shape[0] - 1e-9, height).astype(int)
    xs = np.linspace(0, rgb.shape[1] - 1e-9, width).astype(int)
    return rgb[ys][:, xs]


def record_with_activity(
    env: Any,  # noqa: ANN401 - any robot env made with render_mode="rgb_array"
    policy: Any,  # noqa: ANN401 - a gollum.network.Policy
    seconds: float,
    obs: np.ndarray,
    window: int = 40,
) -> list[Any]:
    """Frames of the robot beside the network's C and B activity (scrolling
    over the last ``window`` steps; C above B, one row per neuron), from the
    env's current state and observation ``obs``."""
    if env.render_mode != "rgb_array":
        raise ValueError("record_with_activity needs render_mode='rgb_array'")
    net = policy.network
    history: list[np.ndarray] = [np.zeros(2 * net.n_neurons)] * window
    frames = []
    for _ in drive(env, policy.act, obs, int(seconds / env.dt)):
        history = history[1:] + [np.concatenate([net.C, net.B])]
        robot = env.render()
        strip = activity_strip(np.array(history), robot.shape[0], robot.shape[1] // 2)
        frames.append(np.concatenate([robot, strip], axis=1))
    return frames
