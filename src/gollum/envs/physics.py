"""MuJoCo pieces the robot envs share: an exact state, PD tracking of targets,
the joint state a DNN baseline reads."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

STATE = mujoco.mjtState.mjSTATE_INTEGRATION | mujoco.mjtState.mjSTATE_WARMSTART
"""What a checkpoint keeps: the integration state and the solver's warm start."""


def physics_state(model: Any, data: Any) -> np.ndarray:  # noqa: ANN401 - MjModel, MjData
    """The state from which the simulation continues bit for bit."""
    physics = np.empty(mujoco.mj_stateSize(model, STATE))
    mujoco.mj_getState(model, data, physics, STATE)
    return physics


def restore_physics(model: Any, data: Any, physics: np.ndarray) -> None:  # noqa: ANN401
    """Inverse of :func:`physics_state` (set, recompute the derived
    quantities, set again: the forward pass rewrites the warm start)."""
    mujoco.mj_setState(model, data, np.asarray(physics), STATE)
    mujoco.mj_forward(model, data)
    mujoco.mj_setState(model, data, np.asarray(physics), STATE)


def pd_track(
    model: Any,  # noqa: ANN401 - MjModel
    data: Any,  # noqa: ANN401 - MjData
    target: np.ndarray,
    joints: tuple[np.ndarray, np.ndarray],
    gains: tuple[Any, Any],
    substeps: int,
    limits: tuple[Any, Any] = (-1.0, 1.0),
    actuators: Any = slice(None),  # noqa: ANN401 - indices or a slice
) -> np.ndarray:
    """Track joint ``target`` s with torque motors for ``substeps`` physics
    steps: command = clip(kp (q* − q) − kd q̇, limits) on every step (motors
    ``actuators``, default all, in the order of ``joints``' qpos and dof
    addresses; gains and limits a number or one per motor). Returns the
    mean mechanical power |τ q̇| per motor (W)."""
    qadr, dadr = joints
    (kp, kd), (low, high) = gains, limits
    power = np.zeros(len(target))
    for _ in range(substeps):
        data.ctrl[actuators] = np.clip(
            kp * (target - data.qpos[qadr]) - kd * data.qvel[dadr], low, high
        )
        mujoco.mj_step(model, data)
        power += np.abs(data.actuator_force[actuators] * data.qvel[dadr])
    return power / substeps


VELOCITY_SCALE, VELOCITY_BOUND = 0.1, 10.0
"""Joint velocities are read × 0.1 and clipped to ±10 (every robot's joint
state, MORF's observation bound)."""


def joint_state(data: Any, joints: tuple[np.ndarray, np.ndarray]) -> np.ndarray:  # noqa: ANN401
    """Angles (clipped to ±π) and scaled velocities of ``joints`` (qpos and
    dof addresses): the proprioception of the DNN baselines."""
    qadr, dadr = joints
    q = np.clip(data.qpos[qadr], -np.pi, np.pi)
    dq = np.clip(VELOCITY_SCALE * data.qvel[dadr], -VELOCITY_BOUND, VELOCITY_BOUND)
    return np.concatenate([q, dq])
