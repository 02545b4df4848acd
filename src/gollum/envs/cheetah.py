"""``gollum/HalfCheetah-v0``: Gymnasium's ``HalfCheetah-v5`` through a thin adapter.

A second Gymnasium robot, chosen because its gait is rhythmic (a bound: the
two legs swing in a periodic cycle, as GOLLUM's ring runs) and planar (no
heading to lose, so no carry-back is needed). GOLLUM's 20 Hz joint targets
(the cheetah's own 0.05 s step) are tracked by a PD controller on every
10 ms physics step (command = clip(3 (q* − q) − 0.1 q̇, ±1) × the motors'
gears); progress is the torso's forward speed; a cheetah that flips past
1.2 rad is set back upright where it lies (``fell``). No conditions.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from gollum.envs.physics import joint_state, pd_track, physics_state, restore_physics
from gollum.network.output import OutputSpec
from gollum.rewards import reward_terms

KP, KD = 3.0, 0.1
JOINTS = np.arange(3, 9)
"""qpos and dof addresses of the six leg joints (after rootx, rootz, rooty)."""
FLIP = 1.2
"""Torso pitch (rad) past which the cheetah counts as fallen."""


class HalfCheetahEnv(gym.Env):
    """The HalfCheetah, joint targets in, GOLLUM's env contract out.

    Action ``Box(6)``: back and front thigh, shin, foot targets (rad) within
    the joint ranges; observation ``Box(1)``: torso pitch (rad); info
    ``velocity`` (m/s), ``power`` (mechanical |τ q̇| per motor, W), ``fell``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, render_mode: str | None = None, width: int = 480, height: int = 480) -> None:
        sim: Any = gym.make(
            "HalfCheetah-v5", render_mode=render_mode, width=width, height=height
        ).unwrapped
        self.sim, self.model, self.data = sim, sim.model, sim.data
        low, high = self.model.jnt_range[3:9].T
        names = tuple(self.model.joint(j).name for j in range(3, 9))
        self.output_spec = OutputSpec(names, np.ones(6), np.zeros(6), low, high)
        self.mass = float(self.model.body_subtreemass[1])
        """The body's mass (kg, from the model), for the cost of transport."""
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        self.observation_space = spaces.Box(-np.pi, np.pi, (1,), dtype=np.float64)
        self.observation_structure = {"pitch": 0}
        self.dt, self._skip = float(sim.dt), int(sim.frame_skip)
        self.render_mode = render_mode

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """The cheetah's own reset (standing, small noise)."""
        super().reset(seed=seed)
        self.sim.reset(seed=seed)
        return self._observe(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """PD-track the targets for one 20 Hz step."""
        target = np.asarray(action, dtype=float)
        if target.shape != (6,) or not np.isfinite(target).all():
            raise ValueError(f"action must be 6 finite joint targets, got shape {target.shape}")
        d, x0 = self.data, float(self.data.qpos[0])
        target = np.clip(target, self.output_spec.lower, self.output_spec.upper)
        power = pd_track(self.model, d, target, (JOINTS, JOINTS), (KP, KD), self._skip)
        forward = (float(d.qpos[0]) - x0) / self.dt
        fell = bool(abs(d.qpos[2]) > FLIP)
        if fell:
            d.qpos[1:3], d.qvel[:] = 0.0, 0.0
            mujoco.mj_forward(self.model, d)
        info = {
            "velocity": forward,
            "power": power,
            "fell": fell,
            "reward_terms": reward_terms(self.mass, forward, power),
        }
        return self._observe(), forward, False, False, info

    def get_state(self) -> dict[str, Any]:
        """The physics state with the solver's warm start, to continue bit for bit."""
        return {"physics": physics_state(self.model, self.data)}

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Inverse of :meth:`get_state`."""
        restore_physics(self.model, self.data, state["physics"])

    def joint_state(self) -> np.ndarray:
        """Joint angles and velocities (× 0.1), for the DNN baselines."""
        return joint_state(self.data, (JOINTS, JOINTS))

    def render(self) -> Any:  # noqa: ANN401
        """The cheetah's own renderer."""
        return self.sim.render()

    def close(self) -> None:
        self.sim.close()

    def _observe(self) -> np.ndarray:
        return self.data.qpos[2:3].copy()
