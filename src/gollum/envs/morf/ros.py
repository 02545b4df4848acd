"""``gollum/MORF-ros-v0``: MORF over ROS topics, the same env contract as the
simulated robots (docs/robots.md), so the learner, records, checkpoints and
``gollum resume`` work unchanged (docs/hardware.md).

One step: publish the joint targets (``sensor_msgs/JointState`` positions by
name, stamped with the joint states they answer), then wait for the robot's
next joint states — the first stamped at least 0.8 of a period after the
ones answered, so the loop runs at ``rate_hz`` on the robot's ROS clock
whatever rate the robot publishes at, and a command leaves right after the
sensor reading it answers (the sensor-to-command latency is the network's
compute, not a wait for a tick). On a link that loses or reorders
readings a step waits no longer than :data:`LATE_PERIODS` after its command
left and goes on with the newest reading, so the gait keeps its rhythm. A
sensor that sends nothing for
``stale_periods`` periods holds the last targets (re-sent every period),
pauses the step — and so learning — and says so on stderr until it is back.

On a real link (Wi-Fi: delay, jitter, lost messages; ``gollum ros-link``
emulates one) each target carries the stamp of the reading it answers, so
the robot applies only targets no older than the last it applied; a reading
older than one already received is dropped and counted; and each step
reports the age of the feedback its command answered when the command left
(``age_s``: ROS time now − the reading's stamp, so the robot's and the
learner's clocks must agree, as for every ROS stamp). A step whose feedback
is older than ``max_age_ms`` is ``stale``: the loop does not learn from it.
"""

from __future__ import annotations

import sys
import threading
import time
import weakref
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gollum.envs.conditions import Condition
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import CONTROL_HZ, OBSERVATION_NAMES, SHORTEST_CYCLE, STANDBY_W
from gollum.envs.morf.ros_transport import Topics, init_node, messages, rospy, stamp_seconds
from gollum.envs.morf.servo import electrical_power
from gollum.rewards import reward_terms

FALL_PITCH = 1.2
"""|pitch| or |roll| (rad) past which the robot counts as fallen (cos 0.36)."""
FIRST_SENSORS_S = 10.0
"""How long :meth:`RosMorfEnv.reset` waits for the robot's first messages."""
MAX_SPEED = 1.0
"""|odometry velocity| (m/s) MORF cannot reach: four times its fastest
learned gait (≈ 0.25 m/s); a reading beyond it is implausible."""
MAX_AGE_MS = 100.0
"""The default bound on a step's feedback age (two periods at 20 Hz): a
command answering older feedback trains nothing (docs/hardware.md)."""
LATE_PERIODS = 1.2
"""The longest a step waits for the next reading, in periods after its
command left: on a link that loses or reorders readings the next step then
goes with the newest reading it holds, so the gait keeps the robot's rhythm
(waiting for the reading after a lost one stretches a step to two periods,
and the gait's cycle with it; issue 39's poor link)."""
MAX_TILT_RATE = 10.0
"""|pitch change| per second (rad/s) beyond which an IMU reading is
implausible: a fall tips the body at a few rad/s."""


def implausible(
    velocity: float,
    quaternion: tuple[float, ...],
    obs: np.ndarray,
    previous: np.ndarray,
    dt: float,
    joints: tuple[np.ndarray, ...],
) -> str:
    """Why the step's readings cannot be the robot's ('' when they can):
    ROS 1 lets anyone publish on the robot's topics, so odometry, IMU and
    joint states are checked against what MORF can do before a learning
    step uses them."""
    if not np.isfinite(velocity) or abs(velocity) > MAX_SPEED:
        return f"odometry velocity {velocity:g} m/s (beyond ±{MAX_SPEED:g})"
    if not np.isfinite(quaternion).all() or abs(np.linalg.norm(quaternion) - 1.0) > 0.1:
        return "an IMU orientation that is not a unit quaternion"
    if not np.isfinite(obs).all():
        return "a non-finite IMU or terrain reading"
    if abs(obs[0] - previous[0]) > MAX_TILT_RATE * dt:
        return f"a pitch jump of {obs[0] - previous[0]:+.2f} rad in {dt:.3f} s"
    if not all(np.isfinite(a).all() for a in joints):
        return "joint states holding a non-finite value"
    return ""


