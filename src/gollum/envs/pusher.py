"""``gollum/Pusher-v0``: Gymnasium's ``Pusher-v5`` arm through the generic
adapter (:class:`gollum.envs.body.Body`) with a task in place of walking.

The robot arm of the demonstration showcase (docs/demonstration.md): a
7-joint arm (shoulder pan, lift, upper-arm roll, elbow flex, forearm roll,
wrist flex, wrist roll) above a table with an object to push to a goal, in
zero gravity (the model's own setting). What it fixes rather than derives:
the resting posture and the PD law, command = clip(20 (q* − q) − 4 q̇, ±2)
on the ±2 N·m motors (their whole ``ctrlrange``), on every 10 ms physics
step of the arm's 0.05 s step. Its :class:`~gollum.envs.body.Task`:
progress (``velocity``) is the object's speed towards the goal, the task's
own measure; the observation is the fingertip's offset from the object (m).
No conditions.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from gollum.envs.body import Body, Settings, Task

POSTURE = (0.0, 0.0, 0.0, -1.0, 0.0, -0.5, 0.0)
"""Resting pose (rad): arm forward, elbow and wrist half bent, above the table."""


def object_to_goal(data: Any) -> float:  # noqa: ANN401 - MjData
    """The object's distance to the goal on the table (m)."""
    return float(np.linalg.norm(data.body("object").xpos[:2] - data.body("goal").xpos[:2]))


def tip_minus_object(data: Any) -> np.ndarray:  # noqa: ANN401 - MjData
    """The fingertip's offset from the object (m)."""
    return np.asarray(data.body("tips_arm").xpos - data.body("object").xpos, dtype=float)


PUSH = Task(
    "push the object to the goal",
    {"tip_minus_object": slice(0, 3)},
    tip_minus_object,
    object_to_goal,
    "r_shoulder_pan_link",
)
SETTINGS = Settings(posture=POSTURE, pd=(20.0, 4.0), task=PUSH)
"""The resting posture, the PD gains (N·m per rad and per rad/s) and the task."""


def PusherEnv(render_mode: str | None = None, **kwargs: Any) -> Body:  # noqa: ANN401, N802
    """The Pusher arm, joint targets in (rad, the arm's actuator order),
    GOLLUM's env contract out (docs/robots.md); ``kwargs`` go to
    ``Pusher-v5``. Any condition is a clear error."""
    sim: Any = gym.make("Pusher-v5", render_mode=render_mode, **kwargs).unwrapped
    return Body(sim, "gollum/Pusher-v0", SETTINGS)
