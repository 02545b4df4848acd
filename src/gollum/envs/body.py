"""Any Gymnasium MuJoCo body by its own id (``gollum learn --env Walker2d-v5``):
joint targets in, GOLLUM's env contract out (docs/robots.md), everything
derived from the body's MuJoCo model.

- **Joints**: every actuator that drives a hinge joint outside the body's
  root, in actuator order; the targets' range is the joint's ``jnt_range``
  (±π/2 where a joint is unlimited). A body with none (an arm on a fixed
  base, a cart) is refused, saying why.
- **Posture**: the model's ``qpos0``, clipped into each range.
- **Tracking**: GOLLUM's 20 Hz targets are tracked on every physics step by
  a PD law, command = clip(kp (q* − q) − kd q̇, ``ctrlrange``), its
  stiffness the larger of two needs (:func:`pd_gains`): to follow a gait
  (a natural frequency of :data:`BANDWIDTH_HZ` on the joint's inertia at
  ``qpos0``, ``dof_M0``) and to hold a load (the whole command for an error
  of :data:`HOLD_SHARE` of the joint's range); damped critically.
- **The fastest gait**: the shortest cycle the PD-tracked joints follow
  (:func:`shortest_cycle`), which bounds each skill's learned τ.
- **Progress**: the root body's displacement per second along its heading
  in the ground plane (a body that cannot turn — the planar ones —: along
  +x, as Gymnasium's own reward).
- **Feedback**: the root's pitch and roll (a free root), or the angles of
  its hinge joints (a planar root: the torso's pitch of a cheetah or a
  walker, the heading of a swimmer).
- **Falls**: the env's own health test (``is_healthy``, where it has one;
  else the root upside down): a fallen body is set back on its feet, facing
  where it faced, where it stood :data:`SET_BACK_S` before (``fell``): a
  person carrying a fallen robot back. The fall's step reports the ground
  lost as negative progress, so falling forward gains nothing.
- Exact state for resume, ``mass`` from the model, ``joint_state()`` for
  the DNN baselines, what it derived in :attr:`Body.derived` (a run's
  ``config.json``). No conditions: the level floor, walking forward.

A documented adapter (``gollum/Ant-v0``, ``gollum/HalfCheetah-v0``) is this
one with :class:`Settings` that fix what it would derive. An arm on a fixed
base (``gollum/Pusher-v0``) has nothing to walk: its :class:`Task` says what
its progress and feedback are instead (it never falls).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from gollum.envs.conditions import Condition
from gollum.envs.physics import joint_state, pd_track, physics_state, restore_physics
from gollum.network.output import OutputSpec
from gollum.rewards import reward_terms

CONTROL_DT = 0.05
"""GOLLUM's control step (s): the paper's 20 Hz."""
BANDWIDTH_HZ = 3.0
"""The PD law's natural frequency: a joint follows a 1–2 Hz gait's targets
while the 20 Hz steps between them are smoothed."""
SET_BACK_S = 1.0
"""How far back in time a fallen body is set down (s of its trail)."""
HOLD_SHARE = 0.25
"""A joint's whole command answers an error of this share of its range."""
SHADOW_MAP = 1024
"""The largest shadow map a film is drawn with (pixels a side), MORF's."""
UNLIMITED = np.pi / 2
"""The target range (±rad) of a hinge joint the model leaves unlimited."""
HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)
SLIDE = int(mujoco.mjtJoint.mjJNT_SLIDE)
FREE = int(mujoco.mjtJoint.mjJNT_FREE)


@dataclass(frozen=True)
class Task:
    """What an arm on a fixed base does in place of walking.

    Attributes:
        name: the task, for the run's config.json.
        feedback: the observation's parts by name (``observation_structure``).
        observe: the observation from the simulation's data.
        to_go: what is left to do (m) from the data: progress is its
            decrease per second.
        mass_body: the body whose subtree is the arm's mass (kg).
    """

    name: str
    feedback: dict[str, int | slice]
    observe: Callable[[Any], np.ndarray]
    to_go: Callable[[Any], float]
    mass_body: str