class RosMorfEnv(gym.Env):
    """MORF over ROS (joint targets in, the env contract out).

    Action ``Box(18)``: joint targets (rad, MORF's action order). Observation
    as :class:`gollum.envs.morf.env.MorfEnv` (21 values: pitch from the IMU,
    18 dysfunction flags — 0, the robot reports none over ROS —, the terrain's
    hue mean and sd). Info: ``velocity`` (odometry, m/s), ``power`` (the
    servo model's electrical power from the measured torque and velocity,
    W), ``joint_position``, ``fell``, ``stale_s`` (seconds spent holding),
    ``implausible`` (the step's readings failed :func:`implausible`: the
    previous observation and zero speed are returned, and the loop does not
    learn from the episode), ``age_s`` (the age of the feedback the step's
    command answered when it left), ``stale`` (that age passed
    ``max_age_ms``), ``readings_dropped`` (readings that arrived older than
    one already received, since the last step).

    Args:
        topics: the robot's topics (default: ``Topics.from_params()``).
        rate_hz: control rate (default: the ROS parameter ``/gollum/rate_hz``,
            else the paper's 20 Hz).
        stale_periods: periods without a sensor message before holding.
        max_age_ms: the feedback age beyond which a step is stale (default:
            the ROS parameter ``/gollum/max_age_ms``, else
            :data:`MAX_AGE_MS`).
        **condition: only the level floor walking forward: over ROS the
            condition is wherever the robot stands.
    """

    metadata = {"render_modes": [], "render_fps": CONTROL_HZ}
    live: weakref.WeakSet[RosMorfEnv] = weakref.WeakSet()
    """The robot envs of this process (to leave each standing on exit)."""
    gait = K.TRIPODS
    """The robot's legs in two anti-phase tripods, as the simulated MORF's."""
    standby_w = STANDBY_W
    """Its 18 servos at rest (W), the P_s of its inverse cost of transport."""
    shortest_cycle = SHORTEST_CYCLE
    """The fewest control steps a gait cycle of its XM430s may take."""
    sides = K.SIDES
    """Its left and right legs, as the simulated MORF's."""

    def __init__(
        self,
        topics: Topics | None = None,
        rate_hz: float | None = None,
        stale_periods: int = 3,
        max_age_ms: float | None = None,
        **condition: Any,  # noqa: ANN401
    ) -> None:
        if {k: v for k, v in condition.items() if k != "commands"} or condition.get("commands"):
            raise ValueError("gollum/MORF-ros-v0 takes no condition: the robot is where it is")
        init_node("gollum")
        self._ros, self._msg = rospy(), messages()
        self.topics = topics or Topics.from_params()
        rate = rate_hz or float(self._ros.get_param("/gollum/rate_hz", CONTROL_HZ))
        if not rate > 0:
            raise ValueError(f"the control rate must be positive, got {rate} Hz")
        self.period = 1.0 / rate
        self.stale_after = stale_periods * self.period
        self.max_age = 1e-3 * (
            max_age_ms or float(self._ros.get_param("/gollum/max_age_ms", MAX_AGE_MS))
        )
        if not self.max_age > 0:
            raise ValueError(f"max_age_ms must be positive, got {1000 * self.max_age} ms")
        self.output_spec = K.output_spec()
        self.dt = self.period
        n = len(OBSERVATION_NAMES)
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), dtype=np.float64)
        self.observation_structure = {name: i for i, name in enumerate(OBSERVATION_NAMES)}
        spec = self.output_spec
        self.action_space = spaces.Box(spec.lower, spec.upper, dtype=np.float64)
        self._fresh = threading.Condition()
        self._latest: dict[str, Any] = {}
        self._answered = -np.inf
        self._last_targets = spec.offsets.copy()
        self.stale_s = 0.0
        self.implausible_readings = 0
        """Steps whose readings failed :func:`implausible`."""
        self.readings_dropped = 0
        """Readings that arrived older than one already received (a link reordered them)."""
        self._reported = 0
        self._sent: Any = None  # the stamp of the reading the last targets answered
        self._left = -np.inf  # when the last targets left (monotonic s)
        self._age = 0.0  # how old the reading they answered was when they left (s)
        self._obs = np.zeros(n)
        m = self._msg
        self._pub = self._ros.Publisher(
            self.topics.targets, m["JointState"], queue_size=1, tcp_nodelay=True
        )
        for key, topic, cls in (
            ("joint_states", self.topics.joint_states, m["JointState"]),
            ("imu", self.topics.imu, m["Imu"]),
            ("odometry", self.topics.odometry, m["Odometry"]),
            ("terrain", self.topics.terrain, m["Float64MultiArray"]),
        ):
            self._ros.Subscriber(topic, cls, self._store, key, queue_size=1, tcp_nodelay=True)
        RosMorfEnv.live.add(self)

    # ------------------------------------------------------------ ROS side
    def _store(self, msg: Any, key: str) -> None:  # noqa: ANN401
        with self._fresh:
            held = self._latest.get(key)
            if (
                held is not None
                and hasattr(msg, "header")
                and msg.header.stamp < held[0].header.stamp
            ):
                self.readings_dropped += 1  # overtaken on the link: the newer one stands
                return
            self._latest[key] = (msg, time.monotonic())
            self._fresh.notify_all()

    def publish(self, targets: np.ndarray, stamp: Any = None) -> None:  # noqa: ANN401
        """Send joint targets (by name), stamped with ``stamp``: the reading
        they answer (default: the one the last targets answered, else now;
        the robot applies no targets older than the last it applied)."""
        msg = self._msg["JointState"]()
        msg.header.stamp = stamp or self._sent or self._ros.Time.now()
        msg.name = list(self.output_spec.names)
        msg.position = [float(v) for v in targets]
        self._pub.publish(msg)

    def stand(self) -> None:
        """Send the standing posture (a few times: a lost message must not
        leave the robot mid-stride)."""
        for _ in range(3):
            self.publish(self.output_spec.offsets)
            time.sleep(self.period)

    def _wait(self, after: float, deadline: float) -> bool:
        """Wait until joint states stamped after ``after`` arrived (True) or
        until ``deadline`` (monotonic s) passed (False)."""
        with self._fresh:
            while True:
                js = self._latest.get("joint_states")
                if js is not None and stamp_seconds(js[0]) >= after:
                    return True
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._fresh.wait(left)

    def _next_sensors(self) -> None:
        """Block until the robot's next joint states, or :data:`LATE_PERIODS`
        after the command left while the newest reading is fresh (and never
        less than 0.8 of a period after it: the steps keep the robot's rate);
        hold while stale."""
        after = self._answered + 0.8 * self.period
        time.sleep(max(0.0, self._left + 0.8 * self.period - time.monotonic()))  # never faster
        if self._wait(after, self._left + LATE_PERIODS * self.period):
            return
        if time.monotonic() - self._latest["joint_states"][1] < self.stale_after:
            return  # lost or overtaken: go on with the newest, in rhythm
        held = time.monotonic()
        print(
            f"gollum: no joint states on {self.topics.joint_states} for "
            f"{self.stale_after:.2f} s: holding the last targets, learning paused",
            file=sys.stderr,
        )
        while not self._wait(after, time.monotonic() + self.period):
            self.publish(self._last_targets)
        self.stale_s += time.monotonic() - held
        print(f"gollum: {self.topics.joint_states} is back: learning resumes", file=sys.stderr)

    # ------------------------------------------------------------ gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Wait for the robot's first messages on every topic."""
        super().reset(seed=seed)
        deadline = time.monotonic() + FIRST_SENSORS_S
        with self._fresh:
            while len(self._latest) < 4 and time.monotonic() < deadline:
                self._fresh.wait(deadline - time.monotonic())
            missing = {"joint_states", "imu", "odometry", "terrain"} - set(self._latest)
        if missing:
            names = ", ".join(getattr(self.topics, k) for k in sorted(missing))
            raise RuntimeError(
                f"no messages on {names} within {FIRST_SENSORS_S:.0f} s: is the robot "
                "(or `gollum ros-sim`) running, and ROS_MASTER_URI set?"
            )
        self._answered = stamp_seconds(self._latest["joint_states"][0])
        self._obs = self._observe()
        if not np.isfinite(self._obs).all():
            raise RuntimeError(
                f"the first IMU or terrain message on {self.topics.imu} is not finite"
            )
        return self._obs, {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Send the targets, wait for the answer; progress, power, events."""
        spec = self.output_spec
        target = np.asarray(action, dtype=float)
        if target.shape != (spec.n_joints,) or not np.isfinite(target).all():
            raise ValueError(
                f"action must be {spec.n_joints} finite joint targets, got shape {target.shape}"
            )
        self._send(np.clip(target, spec.lower, spec.upper))
        return self._answer()

    def hold(self) -> None:
        """Answer the newest reading with the last targets, now: a step of the
        robot's rhythm that nothing learns from, during which the learner
        updates (docs/robots.md, ``hold``); :meth:`settle` waits for it."""
        self._send(self._last_targets)

    def settle(self) -> np.ndarray:
        """The observation that answers a :meth:`hold` (its progress and power
        are not recorded; readings dropped meanwhile count in the next step's)."""
        reported = self._reported
        obs = self._answer()[0]
        self._reported = reported
        return obs

    def _send(self, targets: np.ndarray) -> None:
        """Publish ``targets`` answering the newest joint states."""
        self._last_targets = targets
        self._sent = self._latest["joint_states"][0].header.stamp
        self.publish(targets, self._sent)
        self._left = time.monotonic()
        self._age = (self._ros.Time.now() - self._sent).to_sec()

    def _answer(self) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Wait for the readings after the targets sent; progress, power, events."""
        age = self._age
        self._next_sensors()
        js = self._latest["joint_states"][0]
        dt, self._answered = stamp_seconds(js) - self._answered, stamp_seconds(js)
        obs = self._observe()
        odometry = self._latest["odometry"][0]
        velocity = float(odometry.twist.twist.linear.x)
        q, dq, torque = self._joint_arrays(js)
        roll = self._roll()
        # a step that went on with the last joint states may still hold a newer IMU
        # reading: it is at least a period after the last step's
        span = max(dt, self.period)
        why = implausible(velocity, self._quaternion(), obs, self._obs, span, (q, dq, torque))
        if why:  # not the robot's: the episode is not learned from (the loop skips it)
            self.implausible_readings += 1
            self._ros.logwarn_throttle(5.0, f"implausible readings ({why}): not learned from")
            obs, velocity, roll, dq, torque = self._obs, 0.0, 0.0, 0 * dq, 0 * torque
            q = np.nan_to_num(q)
        self._obs = obs
        power = np.maximum(electrical_power(torque, dq), 0.0)
        info = {
            "velocity": velocity,
            "power": power,
            "joint_position": q,
            "fell": bool(abs(obs[0]) > FALL_PITCH or abs(roll) > FALL_PITCH),
            "stale_s": self.stale_s,
            "implausible": bool(why),
            "reward_terms": reward_terms(K.PAPER_MASS, velocity, power, self.standby_w),
            "age_s": age,
            "stale": age > self.max_age,
            "readings_dropped": self.readings_dropped - self._reported,
        }
        self._reported = self.readings_dropped
        return obs, velocity, False, False, info

    def close(self) -> None:
        """Leave the robot standing."""
        self.stand()

    # ------------------------------------------------------------ state
    def get_state(self) -> dict[str, Any]:
        """Nothing: a robot is not put back; a resumed run continues from
        wherever it stands."""
        return {}

    def set_state_from(self, state: dict[str, Any]) -> None:
        """Nothing to restore (:meth:`get_state`)."""

    @property
    def condition(self) -> Condition:
        """Always the level floor: over ROS, the condition is the robot's."""
        return Condition()

    # ------------------------------------------------------------ helpers
    def _joint_arrays(self, js: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # noqa: ANN401
        """Angle, velocity and torque in the action order (by name)."""
        index = {n: i for i, n in enumerate(js.name)}
        try:
            order = [index[n] for n in self.output_spec.names]
        except KeyError as e:
            raise RuntimeError(f"{self.topics.joint_states} lacks joint {e}") from None

        def pick(values: Any) -> np.ndarray:  # noqa: ANN401
            v = np.asarray(values, dtype=float)
            return v[order] if v.size else np.zeros(len(order))

        return pick(js.position), pick(js.velocity), pick(js.effort)

    def _quaternion(self) -> tuple[float, float, float, float]:
        o = self._latest["imu"][0].orientation
        return float(o.w), float(o.x), float(o.y), float(o.z)

    def _roll(self) -> float:
        w, x, y, z = self._quaternion()
        return float(np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))

    def _observe(self) -> np.ndarray:
        w, x, y, z = self._quaternion()
        pitch = float(np.arcsin(np.clip(2 * (x * z - w * y), -1.0, 1.0)))  # as MorfEnv's
        hue = list(self._latest["terrain"][0].data)[:2] or [0.0, 0.0]
        return np.array([pitch, *np.zeros(len(K.JOINTS)), *hue])
