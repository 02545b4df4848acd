"""``gollum demo-record``: sample a robot's joint states while something else
moves it (a scripted :class:`~gollum.demonstration.motions.Motion`, or the
joint angles of another demonstration replayed as targets)."""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.demonstration.demonstration import Demonstration
from gollum.demonstration.motions import Motion


def joint_position(info: dict[str, Any], n_joints: int) -> np.ndarray:
    """The measured joint angles of an env step (``info["joint_position"]``,
    part of the contract for robots that can be taught: docs/robots.md)."""
    if "joint_position" not in info:
        raise ValueError(
            "this robot's step info has no 'joint_position': it cannot be recorded or "
            "taught by demonstration (docs/robots.md)"
        )
    q = np.asarray(info["joint_position"], dtype=float)
    if q.shape != (n_joints,):
        raise ValueError(f"info['joint_position'] has shape {q.shape}, expected ({n_joints},)")
    return q


def record(env: Any, motion: Motion | Demonstration, seed: int = 0) -> Demonstration:  # noqa: ANN401
    """Drive ``env`` from its reset with ``motion``'s targets at the env's
    control rate and return the joint angles it reached after each step, with
    the motion's cue as context and its part names as segment labels (a
    replayed demonstration keeps its own context and labels)."""
    spec = env.output_spec
    env.reset(seed=seed)
    if isinstance(motion, Demonstration):
        source = motion.at_rate(1.0 / env.dt)
        if source.joint_names != spec.names:
            raise ValueError(
                f"the demonstration's joints {source.joint_names[:3]}… are not this robot's "
                f"{spec.names[:3]}…"
            )
        targets, context = source.q, source.context
        names, labels = source.context_names, source.segment
    else:
        steps = round(motion.seconds / env.dt)
        t = np.arange(steps) * env.dt
        targets = np.array([motion.targets(x, spec) for x in t])
        context = np.array([motion.cue(x) for x in t])
        names = motion.cues
        labels = tuple(motion.parts[motion.part_at(x)][0].name for x in t)
    q = np.array([joint_position(env.step(a)[4], spec.n_joints) for a in targets])
    time = (np.arange(len(q)) + 1) * env.dt
    return Demonstration(time, q, spec.names, context, names, labels, _env_id(env))


def _env_id(env: Any) -> str:  # noqa: ANN401
    spec = getattr(env, "spec", None)
    return spec.id if spec is not None else ""
