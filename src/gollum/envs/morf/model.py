"""MJCF of the MORF hexapod on a chosen ground (terrain + slope).

Built in Python from :mod:`gollum.envs.morf.constants` (geometry and masses
decoded from the authors' CoppeliaSim scene) and
:mod:`gollum.envs.morf.servo` (XM430-W350). Choices and their sources:

- Bodies: trunk (with the six body-coxa servos, the COM changer and the
  0.687 kg payload rigidly attached; box-derived inertia, since the scene's
  stored trunk inertia is implausible), then coxa (TC joint), femur (CF),
  tibia + pipe + tip (FT) per leg, each with the scene's mass and COM.
- Collisions: only robot ↔ ground (trunk boxes, tibia capsules, tip
  spheres). Links of one leg never collide (as in the scene's masks); leg
  against leg is off here too, for speed — the joint limits (the CPG-RBF
  clamps) keep neighbouring legs apart.
- Servos: position actuators kp 20 N·m/rad, kv 0.2, force ±4.1 N·m; joint
  damping 0.851 (back-EMF), armature 0.01, frictionloss 0.02.
- Motor dysfunction: one disabled joint-equality per joint, switched on at
  run time to freeze that joint at its angle (over-torque protection lock).
- Deformable ground: three damper actuators per foot (a site at the tip's
  centre against a site at the ground's origin, along the ground's axes)
  carry the resistance of a foam or gravel layer to a foot inside it
  (:mod:`gollum.envs.arena.resistance`); their controls are 0 on every other
  ground, so they add no force there.
- Physics: dt 5 ms (10 sub-steps per 20 Hz control step), implicitfast,
  elliptic cones (each terrain may set its own: pyramidal on the gravel,
  :mod:`gollum.envs.arena.terrains`), impratio 10 (MuJoCo documentation, solver
  options); solver tolerance 1e-6
  (not 1e-8: ≈ 7 % faster, same gait speed to 0.1 cm/s).
- Ground: a static body, tilted at run time by the slope (+ the terrain's
  own incline) about y, holding a rigid plane, a soft plane and a height
  field (one active at a time); a grey outer plane 2 cm lower catches a
  robot that leaves the textured arena.
"""

from __future__ import annotations

import numpy as np

from gollum.envs.arena.terrains import ARENA_X, ARENA_Y, grid_shape
from gollum.envs.morf import constants as K
from gollum.envs.morf import servo

TIMESTEP = 0.005
DRAG_LIMIT = 1e5
"""Largest damping coefficient (N·s/m) a foot's damper takes."""
START_HEIGHT = 0.105
"""Trunk height above the ground at spawn (m); it settles to ≈ 0.09 m."""


def _v(*xs: float) -> str:
    return " ".join(f"{x:.6g}" for x in xs)


def _mirror(p: tuple[float, float, float], side: str) -> tuple[float, float, float]:
    return (p[0], p[1], p[2]) if side == "L" else (p[0], -p[1], p[2])


def _leg(leg: str) -> str:
    """The coxa–femur–tibia chain of one leg, positioned at its TC joint."""
    side, where = leg[0], leg[1]
    sy = 1.0 if side == "L" else -1.0
    tc = _mirror(K.TC_POS[where], side)
    cf, ft, tip = (_mirror(o, side) for o in (K.CF_OFFSET, K.FT_OFFSET, K.TIP_OFFSET))
    cap_end = np.array(tip) * 0.8
    return f"""
    <body name="{leg}_coxa" pos="{_v(*tc)}">
      <joint name="{leg}_TC" class="xm430" axis="0 0 {sy:g}"/>
      <inertial pos="{_v(0.0002, sy * 0.0374, -0.0068)}" mass="{K.COXA_MASS}"
                diaginertia="27.4e-6 26.3e-6 19.3e-6"/>
      <geom class="visual" type="box" size="0.017 0.014 0.023" pos="{_v(*cf)}" rgba=".15 .15 .15 1"/>
      <body name="{leg}_femur" pos="{_v(*cf)}">
        <joint name="{leg}_CF" class="xm430" axis="{sy:g} 0 0"/>
        <inertial pos="{_v(0.0001, sy * 0.0066, 0.0345)}" mass="{K.FEMUR_MASS}"
                  diaginertia="12.9e-6 18.2e-6 9.1e-6"/>
        <geom class="visual" type="capsule" size="0.008" fromto="0 0 0 {_v(*ft)}" rgba=".8 .8 .8 1"/>
        <body name="{leg}_tibia" pos="{_v(*ft)}">
          <joint name="{leg}_FT" class="xm430" axis="{-sy:g} 0 0"/>
          <inertial pos="{_v(-0.0019, sy * 0.0134, -0.0356)}" mass="{K.TIBIA_MASS:.4f}"
                    diaginertia="140e-6 131e-6 32e-6"/>
          <geom class="visual" type="box" size="0.017 0.014 0.023" rgba=".15 .15 .15 1"/>
          <geom class="robot" name="{leg}_shank" type="capsule" size="0.012"
                fromto="0 0 0 {_v(*cap_end)}" rgba=".9 .45 .1 1"/>
          <geom class="robot" name="{leg}_tip" type="sphere" size="{K.TIP_RADIUS:.5f}"
                pos="{_v(*tip)}" rgba=".1 .1 .1 1"/>
          <site name="{leg}_foot" pos="{_v(*tip)}"/>
        </body>
      </body>
    </body>"""


