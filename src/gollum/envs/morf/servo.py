"""The Dynamixel XM430-W350 position servo and its electrical power.

Datasheet at 12 V: stall torque 4.1 N·m at 2.3 A, no-load speed 46 rpm
(4.817 rad/s). Derived: K_t = 4.1/2.3 = 1.78 N·m/A, R = 12/2.3 = 5.22 Ω,
K_e = 12/4.817 = 2.49 V·s/rad, back-EMF slope b = τ_stall/ω_nl = 0.851
N·m·s/rad. In MuJoCo: a position actuator whose force is clamped to the stall
torque plays (K_t/R)·V, and joint damping b plays −b·ω, which reproduces the
datasheet's torque–speed line (MuJoCo documentation: position actuators
with forcerange, joint damping).
The P gain 20 N·m/rad corresponds to the Dynamixel default K_P = 800
(paper: "default P-controller with K_p = 800").

The paper's own simulator drove the joints otherwise: at most 4.8 N·m and
1.8 rad/s (the authors' CoppeliaSim scene). :data:`SERVOS` holds both
profiles; ``MorfEnv(servo="paper-sim")`` (``gollum/MORF-papersim-v0``) runs
the second, with the same electrical power model (the same motors).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

SUPPLY_V = 12.0
STALL_TORQUE = 4.1
STALL_CURRENT = 2.3
NO_LOAD_SPEED = 4.817
K_T = STALL_TORQUE / STALL_CURRENT
RESISTANCE = SUPPLY_V / STALL_CURRENT
BACK_EMF_DAMPING = STALL_TORQUE / NO_LOAD_SPEED
KP = 20.0
KV = 0.2
ARMATURE = 0.01
FRICTIONLOSS = 0.02
STANDBY_CURRENT = 0.040
STANDBY_POWER = SUPPLY_V * STANDBY_CURRENT
"""What one XM430 draws at rest, 12 V × 40 mA = 0.48 W (ROBOTIS e-Manual,
XM430-W350: standby current 40 mA); the cost of transport's P_s is the
robot's servos' sum (:mod:`gollum.rewards`)."""


def electrical_power(actuator_force: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """Electrical power per servo (W), P = V·I (negative = regeneration).

    V = R·τ_a/K_t is the drive voltage behind the clamped command torque τ_a,
    I = (τ_a − b·ω)/K_t the motor current (the paper's k_i τ_u V_u form).
    """
    return _POWER_SCALE * actuator_force * (actuator_force - BACK_EMF_DAMPING * velocity)


_POWER_SCALE = RESISTANCE / K_T**2
"""V·I = (R τ_a / K_t)(τ_a − b ω)/K_t: one constant, fewer array operations."""


@dataclass(frozen=True)
class ServoProfile:
    """How MORF's 18 joint motors are simulated: a position actuator whose
    force is clamped to the stall torque, and joint damping, so the torque
    available falls linearly from the stall torque at rest to zero at the
    no-load speed (the torque–speed line).

    Attributes:
        name: its id (``MorfEnv(servo=...)``).
        stall_torque: the actuator's torque limit (N·m).
        no_load_speed: the joint speed (rad/s) at which the torque is spent.
        kp, kv: the position actuator's gains.
    """

    name: str
    stall_torque: float
    no_load_speed: float
    kp: float
    kv: float

    @property
    def damping(self) -> float:
        """The joints' damping (N·m·s/rad), stall torque ÷ no-load speed."""
        return self.stall_torque / self.no_load_speed

    def apply(self, model: Any, actuators: slice, dofs: np.ndarray) -> None:  # noqa: ANN401
        """Give the servos (``actuators``, their joints' ``dofs``) of
        ``model`` (a mujoco.MjModel) this profile's torque limit, gains and
        joint damping."""
        model.actuator_forcerange[actuators] = (-self.stall_torque, self.stall_torque)
        model.actuator_gainprm[actuators, 0] = self.kp
        model.actuator_biasprm[actuators, 1:3] = (-self.kp, -self.kv)
        model.dof_damping[dofs] = self.damping

    def power(self, actuator_force: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """The XM430's electrical power (W) delivering the joint torque
        ``actuator_force`` − damping · ``velocity``: its command torque is
        that plus its own back-EMF torque (0.851 N·m·s/rad)."""
        emf = BACK_EMF_DAMPING - self.damping
        force = actuator_force + emf * velocity if emf else actuator_force
        return electrical_power(force, velocity)


SERVOS: dict[str, ServoProfile] = {
    p.name: p
    for p in (
        ServoProfile("datasheet", STALL_TORQUE, NO_LOAD_SPEED, KP, KV),
        # The authors' CoppeliaSim scene: max torque 4.8 N·m, the velocity
        # limit overwritten to 1.8 rad/s, the built-in controller turning the
        # position error into a velocity command clamp(P e / dt, ±1.8), P 0.1,
        # dt 1/600 s: 59.9 /s (CoppeliaSim's CJoint::handleDynJointControl).
        # Here the cap ends the torque–speed line at 1.8 rad/s, and kp gives
        # the same speed per error at no load (kp e = damping · 59.9 e).
        ServoProfile("paper-sim", 4.8, 1.8, 59.9 * 4.8 / 1.8, 0.0),
    )
}
"""``datasheet``: the XM430-W350 as its datasheet gives it (the default, the
model as built); ``paper-sim``: the servos of the paper's simulator. A
velocity servo that keeps 4.8 N·m up to the cap, as CoppeliaSim's does,
chatters in MuJoCo at 5 ms steps (its clamped force is integrated
explicitly: measured ±4.8 N·m alternating every physics step on the tripod
gait); the torque–speed line is integrated implicitly (joint damping)."""
