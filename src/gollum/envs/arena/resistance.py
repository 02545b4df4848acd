"""Resistance of a deformable ground layer to the feet inside it.

MuJoCo's contacts push along each contact's normal and within its friction
cone: a foot that sinks through a soft plane walks on whatever lies under it,
and nothing resists it moving sideways or upwards inside the foam or among
loose stones. Resistive force theory (Li, Zhang & Goldman, "A terradynamics
of legged locomotion on granular media", Science 339:1408, 2013) models an
intruder in a deformable medium by a resistive stress that grows linearly
with depth and hardly depends on speed: the force on a small foot at depth
d opposes its motion with magnitude ∝ d. Here, per foot,

    F = −k · d · v / max(|v|, V_REF)

with k the layer's resistance (N per metre of depth; calibrated per terrain
in :mod:`gollum.envs.arena.terrains`), d the depth of the foot's lowest point below
the top of the layer, v the tip's velocity. Below ``V_REF`` the force fades
linearly to zero (viscous: no chatter of a foot at rest).

Each foot has three MuJoCo ``damper`` actuators along the ground's axes
(force −kv · velocity · ctrl, MuJoCo documentation, "Actuator/damper"); the
layer sets their controls to k · d / max(|v|, V_REF) between ``mj_step1`` and
``mj_step2`` (the split step for controls that depend on the current state),
from the actuators' own length (the foot's height above the ground) and
velocity. MuJoCo then integrates the drag implicitly (``implicitfast``
includes actuator damping), so a stiff layer stops a foot instead of making
it chatter, and a resumed run repeats it bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

V_REF = 0.05
"""Tip speed (m/s) at which the resistance reaches its full, speed-independent
value (the feet swing at ≈ 0.3–0.6 m/s; a standing foot creeps far slower)."""


@dataclass(frozen=True)
class ResistiveLayer:
    """The feet's dampers and the layer they may sink into.

    Attributes:
        dampers: (feet, 3) actuator ids of each foot's dampers along the
            ground's x, y and z axes.
        top: height of the layer's top above the ground's origin plus the
            tip radius (m): a foot whose centre is lower is in the layer.
        resistance: k (N/m), the force per metre of depth at speeds ≥ V_REF.
    """

    dampers: np.ndarray
    top: float
    resistance: float

    def coefficients(self, d: mujoco.MjData) -> np.ndarray:
        """Each foot's damping coefficient (N·s/m) for the state now in ``d``."""
        depth = np.maximum(self.top - d.actuator_length[self.dampers[:, 2]], 0.0)
        v = d.actuator_velocity[self.dampers]
        speed = np.sqrt(np.einsum("ij,ij->i", v, v))
        return self.resistance * depth / np.maximum(speed, V_REF)

    def step(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        """One physics step with the layer acting on the feet."""
        mujoco.mj_step1(m, d)
        d.ctrl[self.dampers] = self.coefficients(d)[:, None]
        mujoco.mj_step2(m, d)