def _trunk_inertial() -> str:
    mass = K.TRUNK_MASS + K.COM_CHANGER_MASS + K.PAYLOAD_MASS + 6 * K.BC_SERVO_MASS
    size = np.array([0.30, 0.124, 0.07])
    ixx, iyy, izz = mass / 12 * (size[[1, 0, 0]] ** 2 + size[[2, 2, 1]] ** 2)
    return f'<inertial pos="0.008 0 0.004" mass="{mass:.4f}" diaginertia="{_v(ixx, iyy, izz)}"/>'


def _robot() -> str:
    legs = "".join(_leg(leg) for leg in K.LEGS)
    servos = "".join(
        f'<geom class="visual" type="box" size="0.017 0.023 0.014" pos="{_v(*_mirror(K.TC_POS[leg[1]], leg[0]))}"'
        ' rgba=".15 .15 .15 1"/>'
        for leg in K.LEGS
    )
    return f"""
  <body name="trunk" pos="0 0 {START_HEIGHT}">
    <freejoint name="root"/>
    {_trunk_inertial()}
    <geom class="robot" name="trunk_rear" type="box" size="0.14925 0.062 0.0345" pos="-0.049 0 -0.005"
          rgba=".85 .85 .85 1"/>
    <geom class="robot" name="trunk_front" type="box" size="0.05 0.062 0.03925" pos="0.148 0 0"
          rgba=".85 .85 .85 1"/>
    <geom class="visual" name="payload" type="box" size="0.05 0.045 0.02" pos="0 0 0.054"
          rgba=".2 .3 .6 1"/>
    {servos}
    <camera name="track" mode="trackcom" pos="0.25 -0.85 0.45" xyaxes="1 0.2 0 -0.1 0.45 1"/>
    <site name="imu" pos="-0.042 -0.001 0.0075"/>
    {legs}
  </body>"""


def _ground() -> tuple[str, str]:
    """(asset xml, ground body xml): every ground geom the terrains need.

    Which of them is active, its contact parameters, the tilt, the height
    field and the texture are set at run time by :mod:`gollum.envs.arena.ground`.
    """
    ny, nx = grid_shape()
    cx, hx = (ARENA_X[0] + ARENA_X[1]) / 2, (ARENA_X[1] - ARENA_X[0]) / 2
    cy, hy = (ARENA_Y[0] + ARENA_Y[1]) / 2, (ARENA_Y[1] - ARENA_Y[0]) / 2
    size, pos = _v(hx, hy, 0.05), _v(cx, cy, 0)
    assets = (
        f'<texture name="ground" type="2d" builtin="flat" width="{nx}" height="{ny}" rgb1=".5 .5 .5"/>'
        '<material name="ground" texture="ground" texrepeat="1 1"/>'
        f'<hfield name="relief" nrow="{ny}" ncol="{nx}" size="{_v(hx, hy, 0.01, 0.02)}"/>'
    )
    body = f"""
  <body name="ground_frame">
    <geom name="ground_plane" type="plane" size="{size}" pos="{pos}" material="ground" class="ground"/>
    <geom name="ground_soft" type="plane" size="{size}" pos="{pos}" material="ground" class="ground"/>
    <geom name="ground_hfield" type="hfield" hfield="relief" pos="{pos}" material="ground" class="ground"/>
    <geom name="outer" type="plane" size="0 0 0.05" pos="0 0 -0.02" class="ground" rgba=".45 .45 .45 1"/>
    <site name="ground_origin"/>
  </body>"""
    return assets, body


def build_xml() -> str:
    """The whole scene: MORF standing at the start of the arena.

    The scene is the same for every condition (checked in as
    ``assets/morf.xml``); conditions are applied to the compiled model.
    """
    assets, ground = _ground()
    lower, upper = K.joint_limits()
    actuators = "".join(
        f'<position name="{j}" joint="{j}" class="xm430" ctrlrange="{_v(lo, hi)}"/>'
        for j, lo, hi in zip(K.JOINTS, lower, upper, strict=True)
    )
    dampers = "".join(
        f'<damper name="{leg}_drag_{axis}" site="{leg}_foot" refsite="ground_origin" kv="1"'
        f' gear="{gear}" ctrlrange="0 {DRAG_LIMIT:g}"/>'
        for leg in K.LEGS
        for axis, gear in zip("xyz", ("1 0 0 0 0 0", "0 1 0 0 0 0", "0 0 1 0 0 0"), strict=True)
    )
    freezes = "".join(
        f'<joint name="freeze_{j}" joint1="{j}" polycoef="0 0 0 0 0" active="false" solref="0.01 1"/>'
        for j in K.JOINTS
    )
    return f"""<mujoco model="morf">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{TIMESTEP}" integrator="implicitfast" cone="elliptic" impratio="10"
          tolerance="1e-6"/>
  <visual><global offwidth="640" offheight="480"/><quality shadowsize="1024"/></visual>
  <default>
    <default class="xm430">
      <joint damping="{servo.BACK_EMF_DAMPING:.4f}" armature="{servo.ARMATURE}"
             frictionloss="{servo.FRICTIONLOSS}"/>
      <position kp="{servo.KP}" kv="{servo.KV}" forcerange="{-servo.STALL_TORQUE} {servo.STALL_TORQUE}"/>
    </default>
    <default class="robot"><geom contype="2" conaffinity="0" condim="3" friction="1 0.02 0.001"/></default>
    <default class="visual"><geom contype="0" conaffinity="0" group="1" mass="0"/></default>
    <default class="ground"><geom contype="1" conaffinity="2" condim="3" priority="2"/></default>
  </default>
  <asset>{assets}</asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 3" dir="0.3 0.3 -1" diffuse=".8 .8 .8"/>{ground}{_robot()}
  </worldbody>
  <actuator>{actuators}{dampers}</actuator>
  <equality>{freezes}</equality>
</mujoco>"""
