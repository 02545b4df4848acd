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
"""

from __future__ import annotations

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


def electrical_power(actuator_force: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """Electrical power per servo (W), P = V·I (negative = regeneration).

    V = R·τ_a/K_t is the drive voltage behind the clamped command torque τ_a,
    I = (τ_a − b·ω)/K_t the motor current (the paper's k_i τ_u V_u form).
    """
    return _POWER_SCALE * actuator_force * (actuator_force - BACK_EMF_DAMPING * velocity)


_POWER_SCALE = RESISTANCE / K_T**2
"""V·I = (R τ_a / K_t)(τ_a − b ω)/K_t: one constant, fewer array operations."""
