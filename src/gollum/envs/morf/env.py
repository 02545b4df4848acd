"""``gollum/MORF-v0``: the MORF hexapod in MuJoCo with the paper's conditions."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.envs.mujoco import MujocoEnv
from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

from gollum.envs.arena.ground import Ground, apply_ground
from gollum.envs.arena.resistance import ResistiveLayer
from gollum.envs.arena.terrains import get_terrain
from gollum.envs.conditions import COMMANDS, Condition
from gollum.envs.morf import area, commands, legs
from gollum.envs.morf import constants as K
from gollum.envs.morf.commands import resolve
from gollum.envs.morf.gaits import Tripod
from gollum.envs.morf.model import START_HEIGHT
from gollum.envs.morf.servo import NO_LOAD_SPEED, SERVOS, STANDBY_POWER, ServoProfile
from gollum.envs.physics import VELOCITY_BOUND, joint_state, physics_state, restore_physics
from gollum.rewards import reward_terms

MODEL_PATH = Path(__file__).parent / "assets" / "morf.xml"
CONTROL_HZ = 20
FRAME_SKIP = 10  # 10 × 5 ms physics steps per 50 ms control step
OBSERVATION_NAMES = ("pitch", *(f"{j}_dysfunction" for j in K.JOINTS), "hue_mean", "hue_std")
COMMAND_NAMES = tuple(f"command_{c}" for c in COMMANDS)
STANDBY_W = STANDBY_POWER * len(K.JOINTS)
"""What MORF's 18 servos draw at rest (8.64 W), the P_s of its inverse cost
of transport (:mod:`gollum.rewards`)."""
GAIT_SWING = 0.5
"""A joint's swing in a gait (±rad) for the fastest cycle's bound."""
SHORTEST_CYCLE = CONTROL_HZ * 2 * math.pi * GAIT_SWING / NO_LOAD_SPEED
"""The fewest control steps a gait cycle may take on MORF (13.0): a joint
swinging ±0.5 rad in a cycle of f Hz peaks at 2π · 0.5 · f rad/s, at most
the XM430-W350's no-load speed 4.817 rad/s (ROBOTIS e-Manual), so f ≤
1.53 Hz. The bound of each skill's learned τ (the env contract's
``shortest_cycle``): τ ≈ 0.58, above ``LearnerConfig.tau.max`` 0.5, which
therefore binds. The XM430's figure on every servo profile: ``paper-sim``
models the paper's simulator of the same robot."""


stance_targets = K.output_spec().stance_targets
"""Joint targets q = clip(q₀ + a, limits) of a normalised action a ∈ [−1, 1]^18."""


