"""MORF hexapod constants: names, order, geometry, masses, joint conventions.

Sources: the authors' CoppeliaSim scene ``MORF_base_behavior.ttt`` of Thor's
CPG-RBFN framework (decoded) and the paper's §Experimental Robotics Platform.

Frames: the body frame has x forward, y left, z up (the scene's body frame).
Joint angles are 0 in the scene's saved pose (TC = 0, CF = 2.0595 rad,
FT = 0 in CoppeliaSim values), which is also the frame of the GOLLUM authors'
standing offsets (TC 0, CF −0.4, FT −0.4 rad: femur ≈ 50° up, foot ≈ 0.21 m
out, body ≈ 0.09 m high, as the real robot stands).
Signs: +TC swings the leg backward on both sides, +CF raises the femur,
+FT swings the tibia inward, under the body.
"""

from __future__ import annotations

import numpy as np

LEGS = ("LF", "LM", "LH", "RF", "RM", "RH")
"""Leg order everywhere (the scene's legs 0–5)."""
JOINT_TYPES = ("TC", "CF", "FT")
"""Joints per leg: body-coxa, coxa-femur, femur-tibia (paper's 1, 2, 3)."""
JOINTS = tuple(f"{leg}_{j}" for leg in LEGS for j in JOINT_TYPES)
"""The 18 joints in action order: LF_TC, LF_CF, LF_FT, LM_TC, …"""
PAPER_NAMES = {f"{leg}{i + 1}": f"{leg}_{j}" for leg in LEGS for i, j in enumerate(JOINT_TYPES)}
"""The paper's motor names ("RF2" = the right-front CF joint) → joint names."""
TRIPODS = (("LF", "LH", "RM"), ("LM", "RF", "RH"))
SIDES = (("LF", "LM", "LH"), ("RF", "RM", "RH"))

# Joint positions in the body frame (m), left legs; right legs mirror y.
TC_POS = {
    "F": (0.1590, 0.0979, -0.0095),
    "M": (0.0150, 0.0979, -0.0095),
    "H": (-0.1290, 0.0979, -0.0095),
}
CF_OFFSET = (0.0, 0.0398, -0.0170)  # TC → CF: 0.0433 m (outward, down)
FT_OFFSET = (0.0020, 0.0204, 0.0670)  # CF → FT in the saved pose: 0.0701 m
TIP_OFFSET = (-0.0019, 0.0305, -0.1113)  # FT → tip centre, saved pose: 0.1154 m
TIP_RADIUS = 0.0187 / 2

# Masses (kg), scene values; the payload brings the scene's 4.013 kg to 4.7 kg.
TRUNK_MASS = 1.3147
COM_CHANGER_MASS = 0.75
BC_SERVO_MASS = 0.082  # rigid with the trunk (before the TC joint)
COXA_MASS = 0.093
FEMUR_MASS = 0.018
TIBIA_MASS = 0.121 + 0.008 + 0.0027  # tibia + pipe + tip
PAYLOAD_MASS = 0.687
"""Tracking camera (T265), onboard computer (NUC) and battery: the paper's
≈ 4.7 kg total less the 4.013 kg of the simulation scene."""
PAPER_MASS = 4.7
"""The robot's mass (kg) in the paper's cost of transport ("≈ 4.7 kg";
the sum of this module's masses is 4.6999 kg)."""
TOTAL_MASS = (
    TRUNK_MASS
    + COM_CHANGER_MASS
    + PAYLOAD_MASS
    + 6 * (BC_SERVO_MASS + COXA_MASS + FEMUR_MASS + TIBIA_MASS)
)

# Joint limits (rad) in this module's convention: the CPG-RBF clamps of
# morf_controller_script.lua (deg): TC front [−110, 22] backward-positive,
# middle [−22, 22], hind [−22, 110]; CF [−60, 130] and FT [−175, 0] in
# CoppeliaSim values, i.e. CF shifted by the saved pose's 2.0595 rad.
_CF_REF = 2.0595
_TC_LIMITS = {"F": (-110.0, 22.0), "M": (-22.0, 22.0), "H": (-22.0, 110.0)}
_CF_LIMITS = (np.deg2rad(-60.0) - _CF_REF, np.deg2rad(130.0) - _CF_REF)
_FT_LIMITS = (np.deg2rad(-175.0), 0.0)

STANDING = {"TC": 0.0, "CF": -0.4, "FT": -0.4}
"""Standing offsets q₀ (rad), authors' GOLLUM code."""
GAINS = {"TC": 1.5, "CF": 1.0, "FT": 1.0}
"""Motor-layer gains g (authors' GOLLUM code)."""


def joint_limits() -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of the 18 joints in action order (rad)."""
    lo, hi = [], []
    for leg in LEGS:
        tc = np.deg2rad(_TC_LIMITS[leg[1]])
        for a, b in (tc, _CF_LIMITS, _FT_LIMITS):
            lo.append(a)
            hi.append(b)
    return np.array(lo), np.array(hi)


def standing_pose() -> np.ndarray:
    """q₀ of the 18 joints in action order."""
    return np.array([STANDING[j] for _ in LEGS for j in JOINT_TYPES])


def output_spec(joints: tuple[str, ...] = JOINTS):  # noqa: ANN201 - no network import at load
    """The GOLLUM motor-layer spec of MORF's ``joints`` (default: all 18;
    :class:`gollum.network.OutputSpec`)."""
    from gollum.network.output import OutputSpec

    lower, upper = joint_limits()
    gains = np.array([GAINS[j] for _ in LEGS for j in JOINT_TYPES])
    keep = [JOINTS.index(j) for j in joints]
    return OutputSpec(
        names=tuple(joints),
        gains=gains[keep],
        offsets=standing_pose()[keep],
        lower=lower[keep],
        upper=upper[keep],
    )
