"""``gollum/HalfCheetah-v0``: Gymnasium's ``HalfCheetah-v5`` through the
generic adapter (:class:`gollum.envs.body.Body`) with its documented PD law.

A second Gymnasium robot, chosen because its gait is rhythmic (a bound: the
two legs swing in a periodic cycle, as GOLLUM's ring runs) and planar (no
heading to lose). What it fixes rather than derives: the PD law command =
clip(3 (q* − q) − 0.1 q̇, ±1) × the motors' gears, and a fall at a flip
past 1.2 rad. No conditions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.envs.body import Body, Settings

SETTINGS = Settings(pd=(3.0, 0.1), upright=float(np.cos(1.2)))
"""PD gains (command per rad, per rad/s) and the least cosine of the torso's pitch."""


def HalfCheetahEnv(  # noqa: N802 - a Gymnasium entry point, named as a class
    render_mode: str | None = None,
    width: int = 480,
    height: int = 480,
    **condition: Any,  # noqa: ANN401
) -> Body:
    """The HalfCheetah, joint targets in, GOLLUM's env contract out: back and
    front thigh, shin and foot targets; observation torso pitch. Any
    condition is a clear error."""
    import gymnasium as gym

    if condition:
        raise ValueError("gollum/HalfCheetah-v0 has no conditions: only the level floor, forward")
    sim: Any = gym.make("HalfCheetah-v5", render_mode=render_mode, width=width, height=height)
    return Body(sim.unwrapped, "gollum/HalfCheetah-v0", SETTINGS)
