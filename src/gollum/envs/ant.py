"""``gollum/Ant-v0``: Gymnasium's ``Ant-v5`` quadruped through the generic
adapter (:class:`gollum.envs.body.Body`) with MORF's protocol.

What it fixes rather than derives: the standing posture (hips straight,
ankles half way in their ±(30°–70°) range), the tanh slope 0.5, the PD law
command = clip(2 (q* − q) − 0.1 q̇, ±1) × the motors' gear 150, and MORF's
test area and fall rule (docs/environment.md: a 1.9 m × 0.9 m area, carried
back facing forward when it leaves it or turns more than 90°; fallen when
the torso tilts past ≈ 73°). The Ant has no conditions: only the level
floor, walking forward.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from gollum.envs.body import Body, Settings

POSTURE = {"hip": 0.0, "ankle": 0.87}
"""Standing posture (rad): hips straight, ankles half way, on each ankle's side."""
SETTINGS = Settings(gain=0.5, pd=(2.0, 0.1), upright=0.3, area=(-0.4, 1.5, 0.45))
"""The tanh slope, PD gains (command per rad, per rad/s), the least cosine
of the torso's tilt, and MORF's test area: behind, ahead, half width (m)."""


def AntEnv(  # noqa: N802 - a Gymnasium entry point, named as a class
    render_mode: str | None = None,
    width: int = 480,
    height: int = 480,
    **condition: Any,  # noqa: ANN401
) -> Body:
    """The Ant, joint targets in, GOLLUM's env contract out (docs/robots.md):
    hip and ankle targets in the Ant's actuator order; observation torso
    pitch and roll. Any condition is a clear error."""
    import gymnasium as gym

    if condition:
        raise ValueError("gollum/Ant-v0 has no conditions: only the level floor, forward")
    ant: Any = gym.make("Ant-v5", render_mode=render_mode, width=width, height=height).unwrapped
    m = ant.model
    joints = m.actuator_trnid[:, 0]
    posture = tuple(
        POSTURE[m.joint(int(j)).name.split("_")[0]] * float(np.sign(m.jnt_range[j, 1]))
        for j in joints
    )
    return Body(ant, "gollum/Ant-v0", replace(SETTINGS, posture=posture))
