"""``gollum/Pusher-v0``: Gymnasium's ``Pusher-v5`` arm through a thin adapter.

The robot arm of the demonstration showcase (docs/demonstration.md): a
7-joint arm (shoulder pan, lift, upper-arm roll, elbow flex, forearm roll,
wrist flex, wrist roll) above a table with an object to push to a goal, in
zero gravity (the model's own setting). GOLLUM's 20 Hz joint targets (the
arm's own 0.05 s step, frame skip 5) are tracked by a PD controller on every
10 ms physics step: command = clip(20 (q* − q) − 4 q̇, ±2) on the ±2 N·m
motors (their whole range). Progress (``velocity``) is the object's speed towards the goal, the
task's own measure; the observation is the fingertip's offset from the
object (m). No conditions.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gollum.envs.physics import joint_state, pd_track, physics_state, restore_physics
from gollum.network.output import OutputSpec
from gollum.rewards import reward_terms

KP, KD, LIMIT = 20.0, 4.0, 2.0
"""PD gains (N·m per rad and per rad/s) and the motors' torque range (N·m)."""
N_JOINTS = 7
POSTURE = np.array([0.0, 0.0, 0.0, -1.0, 0.0, -0.5, 0.0])
"""Resting pose (rad): arm forward, elbow and wrist half bent, above the table."""


class PusherEnv(gym.Env):
    """The Pusher arm, joint targets in, GOLLUM's env contract out.

    Action ``Box(7)``: joint targets (rad) in the arm's actuator order within
    the joint ranges. Observation ``Box(3)``: fingertip − object (m). Info:
    ``velocity`` (object speed towards the goal, m/s), ``power`` (mechanical
    |τ q̇| per motor, W), ``joint_position`` (rad, action order).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:  # noqa: ANN401
        sim: Any = gym.make("Pusher-v5", render_mode=render_mode, **kwargs).unwrapped
        self.sim, self.model, self.data = sim, sim.model, sim.data
        m = self.model
        joints = [int(j) for j in m.actuator_trnid[:, 0]]
        names = tuple(m.joint(j).name for j in joints)
        qadr = np.array([m.jnt_qposadr[j] for j in joints])
        self._joints = (qadr, np.array([m.jnt_dofadr[j] for j in joints]))
        low, high = m.jnt_range[joints].T
        self.output_spec = OutputSpec(names, np.ones(N_JOINTS), POSTURE, low, high)
        self.mass = float(m.body_subtreemass[m.body("r_shoulder_pan_link").id])
        """The body's mass (kg, from the model), for the cost of transport."""
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, (3,), dtype=np.float64)
        self.observation_structure = {"tip_minus_object": slice(0, 3)}
        self.dt, self._skip = float(sim.dt), int(sim.frame_skip)
        self.render_mode = render_mode

    def get_state(self) -> dict[str, Any]:
        """Physics, to continue bit for bit."""
        return {"physics": physics_state(self.model, self.data)}

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Inverse of :meth:`get_state`."""
        restore_physics(self.model, self.data, state["physics"])

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """The Pusher's own reset (object and goal placed by ``seed``), the
        arm at rest in :data:`POSTURE`."""
        super().reset(seed=seed)
        self.sim.reset(seed=seed)
        qadr, dadr = self._joints
        self.data.qpos[qadr] = POSTURE
        self.data.qvel[dadr] = 0.0
        self.sim.set_state(self.data.qpos.copy(), self.data.qvel.copy())
        return self._observe(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """PD-track the targets for one 20 Hz step."""
        target = np.asarray(action, dtype=float)
        if target.shape != (N_JOINTS,) or not np.isfinite(target).all():
            raise ValueError(
                f"action must be {N_JOINTS} finite joint targets, got shape {target.shape}"
            )
        spec = self.output_spec
        before = self._object_to_goal()
        power = pd_track(
            self.model,
            self.data,
            np.clip(target, spec.lower, spec.upper),
            self._joints,
            (KP, KD),
            self._skip,
            (-LIMIT, LIMIT),
        )
        progress = (before - self._object_to_goal()) / self.dt
        info = {
            "velocity": float(progress),
            "power": power,
            "joint_position": self.data.qpos[self._joints[0]].copy(),
            "reward_terms": reward_terms(self.mass, float(progress), power),
        }
        return self._observe(), float(progress), False, False, info

    def joint_state(self) -> np.ndarray:
        """Joint angles and velocities (× 0.1), for the DNN baselines."""
        return joint_state(self.data, self._joints)

    def render(self) -> Any:  # noqa: ANN401
        """The Pusher's own renderer."""
        return self.sim.render()

    def close(self) -> None:
        self.sim.close()

    def _object_to_goal(self) -> float:
        d = self.data
        return float(np.linalg.norm(d.body("object").xpos[:2] - d.body("goal").xpos[:2]))

    def _observe(self) -> np.ndarray:
        d = self.data
        return np.asarray(d.body("tips_arm").xpos - d.body("object").xpos, dtype=float)
