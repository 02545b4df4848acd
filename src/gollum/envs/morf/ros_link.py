"""``gollum ros-link``: an emulated network link between the learner and the
robot, a ROS node that relays every message after a drawn delay, or loses it.

The paper's MORF learned over Wi-Fi with ROS 1. This machine's kernel has no
``netem`` queueing discipline, so the link is emulated in user space: the
robot serves its topics under a namespace (``gollum ros-sim --namespace
/robot``) and the relay re-publishes them on the learner's topics (and the
learner's joint targets the other way), each message after a delay drawn
from N(delay, jitter²) (truncated at 0), in the order of the drawn arrival
times — so the delays reorder messages as a real link's would.

Loss: ROS 1 sends over TCP, so a lost packet arrives late rather than never.
Every GOLLUM topic has a queue of 1, though, so by the time a retransmitted
message arrives the next one has superseded it: a loss is modelled as the
message never arriving (dropped with probability ``loss``), and
retransmission delay spikes as the jitter's tail.

The relay runs on the ROS graph of whoever starts it (the tests and the
benchmark: a roscore of their own on 127.0.0.1, ``ROS_IP=127.0.0.1``, so
it listens on the loopback only) and stops on Ctrl-C or SIGTERM, writing
what it relayed, lost and reordered per topic (``--stats``).
"""

from __future__ import annotations

import heapq
import itertools
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.envs.morf.ros_transport import Topics, init_node, messages, rospy, stop_on_sigterm

SENSORS = {
    "joint_states": "JointState",
    "imu": "Imu",
    "odometry": "Odometry",
    "terrain": "Float64MultiArray",
}
"""The robot's topics (:class:`Topics` fields) and their message types; the
joint targets go the other way."""


@dataclass(frozen=True)
class Link:
    """A link's one-way delay and jitter (ms: the mean and standard
    deviation of each message's delay) and the probability that a message
    is lost."""

    delay_ms: float = 0.0
    jitter_ms: float = 0.0
    loss: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            if not np.isfinite(getattr(self, f.name)) or getattr(self, f.name) < 0:
                raise ValueError(
                    f"link {f.name} must be finite and ≥ 0, got {getattr(self, f.name)}"
                )
        if self.loss >= 1:
            raise ValueError(f"link loss is a probability below 1, got {self.loss}")

    def draw(self, rng: np.random.Generator) -> float | None:
        """One message's delay (s), or None when it is lost."""
        if self.loss and rng.random() < self.loss:
            return None
        return max(0.0, float(rng.normal(self.delay_ms, self.jitter_ms))) / 1000.0


LINKS = {
    "loopback": Link(),
    "wifi": Link(20.0, 10.0, 0.01),
    "poor": Link(50.0, 25.0, 0.05),
    "bad": Link(100.0, 50.0, 0.10),
}
"""The link profiles the benchmark measures (``benchmarks/ros_link.py``):
none, a Wi-Fi-like link, a poor one, and one beyond it (the edge of the
budget, docs/hardware.md)."""


class Relay:
    """Delivers each message at its drawn arrival time (one thread of
    :meth:`run` publishes them in that order), counting per topic what was
    sent, lost, delivered and reordered (delivered after a newer-stamped
    message of its topic; messages without a header are not ordered)."""

    def __init__(self, link: Link, seed: int = 0) -> None:
        self.link = link
        self.rng = np.random.default_rng(seed)
        self._due: list[tuple[float, int, str, Callable[[Any], None], Any]] = []
        self._order = itertools.count()
        self._ready = threading.Condition()
        self._newest: dict[str, Any] = {}
        self.counts: dict[str, dict[str, int]] = {}

    def _count(self, topic: str, what: str) -> None:
        if topic not in self.counts:
            self.counts[topic] = dict.fromkeys(("sent", "lost", "delivered", "reordered"), 0)
        self.counts[topic][what] += 1

    def send(self, msg: Any, to: tuple[str, Callable[[Any], None]]) -> None:  # noqa: ANN401
        """Take ``msg`` for ``to`` (a topic and its publish): due after a
        drawn delay, or lost."""
        topic, publish = to
        with self._ready:
            self._count(topic, "sent")
            delay = self.link.draw(self.rng)
            if delay is None:
                self._count(topic, "lost")
                return
            heapq.heappush(
                self._due, (time.monotonic() + delay, next(self._order), topic, publish, msg)
            )
            self._ready.notify()

    def run(self, running: Callable[[], bool], period: float = 0.05) -> None:
        """Publish each message when it is due, while ``running()``."""
        while running():
            with self._ready:
                wait = self._due[0][0] - time.monotonic() if self._due else period
                if wait > 0:
                    self._ready.wait(min(wait, period))
                    continue
                _, _, topic, publish, msg = heapq.heappop(self._due)
                stamp = getattr(getattr(msg, "header", None), "stamp", None)
                if stamp is not None:
                    newest = self._newest.get(topic)
                    if newest is not None and stamp < newest:
                        self._count(topic, "reordered")
                    else:
                        self._newest[topic] = stamp
                self._count(topic, "delivered")
            publish(msg)


def serve_link(
    link: Link, namespace: str = "/robot", seed: int = 0, stats: Path | None = None
) -> dict[str, Any]:
    """Relay between the robot's topics under ``namespace`` and the
    learner's (:meth:`Topics.from_params`) over ``link`` until Ctrl-C or
    SIGTERM; return (and write to ``stats``) the link and its counts."""
    if not namespace:
        raise ValueError("the robot's namespace must not be empty: the relay would feed itself")
    stop_on_sigterm()
    init_node("gollum_link")
    ros, m = rospy(), messages()
    learner = Topics.from_params()
    robot = learner.under(namespace)
    relay = Relay(link, seed)
    routes = [(getattr(robot, k), getattr(learner, k), t) for k, t in SENSORS.items()]
    routes.append((learner.targets, robot.targets, "JointState"))
    for source, sink, kind in routes:
        out = ros.Publisher(sink, m[kind], queue_size=1, tcp_nodelay=True)
        ros.Subscriber(
            source, m[kind], relay.send, (sink, out.publish), queue_size=1, tcp_nodelay=True
        )
    try:
        relay.run(lambda: not ros.is_shutdown())
    except KeyboardInterrupt:
        pass
    out = {"link": {f.name: getattr(link, f.name) for f in fields(link)}, "topics": relay.counts}
    if stats is not None:
        write_json(stats, out)
    return out
