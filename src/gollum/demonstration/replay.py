"""Replaying a fitted network on the robot: the joint angles it reaches
(the replay of :func:`gollum.demonstration.fit.imitate`) and a film of it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from gollum.demonstration.fit import Replay, start
from gollum.demonstration.record import joint_position
from gollum.network import GollumNetwork


def _drive(env: Any, net: GollumNetwork, context: np.ndarray, lead: int, seed: int, frame=None):  # noqa: ANN001, ANN202, ANN401
    env.reset(seed=seed)
    start(net, context, lead)
    q, selected = [], []
    for c in context:
        info = env.step(net.step(c))[4]
        q.append(joint_position(info, net.output.n_joints))
        selected.append(net.selected)
        if frame is not None:
            frame(env.render().copy())
    return np.array(q), np.array(selected)


def on_robot(env: Any, seed: int = 0) -> Replay:  # noqa: ANN401
    """A replay on ``env`` from its reset with ``seed`` (the recording's start)."""

    def replay(net: GollumNetwork, context: np.ndarray, lead: int) -> tuple[np.ndarray, np.ndarray]:
        return _drive(env, net, context, lead, seed)

    return replay


def film(
    env: Any, net: GollumNetwork, context: np.ndarray, lead: int, path: Path, seed: int = 0
) -> Path:  # noqa: ANN401
    """Film the replay (``env`` made with ``render_mode="rgb_array"``)."""
    from gollum.viz.video import write_video

    frames: list[Any] = []
    _drive(env, net, context, lead, seed, frames.append)
    return write_video(frames, path, env.dt)