class MorfEnv(MujocoEnv):
    """The MORF hexapod learning to walk (paper §Experimental Robotics Platform).

    ## Action space
    ``Box(18)``: target angles (rad) of the joints in
    :data:`gollum.envs.morf.constants.JOINTS` order (LF, LM, LH, RF, RM, RH ×
    TC, CF, FT), bounded by the joint limits (the CPG-RBF clamps). Each is
    tracked by an XM430-W350 position servo (kp 20 N·m/rad, ±4.1 N·m,
    back-EMF damping 0.851 N·m·s/rad). Angles are 0 in the scene's saved
    pose; +TC swings a leg backward, +CF raises the femur, +FT swings the
    tibia inward. The standing posture is TC 0, CF −0.4, FT −0.4.

    With ``normalized_actions=True`` the action space is ``Box(-1, 1, (18,))``
    instead: an action a is an offset from the standing posture,
    q = clip(q₀ + a, limits) (:func:`stance_targets`), the range GOLLUM's own
    motor layer M ∈ (−1, 1) uses.

    ## Observation space
    ``Box(21)``, the paper's feedback, named by :attr:`observation_structure`:

    | index | name | unit |
    |---|---|---|
    | 0 | pitch: body pitch, nose up positive (tracking camera) | rad |
    | 1–18 | ``<joint>_dysfunction``: 1 if that motor is frozen, else 0 | — |
    | 19 | hue_mean: mean hue of the ground under the body (ground camera) | 0–1 |
    | 20 | hue_std: standard deviation of that hue | 0–1 |

    With ``commands=True`` the commanded direction follows as four one-hot
    inputs ``command_forward``, ``command_backward``, ``command_left``,
    ``command_right`` (so the I' layer can tell the commands apart).

    With ``joint_states=True`` the joint angles (18, rad, within ±π) and
    velocities (18, rad/s × 0.1, within ±10) follow, ``Box(57)``: a
    feed-forward policy needs them to make a rhythm; GOLLUM's rings make
    their own.

    ## Reward
    ``reward = progress`` along the commanded direction (m/s). Forward: the
    body's displacement during the step projected on its heading at the start
    of the step, in the ground plane, per second: (Δs cos ψ + Δy sin ψ) / dt
    (a robot that turns earns no negative reward for it); backward: minus
    that; left / right: ± the yaw rate times :data:`~gollum.envs.morf.commands.TURN_RADIUS`.
    ``info["reward_terms"]`` holds ``progress`` (the reward) and
    ``inverse_cot`` (m g v / (Σ P + 8.64 W standby) with :attr:`mass`), which
    :mod:`gollum.rewards` picks from.

    ## Info
    ``pose`` (world x, y, z, yaw), ``ground_pose`` (s along the slope, y
    across, heading ψ), ``velocity`` (the progress reward, m/s),
    ``forward`` (m/s) and ``yaw_rate`` (rad/s),
    ``joint_torque`` and ``joint_velocity`` (per joint, last physics step),
    ``power`` (electrical W per motor, mean over the step, no credit for
    regeneration), ``terrain``, ``slope_deg``, ``frozen``, ``legs_lost``, ``command``, ``fell``,
    ``carried_back`` and ``sunk`` (events of this step), ``reward_terms``.

    ## Conditions and the test area
    ``terrain``, ``slope_deg``, ``frozen``, ``legs_lost`` and ``command``
    are constructor arguments and can change at run time through
    :meth:`set_condition` without resetting the joints (a terrain, slope or
    command change carries the robot to the start of the new ground, as in
    the paper). A frozen motor holds its angle; a lost leg's femur and tibia
    stop touching anything and lose their mass (:mod:`gollum.envs.morf.legs`),
    while its motors still take targets and report their states; the
    ``<joint>_dysfunction`` input is 1 for the joints of a lost leg too (the
    robot knows its faults, as the paper's robot knows a frozen motor). The
    test area runs 1.9 m along the slope (s ∈ [−0.4, 1.5]) and ±0.45 m
    across: when the body leaves it, or, walking forward or backward, turns
    more than 90° away from the up-slope direction, the robot is carried
    back to its start (:data:`START_S`), facing up, joints untouched; a
    robot that falls over is set back upright where it lies, and so is one
    with a foot sunk into a rigid height field (a fault of MuJoCo's
    height-field contacts that holds the foot, :meth:`Ground.sunk
    <gollum.envs.arena.ground.Ground.sunk>`). All three are reported in ``info``.

    ## Episodes
    The env never terminates: continual learners run it without resets
    (GOLLUM's loop uses the unwrapped env). ``gymnasium.make`` truncates
    after 400 steps (20 s) by default; ``max_episode_steps=30`` gives the
    paper's episodes to an episodic learner, and :meth:`reset` puts the robot
    standing at the start.

    ``servo`` picks the motors' model (:data:`gollum.envs.morf.servo.SERVOS`):
    ``datasheet`` (the XM430-W350's torque–speed line, the default) or
    ``paper-sim`` (the paper's simulator: 4.8 N·m, at most 1.8 rad/s;
    registered as ``gollum/MORF-papersim-v0``), or any
    :class:`~gollum.envs.morf.servo.ServoProfile` (e.g. one that changes a
    single property of a profile, to see what that property costs).

    ## Version history
    - v0: first version (MuJoCo 4.0.1; 5 ms physics, 20 Hz control).
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": CONTROL_HZ}
    gait: tuple[tuple[str, ...], tuple[str, ...]] = K.TRIPODS
    """The legs' two anti-phase groups, for a baseline's indirect encoding."""
    sides: tuple[tuple[str, ...], tuple[str, ...]] = K.SIDES
    """The left and the right legs, for GOLLUM's ``encoding="sided"``."""
    standby_w: float = STANDBY_W
    """What the robot draws at rest (W), the P_s of its inverse cost of transport."""
    shortest_cycle: float = SHORTEST_CYCLE
    """The fewest control steps a gait cycle may take (:data:`SHORTEST_CYCLE`)."""

    def __init__(
        self,
        terrain: str = "flat",
        slope_deg: float = 0.0,
        frozen: tuple[str, ...] = (),
        legs_lost: tuple[str, ...] = (),
        command: str = "forward",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
        commands: bool = False,
        joint_states: bool = False,
        normalized_actions: bool = False,
        servo: str | ServoProfile = "datasheet",
    ) -> None:
        if not isinstance(servo, ServoProfile) and servo not in SERVOS:
            raise ValueError(
                f"unknown servo profile {servo!r}; choose from {list(SERVOS)} "
                "or pass a ServoProfile"
            )
        self._condition = resolve(
            Condition(terrain, slope_deg, tuple(frozen), tuple(legs_lost), command)
        )
        self._commands = commands
        self._joint_states, self._normalized = joint_states, normalized_actions
        n = len(K.JOINTS)
        n_commands = len(COMMANDS) if commands else 0
        high = np.concatenate([[np.pi / 2], np.ones(n + 2 + n_commands)])
        low = np.concatenate([[-np.pi / 2], np.zeros(n + 2 + n_commands)])
        if joint_states:
            bound = np.concatenate([np.full(n, np.pi), np.full(n, VELOCITY_BOUND)])
            high, low = np.concatenate([high, bound]), np.concatenate([low, -bound])
        observation_space = spaces.Box(low, high, dtype=np.float64)
        super().__init__(
            str(MODEL_PATH),
            FRAME_SKIP,
            observation_space,
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name="track",
        )
        m = self.model
        self._trunk = m.body("trunk").id
        self._tips = np.array([m.geom(f"{leg}_tip").id for leg in K.LEGS])
        self._qadr = np.array([m.joint(j).qposadr[0] for j in K.JOINTS])
        self._dadr = np.array([m.joint(j).dofadr[0] for j in K.JOINTS])
        self._eq = {j: m.equality(f"freeze_{j}").id for j in K.JOINTS}
        if [m.actuator(j).id for j in K.JOINTS] != list(range(n)):
            raise RuntimeError(f"{MODEL_PATH}: its first actuators must be the 18 servos")
        self._servos = slice(0, n)  # a view of the servos' rows, each physics step
        self._lower, self._upper = m.actuator_ctrlrange[self._servos].T.copy()
        self.servo = servo if isinstance(servo, ServoProfile) else SERVOS[servo]
        """The servo profile (:data:`gollum.envs.morf.servo.SERVOS`)."""
        if self.servo != SERVOS["datasheet"]:  # the model is built with the datasheet's servos
            self.servo.apply(m, self._servos, self._dadr)
        self._frozen: dict[str, float] = {}
        self._hold = np.full(len(K.JOINTS), np.nan)  # frozen angle per joint, NaN if free
        self._sync_hold()  # the sensed fault and command inputs
        self._links = {leg: legs.lower_links(m, leg) for leg in K.LEGS}
        self._intact = legs.link_properties(m)
        self._dampers = np.array(
            [[m.actuator(f"{leg}_drag_{a}").id for a in "xyz"] for leg in K.LEGS]
        )
        self._ground: Ground = apply_ground(m, get_terrain(terrain), slope_deg)
        self._apply_legs()
        self._new_renderer()
        names = OBSERVATION_NAMES + (COMMAND_NAMES if commands else ())
        if joint_states:
            names += tuple(f"{j}_angle" for j in K.JOINTS) + tuple(
                f"{j}_velocity" for j in K.JOINTS
            )
        self.observation_structure = {name: i for i, name in enumerate(names)}
        bounds = np.float32(self._lower), np.float32(self._upper)
        self.action_space = spaces.Box(*bounds, dtype=np.float32)  # the servos, not the dampers
        if normalized_actions:
            self.action_space = spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)

    @property
    def output_spec(self):  # noqa: ANN201 - a gollum.network.OutputSpec
        """What a controller drives: joints, gains, standing posture, limits
        (the env contract, docs/robots.md)."""
        return K.output_spec()

    def scripted_gait(self) -> Callable[[float], np.ndarray]:
        """A fixed gait, time (s) → action (the env contract's optional
        scripted gait, ``gollum sim --policy gait``): the 1 Hz tripod."""
        return Tripod()

    # ------------------------------------------------------------- conditions
    @property
    def condition(self) -> Condition:
        """The current condition."""
        return self._condition

    def set_condition(self, condition: Condition) -> None:
        """Change terrain, slope, dysfunction, lost legs and command now,
        without a reset."""
        old = self._condition
        self._condition = condition = resolve(condition)
        ground_changed = (condition.terrain, condition.slope_deg) != (old.terrain, old.slope_deg)
        if ground_changed:
            self._ground = apply_ground(
                self.model, get_terrain(condition.terrain), condition.slope_deg
            )
        if condition.legs_lost != old.legs_lost:
            self._apply_legs()
        elif ground_changed:
            self._new_layer()
        if ground_changed or condition.legs_lost != old.legs_lost:
            self._new_renderer()
        if ground_changed or condition.command != old.command:
            self._place(area.START_S[condition.command], 0.0, 0.0)
        self._apply_dysfunction()

    def _apply_legs(self) -> None:
        """Lost legs' lower links: no contact, no mass, invisible; the others
        as built. The solver's constants derived from the masses at compile
        time (``dof_invweight0``) are left as built: recomputing them
        (``mj_setConst``) would also refresh the ground's bounding boxes and
        so change every soft terrain's contacts."""
        lost = self._condition.legs_lost
        self.mass = K.PAPER_MASS - legs.apply(self.model, self._links, self._intact, lost)
        """The robot's mass (kg) for the cost of transport: the paper's 4.7 kg
        less the lower links of the legs lost."""
        self._standing = [i for i, leg in enumerate(K.LEGS) if leg not in lost]
        self._feet = self._tips[self._standing]  # the standing legs' foot geoms
        self._new_layer()

    def _new_layer(self) -> None:
        """The ground's deformable layer acting on the standing legs' feet
        (None on ground without one); every foot damper off otherwise."""
        terrain = self._ground.terrain
        self.data.ctrl[self._dampers.ravel()] = 0.0
        self._layer = None
        if terrain.resistance:
            top = terrain.layer_top + K.TIP_RADIUS
            self._layer = ResistiveLayer(self._dampers[self._standing], top, terrain.resistance)

    def _apply_dysfunction(self) -> None:
        """Freeze newly frozen joints at their angle now; repair the others."""
        wanted = set(self._condition.frozen)
        for j in list(self._frozen):
            if j not in wanted:
                self.data.eq_active[self._eq[j]] = 0
                del self._frozen[j]
        for j in wanted - set(self._frozen):
            q = float(self.data.qpos[self.model.joint(j).qposadr[0]])
            self.model.eq_data[self._eq[j], 0] = q
            self.data.eq_active[self._eq[j]] = 1
            self._frozen[j] = q
        self._sync_hold()

    def _sync_hold(self) -> None:
        """Per-joint frozen angles (NaN = free), derived from ``_frozen``, and
        the condition's inputs the robot senses (computed once per condition,
        not per step): its faults (frozen or lost) and its command."""
        self._hold[:] = np.nan
        for j, q in self._frozen.items():
            self._hold[K.JOINTS.index(j)] = q
        faults = ~np.isnan(self._hold)
        for leg in self._condition.legs_lost:
            faults[[K.JOINTS.index(f"{leg}_{t}") for t in K.JOINT_TYPES]] = True
        command = (np.array(COMMANDS) == self._condition.command).astype(float)
        self._sensed = (faults.astype(float), command if self._commands else command[:0])

    def _new_renderer(self) -> None:
        """A renderer that has uploaded the current ground texture and relief."""
        self.mujoco_renderer.close()
        self.mujoco_renderer = MujocoRenderer(
            self.model, self.data, None, self.width, self.height, 1000, None, "track", {}
        )

    # ----------------------------------------------------------- checkpoints
    def get_state(self) -> dict[str, Any]:
        """Everything needed to continue bit for bit: physics, condition,
        frozen angles (arrays and JSON-able values only)."""
        return {
            "physics": physics_state(self.model, self.data),
            "pose": np.array(self._pose),
            "condition": self._condition.to_dict(),
            "frozen_at": dict(self._frozen),
        }

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Inverse of :meth:`get_state`."""
        c = self._condition = Condition.from_dict(state["condition"])
        self._ground = apply_ground(self.model, get_terrain(c.terrain), c.slope_deg)
        self._apply_legs()
        self._new_renderer()
        self._frozen = {j: float(q) for j, q in state["frozen_at"].items()}
        for j, q in self._frozen.items():
            self.model.eq_data[self._eq[j], 0] = q
        self._sync_hold()
        restore_physics(self.model, self.data, state["physics"])
        s, y, h, psi = (float(v) for v in state["pose"])
        self._pose = (s, y, h, psi)

    # ------------------------------------------------------------- placement
    def _ground_pose(self) -> tuple[float, float, float, float]:
        """(s, y, height, ψ) of the trunk in the ground frame, now."""
        r = self._ground.rotation
        p = r.T @ self.data.xpos[self._trunk]
        forward = r.T @ self.data.xmat[self._trunk, [0, 3, 6]]
        return float(p[0]), float(p[1]), float(p[2]), float(np.arctan2(forward[1], forward[0]))

    def _place(self, s: float, y: float, psi: float) -> None:
        """Set the trunk upright at (s, y) with heading ψ, at rest; joints kept."""
        r = self._ground.rotation
        height = self._ground.surface(s, y) + START_HEIGHT
        rot = r @ np.array(
            [[np.cos(psi), -np.sin(psi), 0.0], [np.sin(psi), np.cos(psi), 0.0], [0.0, 0.0, 1.0]]
        )
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rot.ravel())
        self.data.qpos[:3] = r @ np.array([s, y, height])
        self.data.qpos[3:7] = quat
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        self._pose = self._ground_pose()

    def _settle(self, seconds: float = 0.5) -> None:
        self.data.ctrl[self._servos] = K.standing_pose()
        mujoco.mj_step(self.model, self.data, nstep=int(seconds / self.model.opt.timestep))
        self._pose = self._ground_pose()

    # ------------------------------------------------------------------ gym API
    def reset_model(self) -> np.ndarray:
        """Stand at the start of the area (joints at the standing posture)."""
        self._frozen.clear()
        self.data.qpos[self._qadr] = K.standing_pose()
        self._place(area.START_S[self._condition.command], 0.0, 0.0)
        self._settle()
        self._apply_dysfunction()
        return self._observe()

    def step(  # type: ignore[override]
        self, action: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """act → simulate → observe → reward terms → events → info.

        Raises ``ValueError`` (and leaves the simulation untouched) for an
        action that is not 18 finite joint targets.
        """
        ctrl = np.asarray(action, dtype=float)
        if self._normalized and ctrl.shape == self._lower.shape:
            ctrl = stance_targets(ctrl)
        if ctrl.shape != self._lower.shape:
            raise ValueError(
                f"action must have shape {self._lower.shape} (one target per joint), "
                f"got {ctrl.shape}"
            )
        if not math.isfinite(np.add.reduce(ctrl)):
            bad = np.flatnonzero(~np.isfinite(ctrl)).tolist()
            raise ValueError(f"action is not finite at joints {bad}")
        ctrl = np.clip(ctrl, self._lower, self._upper)
        frozen = ~np.isnan(self._hold)
        ctrl[frozen] = self._hold[frozen]  # the protected motors hold their angles
        s0, y0, _, psi0 = self._pose
        power = np.zeros(len(K.JOINTS))
        self.data.ctrl[self._servos] = ctrl
        for _ in range(self.frame_skip):
            if self._layer is None:
                mujoco.mj_step(self.model, self.data)
            else:
                self._layer.step(self.model, self.data)
            p = self.servo.power(
                self.data.actuator_force[self._servos], self.data.actuator_velocity[self._servos]
            )
            power += np.maximum(p, 0.0)
        power /= self.frame_skip
        self._pose = s1, y1, _, psi1 = self._ground_pose()
        observation = self._observe()
        forward = ((s1 - s0) * np.cos(psi0) + (y1 - y0) * np.sin(psi0)) / self.dt
        yaw_rate = float(np.angle(np.exp(1j * (psi1 - psi0)))) / self.dt
        progress = commands.progress(self._condition.command, float(forward), yaw_rate)
        terms = reward_terms(self.mass, progress, power, self.standby_w)
        info = self._info(power, terms)
        info["forward"], info["yaw_rate"] = float(forward), yaw_rate
        info["fell"], info["carried_back"], info["sunk"] = self._events(s1, y1, psi1)
        if self.render_mode == "human":
            self.render()
        return observation, float(terms["progress"]), False, False, info

    def _events(self, s: float, y: float, psi: float) -> tuple[bool, bool, bool]:
        """(fell, carried back, a foot sunk into the ground) this step."""
        up, ground = self.data.xmat[self._trunk, [2, 5, 8]], self._ground
        fell = bool(up @ ground.rotation[:, 2] < area.FALL_COS)
        sunk = ground.rigid_relief and ground.sunk(
            self.data.geom_xpos[self._feet] @ ground.rotation
        )
        if fell or sunk:
            self._place(s, y, psi)
        command = self._condition.command
        turned = command in ("forward", "backward") and abs(psi) > area.MAX_HEADING
        outside = s > area.LENGTH or s < -area.REAR or abs(y) > area.HALF_WIDTH or turned
        if outside:
            self._place(area.START_S[command], 0.0, 0.0)
        return fell, outside, sunk

    def _observe(self) -> np.ndarray:
        pitch = np.arcsin(np.clip(self.data.xmat[self._trunk, 6], -1.0, 1.0))
        s, y, _, _ = self._pose
        hue_mean, hue_std = self._ground.camera.features(s, y)
        faults, command = self._sensed
        fb = np.concatenate([[pitch], faults, [hue_mean, hue_std], command])
        return np.concatenate([fb, self.joint_state()]) if self._joint_states else fb

    def joint_state(self) -> np.ndarray:
        """Joint angles (rad, clipped to ±π: the joint limits keep them inside)
        and velocities (rad/s × 0.1, clipped to ±10), 36 values; in range they
        are the raw values, bit for bit."""
        return joint_state(self.data, (self._qadr, self._dadr))

    def _info(self, power: np.ndarray, terms: dict[str, float]) -> dict[str, Any]:
        d = self.data
        quat = d.body("trunk").xquat
        yaw = np.arctan2(
            2 * (quat[0] * quat[3] + quat[1] * quat[2]), 1 - 2 * (quat[2] ** 2 + quat[3] ** 2)
        )
        s, y, _, psi = self._pose
        return {
            "pose": np.array([*d.body("trunk").xpos, yaw]),
            "ground_pose": np.array([s, y, psi]),
            "velocity": terms["progress"],
            "joint_torque": d.actuator_force[self._servos].copy(),
            "joint_velocity": d.qvel[self._dadr].copy(),
            "joint_position": d.qpos[self._qadr].copy(),
            "power": power,
            "terrain": self._condition.terrain,
            "slope_deg": self._condition.slope_deg,
            "frozen": self._condition.frozen,
            "legs_lost": self._condition.legs_lost,
            "command": self._condition.command,
            "reward_terms": terms,
        }


class PaperSimMorfEnv(MorfEnv):
    """``gollum/MORF-papersim-v0``: MORF with the paper's simulated servos
    (``servo="paper-sim"``), so a comparison or a run picks the profile by
    its env id."""

    def __init__(self, **kwargs: Any) -> None:  # noqa: ANN401 - MorfEnv's options
        super().__init__(servo="paper-sim", **kwargs)