@dataclass(frozen=True)
class Settings:
    """What a documented adapter fixes where the generic one derives.

    Attributes:
        gain: g, the motor layer's tanh slope on every joint.
        posture: the standing joint targets (rad; None: ``qpos0``).
        pd: kp and kd in command units per rad and per rad/s (None:
            :func:`pd_gains`).
        upright: the least cosine of the root's tilt from upright before
            it counts as fallen (None: the env's ``is_healthy``, or 0 —
            upside down — where it has none).
        area: behind, ahead and half width (m) of a test area around the
            start; a body that leaves it or turns more than 90° is carried
            back to the start (``carried_back``; None: no area).
        task: an arm's task on a fixed base (None: a body that walks).
    """

    gain: float = 1.0
    posture: tuple[float, ...] | None = None
    pd: tuple[float, float] | None = None
    upright: float | None = None
    area: tuple[float, float, float] | None = None
    task: Task | None = None


def command_limits(model: Any, actuators: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN401
    """Each actuator's command range (``ctrlrange``; unbounded where the
    model leaves it unlimited)."""
    limited = model.actuator_ctrllimited[actuators].astype(bool)
    low, high = model.actuator_ctrlrange[actuators].T
    return np.where(limited, low, -np.inf), np.where(limited, high, np.inf)


def pd_gains(
    model: Any,  # noqa: ANN401 - MjModel
    actuators: np.ndarray,
    dofs: np.ndarray,
    span: np.ndarray,
    limits: tuple[np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """Command gains (per rad, per rad/s) of each joint's PD law: the
    stiffer of following a gait (natural frequency :data:`BANDWIDTH_HZ` on
    the joint's inertia I at ``qpos0``, kp = I ω² / gear) and holding a
    load (the whole command half-range c of ``limits``, 1 where unbounded,
    for an error of :data:`HOLD_SHARE` of the joint's ``span``, kp = c /
    (share · span)), damped critically (kd = 2 √(kp gear I) / gear)."""
    inertia, gear = model.dof_M0[dofs], model.actuator_gear[actuators, 0]
    low, high = limits
    half = np.where(np.isfinite(high - low), (high - low) / 2, 1.0)
    follow = inertia * (2 * np.pi * BANDWIDTH_HZ) ** 2 / gear
    kp = np.maximum(follow, half / (HOLD_SHARE * span))
    return kp, 2 * np.sqrt(kp * gear * inertia) / gear


FOLLOWED = 0.8
"""The least share of a target's swing a joint must follow for its gait to count."""


def shortest_cycle(
    model: Any,  # noqa: ANN401 - MjModel
    actuators: np.ndarray,
    dofs: np.ndarray,
    kp: np.ndarray | float,
    dt: float,
) -> float:
    """The fewest control steps a gait cycle may take on this body: every
    joint's PD law must follow its targets' swing at the cycle's frequency.

    A PD law critically damped at ω_n = √(kp gear / I) (I the joint's
    inertia at ``qpos0``) follows a sine at ω with the share
    ω_n² / (ω_n² + ω²) of its swing: at least :data:`FOLLOWED` up to
    ω = ω_n √(1/FOLLOWED − 1) (ω_n / 2). The slowest joint sets the cycle."""
    inertia, gear = model.dof_M0[dofs], model.actuator_gear[actuators, 0]
    stiffness = np.broadcast_to(kp, inertia.shape)
    omega = float(np.min(np.sqrt(stiffness * gear / inertia))) * np.sqrt(1 / FOLLOWED - 1)
    return 2 * np.pi / (omega * dt)


def root_joints(model: Any) -> range:  # noqa: ANN401 - MjModel
    """The joints of the body's root (the world's first child)."""
    return range(model.body_jntadr[1], model.body_jntadr[1] + model.body_jntnum[1])


def horizontal(model: Any) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN401 - MjModel
    """qpos addresses of the root's place in the ground plane (a free
    joint's x and y, a horizontal slide's coordinate) and the 2 × n map
    from them to that place (x, y)."""
    addresses: list[int] = []
    axes: list[np.ndarray] = []
    for j in root_joints(model):
        adr = int(model.jnt_qposadr[j])
        if model.jnt_type[j] == FREE:
            addresses += [adr, adr + 1]
            axes += [np.array([1.0, 0.0]), np.array([0.0, 1.0])]
        elif model.jnt_type[j] == SLIDE and abs(model.jnt_axis[j][2]) < 0.5:
            addresses.append(adr)
            axes.append(np.array(model.jnt_axis[j][:2], dtype=float))
    return np.array(addresses, dtype=int), np.array(axes).reshape(-1, 2).T


def driven(model: Any, env_id: str, fixed: bool = False) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN401
    """The actuators that drive a hinge joint outside the root (of a
    ``fixed`` base: any hinge joint), and those joints; a ``ValueError``
    saying why when there is none."""
    roots = set() if fixed else set(root_joints(model))
    if not fixed and not any(model.jnt_type[j] in (FREE, SLIDE) for j in roots):
        raise ValueError(
            f"{env_id}: its root neither floats nor slides (a fixed base): nothing to walk"
        )
    pairs = [
        (a, int(model.actuator_trnid[a, 0]))
        for a in range(model.nu)
        if model.actuator_trntype[a] == int(mujoco.mjtTrn.mjTRN_JOINT)
        and model.jnt_type[model.actuator_trnid[a, 0]] == HINGE
        and model.actuator_trnid[a, 0] not in roots
    ]
    if not pairs:
        raise ValueError(
            f"{env_id}: no actuator drives a hinge joint of a limb: nothing to walk with"
        )
    actuators, joints = (np.array(x) for x in zip(*pairs, strict=True))
    return actuators, joints


class Body(gym.Env):
    """A Gymnasium MuJoCo env (unwrapped) driven by joint targets.

    Action: the driven joints' targets (rad). Observation: pitch and roll,
    or the planar root's hinge angles (rad). Info: ``velocity`` (progress,
    m/s), ``power`` (mechanical |τ q̇| per motor, W, mean over the step),
    ``fell``, ``carried_back``, ``joint_position`` (rad, action order).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, sim: Any, env_id: str, settings: Settings = Settings()) -> None:  # noqa: ANN401
        self.sim, self.env_id, self.settings = sim, env_id, settings
        m = self.model = sim.model
        self.data = sim.data
        self._task = settings.task
        self._actuators, joints = driven(m, env_id, fixed=self._task is not None)
        self._joints = (m.jnt_qposadr[joints], m.jnt_dofadr[joints])
        limited = m.jnt_limited[joints].astype(bool)
        low = np.where(limited, m.jnt_range[joints, 0], -UNLIMITED)
        high = np.where(limited, m.jnt_range[joints, 1], UNLIMITED)
        stand = m.qpos0[self._joints[0]] if settings.posture is None else settings.posture
        names = tuple(m.joint(int(j)).name for j in joints)
        gains = np.full(len(names), settings.gain)
        self.output_spec = OutputSpec(names, gains, np.clip(stand, low, high), low, high)
        self._substeps = max(1, round(CONTROL_DT / m.opt.timestep))
        self.dt = self._substeps * float(m.opt.timestep)
        self._limits = command_limits(m, self._actuators)
        self._gains = settings.pd or pd_gains(
            m, self._actuators, self._joints[1], high - low, self._limits
        )
        self.shortest_cycle = shortest_cycle(
            m, self._actuators, self._joints[1], self._gains[0], self.dt
        )
        """The fewest control steps a gait cycle may take (the env contract's
        optional bound on each skill's τ; :func:`shortest_cycle`)."""
        self._health = settings.upright is None and hasattr(type(sim), "is_healthy")
        """Falls are the env's own health test (a property: looked up on the
        class, so deciding this does not run the test)."""
        self._upright = 0.0 if settings.upright is None else settings.upright
        """Else: the least cosine of the root's tilt from upright."""
        self.mass = float(m.body_subtreemass[m.body(self._task.mass_body).id if self._task else 0])
        """The body's mass (kg, from the model), for the cost of transport."""
        roots = [] if self._task else list(root_joints(m))
        self._free = any(m.jnt_type[j] == FREE for j in roots)
        self._planar_hinges = [j for j in roots if m.jnt_type[j] == HINGE]
        self._turns = self._free or any(abs(m.jnt_axis[j][2]) > 0.5 for j in self._planar_hinges)
        names_fb = (
            ("pitch", "roll") if self._free else tuple(m.joint(j).name for j in self._planar_hinges)
        )
        self.observation_structure: dict[str, int | slice] = (
            dict(self._task.feedback) if self._task else {n: i for i, n in enumerate(names_fb)}
        )
        size = len(self._observe()) if self._task else len(names_fb)
        self.observation_space = spaces.Box(-np.inf, np.inf, (size,), dtype=np.float64)
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        self.render_mode = sim.render_mode
        # a software renderer (llvmpipe, no GPU) spends ≈ 60 % of a frame on
        # Gymnasium's 4 096² shadow map; at MORF's 1 024² the film looks the same
        m.vis.quality.shadowsize = min(int(m.vis.quality.shadowsize), SHADOW_MAP)
        self._heading = np.array([1.0, 0.0])
        self._horizontal, self._to_ground = horizontal(m)
        """qpos addresses of the root's place in the ground plane."""
        self._trail = np.zeros((round(SET_BACK_S / self.dt), len(self._horizontal)))
        """The root's place at each of the last steps, oldest first."""
        self._start = np.zeros(len(self._horizontal) + 1)
        """The root's place and heading (rad) at the reset (the test area's origin)."""

    @property
    def derived(self) -> dict[str, Any]:
        """What this adapter derived or was set, JSON-ready (a run's config.json)."""
        spec, (kp, kd) = self.output_spec, self._gains
        if self._task:
            health = f"none: a fixed base ({self._task.name})"
        else:
            health = "is_healthy" if self._health else f"upright cos >= {self._upright:g}"
        return {
            "joints": list(spec.names),
            "range_rad": [spec.lower.tolist(), spec.upper.tolist()],
            "posture_rad": spec.offsets.tolist(),
            "gain": self.settings.gain,
            "shortest_cycle_steps": self.shortest_cycle,
            "pd_per_rad": np.broadcast_to(kp, len(spec.names)).tolist(),
            "pd_per_rad_s": np.broadcast_to(kd, len(spec.names)).tolist(),
            "physics_steps_per_step": self._substeps,
            "feedback": list(self.observation_structure),
            "fall": health,
            "area_m": None if self.settings.area is None else list(self.settings.area),
        }

    # ------------------------------------------------------------ conditions
    @property
    def condition(self) -> Condition:
        """Always the level floor."""
        return Condition()

    def set_condition(self, condition: Condition) -> None:
        """Only the level floor (a clear error otherwise)."""
        if condition != Condition():
            raise ValueError(f"{self.env_id} has no conditions: only the level floor, forward")

    # ------------------------------------------------------------ state
    def get_state(self) -> dict[str, Any]:
        """Physics, heading, trail and start, to continue bit for bit."""
        return {
            "physics": physics_state(self.model, self.data),
            "heading": self._heading.copy(),
            "trail": self._trail.copy(),
            "start": self._start.copy(),
        }

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Inverse of :meth:`get_state`."""
        restore_physics(self.model, self.data, state["physics"])
        self._heading = np.array(state["heading"], dtype=float)
        self._trail = np.array(state["trail"], dtype=float)
        self._start = np.array(state["start"], dtype=float)

    # ------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """The env's own reset, then the joints at the posture."""
        super().reset(seed=seed)
        self.sim.reset(seed=seed)
        self._stand()
        self._trail[:] = self.data.qpos[self._horizontal]
        self._start = np.append(self.data.qpos[self._horizontal], self._yaw())
        return self._observe(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """PD-track the targets for one 20 Hz step; progress, power, events."""
        spec = self.output_spec
        target = np.asarray(action, dtype=float)
        if target.shape != (len(spec.names),) or not np.isfinite(target).all():
            raise ValueError(
                f"action must be {len(spec.names)} finite joint targets, got shape {target.shape}"
            )
        target = np.clip(target, spec.lower, spec.upper)
        start, to_go = self._place(), self._task.to_go(self.data) if self._task else 0.0
        power = pd_track(
            self.model,
            self.data,
            target,
            self._joints,
            self._gains,
            self._substeps,
            self._limits,
            self._actuators,
        )
        heading = self._heading
        fell = self._fallen()
        if fell:
            self._stand(at=self._trail[0])
        if self._task:
            forward = (to_go - self._task.to_go(self.data)) / self.dt
        else:
            forward = float((self._place() - start) @ heading) / self.dt
        outside = self._outside()
        if outside:
            self._stand(at=self._start[:-1], yaw=float(self._start[-1]))
        self._heading = self._ground_heading()
        self._trail = np.roll(self._trail, -1, axis=0)
        self._trail[-1] = self.data.qpos[self._horizontal]
        info = {
            "velocity": forward,
            "power": power,
            "fell": fell,
            "carried_back": outside,
            "joint_position": self.data.qpos[self._joints[0]].copy(),
            "reward_terms": reward_terms(self.mass, forward, power),
        }
        return self._observe(), forward, False, False, info

    def joint_state(self) -> np.ndarray:
        """Joint angles and velocities (× 0.1), for the DNN baselines."""
        return joint_state(self.data, self._joints)

    def render(self) -> Any:  # noqa: ANN401
        """The env's own renderer."""
        return self.sim.render()

    def close(self) -> None:
        self.sim.close()

    # ------------------------------------------------------------ helpers
    def _fallen(self) -> bool:
        """The env's health test, or the root tilted past :attr:`Settings.upright`
        (never, on a fixed base)."""
        if self._task:
            return False
        if self._health:
            return not bool(self.sim.is_healthy)
        return bool(self.data.xmat[1, 8] < self._upright)

    def _outside(self) -> bool:
        """Out of the test area around the start, or turned more than 90°."""
        if self.settings.area is None:
            return False
        behind, ahead, half = self.settings.area
        yaw0 = float(self._start[-1])
        x, y = self._place() - self._to_ground @ self._start[:-1]
        along, across = x * np.cos(yaw0) + y * np.sin(yaw0), y * np.cos(yaw0) - x * np.sin(yaw0)
        turned = abs(np.angle(np.exp(1j * (self._yaw() - yaw0)))) > np.pi / 2
        return not (behind <= along <= ahead and abs(across) <= half) or bool(turned)

    def _yaw(self) -> float:
        """The root's heading angle in the ground plane (rad)."""
        x, y = self._ground_heading()
        return float(np.arctan2(y, x))

    def _stand(self, at: np.ndarray | None = None, yaw: float | None = None) -> None:
        """Every joint at ``qpos0`` but the root's place (or ``at``) and
        heading (or ``yaw``, a free root's), the limbs at the posture, at rest."""
        m, d = self.model, self.data
        if self._task:  # a fixed base: the arm at its posture, the rest as it is
            d.qpos[self._joints[0]] = self.output_spec.offsets
            d.qvel[self._joints[1]] = 0.0
            mujoco.mj_forward(m, d)
            return
        keep = {}
        for j in root_joints(m):
            adr = m.jnt_qposadr[j]
            if m.jnt_type[j] == FREE:
                keep[adr], keep[adr + 1] = d.qpos[adr], d.qpos[adr + 1]
                w, x, y, z = d.qpos[adr + 3 : adr + 7]
                psi = (
                    np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)) if yaw is None else yaw
                )
                d.qpos[adr + 3 : adr + 7] = (np.cos(psi / 2), 0.0, 0.0, np.sin(psi / 2))
                keep.update({adr + 3 + i: d.qpos[adr + 3 + i] for i in range(4)})
            elif m.jnt_type[j] == SLIDE and abs(m.jnt_axis[j][2]) < 0.5:
                keep[adr] = d.qpos[adr]  # a horizontal slide: where it got to
            elif m.jnt_type[j] == HINGE and abs(m.jnt_axis[j][2]) > 0.5:
                keep[adr] = d.qpos[adr]  # a heading
        d.qpos[:] = m.qpos0
        for adr, value in keep.items():
            d.qpos[adr] = value
        if at is not None:
            d.qpos[self._horizontal] = at
        d.qpos[self._joints[0]] = self.output_spec.offsets
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        self._heading = self._ground_heading()

    def _place(self) -> np.ndarray:
        """The root's place in the ground plane from the state itself
        (``xpos`` lags a physics step behind it after ``mj_step``)."""
        return self._to_ground @ self.data.qpos[self._horizontal]

    def _ground_heading(self) -> np.ndarray:
        """The root's forward axis in the ground plane (+x for a body that
        cannot turn)."""
        if not self._turns:
            return np.array([1.0, 0.0])
        forward = self.data.xmat[1].reshape(3, 3)[:2, 0]
        norm = float(np.linalg.norm(forward))
        return forward / norm if norm > 1e-6 else self._heading

    def _observe(self) -> np.ndarray:
        if self._task:
            return np.asarray(self._task.observe(self.data), dtype=float)
        if self._free:
            r = self.data.xmat[1].reshape(3, 3)
            return np.array([np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)), np.arctan2(r[2, 1], r[2, 2])])
        return self.data.qpos[self.model.jnt_qposadr[self._planar_hinges]].copy()
