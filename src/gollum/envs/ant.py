"""``gollum/Ant-v0``: Gymnasium's ``Ant-v5`` quadruped through a thin adapter.

GOLLUM drives joint targets at 20 Hz; the Ant has torque motors. The adapter
tracks each target with a PD controller on every 10 ms physics step
(τ = clip(kp (q* − q) − kd q̇, ±1) × the motor's gear 150), the Ant's own
0.05 s control step (frame skip 5) being 20 Hz already. Progress is the
torso's displacement along its heading in the ground plane per second; the
test area, the carry-back and the fall rules are MORF's (docs/environment.md:
a 1.9 m × 0.9 m area, carried back facing forward when it leaves it or turns
more than 90°, set upright when it falls). The Ant has no conditions: only
the level floor, walking forward.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from gollum.envs.conditions import Condition
from gollum.envs.physics import joint_state, pd_track, physics_state, restore_physics
from gollum.network.output import OutputSpec
from gollum.rewards import reward_terms

KP, KD = 2.0, 0.1
"""PD gains in motor-command units per rad and per rad/s (command ±1 = ±150 N·m)."""
POSTURE = {"hip": 0.0, "ankle": 0.87}
"""Standing posture (rad): hips straight, ankles half way in their ±(30°–70°) range."""
AREA = (-0.4, 1.5, 0.45)
"""Behind the start, ahead of it, half the width (m), as MORF's test area."""
FALL_COS = 0.3


class AntEnv(gym.Env):
    """The Ant, joint targets in, GOLLUM's env contract out (docs/robots.md).

    Action ``Box(8)``: hip and ankle targets (rad) in the Ant's actuator
    order, within the joint ranges. Observation ``Box(2)``: torso pitch and
    roll (rad). Info: ``velocity`` (progress, m/s), ``power`` (mechanical
    power |τ q̇| per motor, W, mean over the step), ``fell``,
    ``carried_back``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        **condition: Any,  # noqa: ANN401
    ) -> None:
        self._condition = Condition(**{k: v for k, v in condition.items() if k != "commands"})
        self._check(self._condition, bool(condition.get("commands")))
        ant: Any = gym.make("Ant-v5", render_mode=render_mode, width=width, height=height).unwrapped
        self.ant = ant
        m = self.model = ant.model
        self.data = ant.data
        joints = [int(j) for j in m.actuator_trnid[:, 0]]
        names = tuple(m.joint(j).name for j in joints)
        self._qadr = np.array([m.jnt_qposadr[j] for j in joints])
        self._joints = (self._qadr, np.array([m.jnt_dofadr[j] for j in joints]))
        low, high = m.jnt_range[joints].T
        posture = np.array(
            [POSTURE[n.split("_")[0]] * np.sign(high[i]) for i, n in enumerate(names)]
        )
        self.output_spec = OutputSpec(names, np.full(8, 0.5), posture, low, high)
        self.mass = float(m.body_subtreemass[1])
        """The body's mass (kg, from the model), for the cost of transport."""
        self.action_space = spaces.Box(low.astype(np.float32), high.astype(np.float32))
        self.observation_space = spaces.Box(-np.pi, np.pi, (2,), dtype=np.float64)
        self.observation_structure = {"pitch": 0, "roll": 1}
        self.dt = float(ant.dt)
        self._skip = int(ant.frame_skip)
        self.render_mode = render_mode

    # ------------------------------------------------------------ conditions
    @staticmethod
    def _check(condition: Condition, commands: bool) -> None:
        if condition != Condition() or commands:
            raise ValueError("gollum/Ant-v0 has no conditions: only the level floor, forward")

    @property
    def condition(self) -> Condition:
        """Always the level floor."""
        return self._condition

    def set_condition(self, condition: Condition) -> None:
        """Only the level floor (a clear error otherwise)."""
        self._check(condition, False)

    # ------------------------------------------------------------ state
    def get_state(self) -> dict[str, Any]:
        """Physics and pose, to continue bit for bit."""
        return {"physics": physics_state(self.model, self.data), "pose": np.array(self._pose)}

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Inverse of :meth:`get_state`."""
        restore_physics(self.model, self.data, state["physics"])
        self._pose = tuple(float(v) for v in state["pose"])

    # ------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Stand at the start, joints at the posture."""
        super().reset(seed=seed)
        self.ant.reset(seed=seed)
        self.data.qpos[self._qadr] = self.output_spec.offsets
        self._place(0.0, 0.0, 0.0)
        return self._observe(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """PD-track the targets for one 20 Hz step; progress, power, events."""
        target = np.asarray(action, dtype=float)
        if target.shape != (8,) or not np.isfinite(target).all():
            raise ValueError(f"action must be 8 finite joint targets, got shape {target.shape}")
        spec = self.output_spec
        target = np.clip(target, spec.lower, spec.upper)
        x0, y0, psi0 = self._pose
        power = pd_track(self.model, self.data, target, self._joints, (KP, KD), self._skip)
        self._pose = x1, y1, psi1 = self._ground_pose()
        forward = ((x1 - x0) * np.cos(psi0) + (y1 - y0) * np.sin(psi0)) / self.dt
        fell, outside = self._events(x1, y1, psi1)
        info = {
            "velocity": float(forward),
            "power": power,
            "fell": fell,
            "carried_back": outside,
            "reward_terms": reward_terms(self.mass, float(forward), power),
        }
        return self._observe(), float(forward), False, False, info

    def joint_state(self) -> np.ndarray:
        """Joint angles and velocities (× 0.1), for the DNN baselines."""
        return joint_state(self.data, self._joints)

    def render(self) -> Any:  # noqa: ANN401
        """The Ant's own renderer."""
        return self.ant.render()

    def close(self) -> None:
        self.ant.close()

    # ------------------------------------------------------------ helpers
    def _ground_pose(self) -> tuple[float, float, float]:
        x, y = self.data.qpos[0:2]
        w, qx, qy, qz = self.data.qpos[3:7]
        psi = np.arctan2(2 * (w * qz + qx * qy), 1 - 2 * (qy**2 + qz**2))
        return float(x), float(y), float(psi)

    def _place(self, x: float, y: float, psi: float) -> None:
        self.data.qpos[0:3] = (x, y, 0.75)
        self.data.qpos[3:7] = (np.cos(psi / 2), 0.0, 0.0, np.sin(psi / 2))
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        self._pose = self._ground_pose()

    def _events(self, x: float, y: float, psi: float) -> tuple[bool, bool]:
        up = self.data.xmat[1, [2, 5, 8]]  # the torso's z axis in the world
        fell = bool(up[2] < FALL_COS)
        if fell:
            self._place(x, y, psi)
        behind, ahead, half = AREA
        outside = not (behind <= x <= ahead and abs(y) <= half) or abs(psi) > np.pi / 2
        if outside:
            self._place(0.0, 0.0, 0.0)
        return fell, outside

    def _observe(self) -> np.ndarray:
        r = self.data.xmat[1].reshape(3, 3)
        pitch = np.arcsin(np.clip(-r[2, 0], -1.0, 1.0))
        roll = np.arctan2(r[2, 1], r[2, 2])
        return np.array([pitch, roll])
