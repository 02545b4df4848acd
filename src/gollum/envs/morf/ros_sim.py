"""``gollum ros-sim``: the simulated MORF as a ROS node, serving the topics a
real MORF serves (:class:`gollum.envs.morf.ros_transport.Topics`), in real time at 20 Hz
(``rospy.Rate`` on the ROS clock), so the whole chain — robot, ROS, GOLLUM —
runs on one machine.

Every period the node steps the MuJoCo env with the latest joint targets it
received (the standing posture until the first), then publishes joint
states, IMU, odometry and terrain features stamped with the same time. It
keeps what the loop looked like from the robot's side: the interval between
commands (jitter), the time from a sensor stamp to the command answering it
(latency), the sensor messages no command answered (dropped) and the last
targets it was sent, written as JSON when it stops (``--stats``). A target
older than the last one applied (a link reordered them: each target is
stamped with the reading it answers) is never applied, only counted
(``targets_out_of_order``). ``namespace`` serves the topics under it
(``/robot/morf/…``), for a relay (``gollum ros-link``) to stand between.

ROS 1 has no authentication: anything on the network can publish joint
targets. So every target message is guarded (:func:`guard`): a message
with a non-finite value is dropped and logged (the node keeps running on
the targets it had), and targets beyond the joint limits are clipped to
them; both are counted in the statistics (``targets_dropped``,
``targets_clipped``).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.envs.conditions import Condition
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import CONTROL_HZ, MorfEnv
from gollum.envs.morf.ros_transport import (
    Topics,
    init_node,
    messages,
    rospy,
    stamp_seconds,
    stop_on_sigterm,
)


def guard(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray | None, int]:
    """Joint targets ``q`` as the motors may take them: ``None`` if any is
    not finite (the message is dropped), else clipped to [lower, upper];
    and how many were clipped."""
    if not np.all(np.isfinite(q)):
        return None, 0
    clipped = np.clip(q, lower, upper)
    return clipped, int(np.count_nonzero(clipped != q))


class LoopStats:
    """The control loop seen from the robot: the stamp of every sensor
    reading it published, and for each command its arrival (monotonic s),
    its latency (arrival − the stamp of the reading it answers, ROS s) and
    that stamp. Commands that answer no reading (the standing posture sent
    on exit) are not part of the loop."""

    def __init__(self) -> None:
        self.published: list[float] = []
        self.commands: list[tuple[float, float, float]] = []
        self.dropped_targets = 0
        self.clipped_targets = 0
        self.out_of_order_targets = 0
        self.applied: list[float] = []
        """The stamp (the reading it answers) of every target applied, in order."""

    def summary(self, period: float) -> dict[str, Any]:
        """p50/p95/p99 of |interval − period| between the commands answering two
        consecutive readings, and of the latency (ms); readings between the
        first and the last answered one that no command answered; steps."""
        readings = {s: i for i, s in enumerate(self.published)}
        first: dict[int, tuple[float, float]] = {}
        for arrival, lag, stamp in self.commands:
            if stamp in readings:
                first.setdefault(readings[stamp], (arrival, lag))
        order = sorted(first)
        intervals = [
            first[b][0] - first[a][0] for a, b in zip(order, order[1:], strict=False) if b == a + 1
        ]
        jitter = 1000 * np.abs(np.array(intervals or [period]) - period)
        latency = 1000 * np.array([first[i][1] for i in order] or [0.0])
        dropped = (order[-1] - order[0] + 1 - len(order)) if order else 0
        return {
            "jitter_ms": _percentiles(jitter),
            "latency_ms": _percentiles(latency),
            "dropped": dropped,
            "steps": len(order),
            "targets_dropped": self.dropped_targets,
            "targets_clipped": self.clipped_targets,
            "targets_out_of_order": self.out_of_order_targets,
            "applied_out_of_order": int(np.count_nonzero(np.diff(self.applied) < 0)),
        }


def _percentiles(values: np.ndarray) -> dict[str, float]:
    return {f"p{q}": float(np.percentile(values, q)) for q in (50, 95, 99)}


def serve(
    condition: Condition = Condition(),  # noqa: B008 - a frozen dataclass
    seed: int = 0,
    topics: Topics | None = None,
    seconds: float | None = None,
    stats: Path | None = None,
    namespace: str = "",
) -> dict[str, Any]:
    """Run the simulated MORF node until shut down (Ctrl-C or SIGTERM) or
    ``seconds`` of ROS time; return (and write to ``stats``) the loop
    statistics."""
    stop_on_sigterm()
    init_node("morf_sim")
    ros, m = rospy(), messages()
    topics = (topics or Topics.from_params()).under(namespace)
    env = MorfEnv(**condition.to_dict())
    env.reset(seed=seed)
    names = list(K.JOINTS)
    target: dict[str, Any] = {"q": K.standing_pose(), "answers": -np.inf}
    record = LoopStats()
    lower, upper = K.joint_limits()

    def on_targets(msg: Any) -> None:  # noqa: ANN401
        stamp = stamp_seconds(msg)
        if stamp < target["answers"]:  # overtaken on the link by a newer one: never applied
            record.out_of_order_targets += 1
            return
        index = {n: i for i, n in enumerate(msg.name)}
        if set(index) >= set(names) and len(msg.position) >= len(msg.name):
            q, clipped = guard(np.array([msg.position[index[n]] for n in names]), lower, upper)
            if q is None:
                record.dropped_targets += 1
                ros.logwarn("dropped a joint-target message holding a non-finite value")
                return
            record.clipped_targets += clipped
            target["q"], target["answers"] = q, stamp
            record.applied.append(stamp)
        now = ros.get_rostime().to_sec()
        record.commands.append((time.monotonic(), now - stamp, round(stamp, 6)))

    pubs = {
        "joint_states": ros.Publisher(
            topics.joint_states, m["JointState"], queue_size=1, tcp_nodelay=True
        ),
        "imu": ros.Publisher(topics.imu, m["Imu"], queue_size=1, tcp_nodelay=True),
        "odometry": ros.Publisher(topics.odometry, m["Odometry"], queue_size=1, tcp_nodelay=True),
        "terrain": ros.Publisher(
            topics.terrain, m["Float64MultiArray"], queue_size=1, tcp_nodelay=True
        ),
    }
    ros.Subscriber(topics.targets, m["JointState"], on_targets, queue_size=1, tcp_nodelay=True)
    rate = ros.Rate(CONTROL_HZ)
    start = ros.get_rostime().to_sec()
    try:
        while not ros.is_shutdown():
            obs, _, _, _, info = env.step(target["q"])
            stamp = ros.get_rostime()
            _publish(pubs, m, env, obs, info, stamp, names)
            record.published.append(round(stamp.to_sec(), 6))
            if seconds is not None and stamp.to_sec() - start >= seconds:
                break
            rate.sleep()
    except (KeyboardInterrupt, ros.ROSInterruptException):
        pass
    finally:
        env.close()
    out = record.summary(1.0 / CONTROL_HZ) | {"last_targets": target["q"].tolist()}
    if stats is not None:
        write_json(stats, out)
    return out


def _publish(pubs, m, env, obs, info, stamp, names) -> None:  # noqa: ANN001
    """Joint states, IMU, odometry and terrain of one step, one stamp."""
    js = m["JointState"]()
    js.header.stamp = stamp
    js.name = names
    js.position = info["joint_position"].tolist()
    js.velocity = info["joint_velocity"].tolist()
    js.effort = info["joint_torque"].tolist()
    imu = m["Imu"]()
    imu.header.stamp = stamp
    w, x, y, z = env.data.body("trunk").xquat
    imu.orientation.w, imu.orientation.x, imu.orientation.y, imu.orientation.z = w, x, y, z
    odom = m["Odometry"]()
    odom.header.stamp = stamp
    s, lateral, heading = info["ground_pose"]
    odom.pose.pose.position.x, odom.pose.pose.position.y = float(s), float(lateral)
    odom.pose.pose.orientation.w = float(np.cos(heading / 2))
    odom.pose.pose.orientation.z = float(np.sin(heading / 2))
    odom.twist.twist.linear.x = float(info["velocity"])
    terrain = m["Float64MultiArray"]()
    terrain.data = [float(obs[-2]), float(obs[-1])]
    # joint states last: the robot env wakes on them, the others must be there
    for key, msg in (("imu", imu), ("odometry", odom), ("terrain", terrain), ("joint_states", js)):
        pubs[key].publish(msg)
