"""The emulated robot link (``gollum ros-link``) without ROS: each message's
drawn delay and loss, and the relay that delivers messages in the order of
their arrival times, counting what it lost and what arrived reordered."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np
import pytest

from gollum.envs.morf.ros_link import LINKS, Link, Relay
from gollum.envs.morf.ros_transport import Topics


def test_a_link_draws_its_delay_and_loss():
    rng = np.random.default_rng(0)
    draws = [LINKS["poor"].draw(rng) for _ in range(20000)]
    kept = np.array([d for d in draws if d is not None])
    assert 1 - len(kept) / len(draws) == pytest.approx(0.05, abs=0.01)
    assert kept.min() >= 0 and 1000 * kept.mean() == pytest.approx(50.0, abs=1.5)
    assert 1000 * kept.std() == pytest.approx(24.0, abs=2.0)  # N(50, 25²) truncated at 0
    assert all(Link().draw(rng) == 0.0 for _ in range(100))


@pytest.mark.parametrize(
    "values, field",
    [
        ({"delay_ms": -1.0}, "delay_ms"),
        ({"jitter_ms": float("nan")}, "jitter_ms"),
        ({"loss": 1.0}, "loss"),
    ],
)
def test_a_link_refuses_what_no_link_has(values, field):
    with pytest.raises(ValueError, match=field):
        Link(**values)


@dataclass
class Stamp:
    """A message's header as the relay reads it (a stamp that compares)."""

    stamp: float


@dataclass
class Message:
    header: Stamp


def _relay(link: Link, n: int, gap: float = 0.002) -> tuple[Relay, list[tuple[float, float]]]:
    """Send ``n`` messages stamped 0 … n−1 ``gap`` s apart through ``link``;
    return the relay and (arrival, stamp) of what it delivered."""
    relay, got, running = Relay(link, seed=3), [], [True]
    delivery = threading.Thread(target=relay.run, args=(lambda: running[0], 0.01))
    delivery.start()
    sent = {}
    for k in range(n):
        sent[k] = time.monotonic()
        relay.send(
            Message(Stamp(k)), ("/t", lambda m: got.append((time.monotonic(), m.header.stamp)))
        )
        time.sleep(gap)
    time.sleep(0.3)
    running[0] = False
    delivery.join()
    return relay, [(t - sent[int(s)], s) for t, s in got]


def test_the_relay_delays_reorders_and_loses_as_drawn_and_counts_it():
    relay, got = _relay(Link(20.0, 10.0, 0.1), 200)
    counts = relay.counts["/t"]
    assert counts["sent"] == 200 and counts["delivered"] + counts["lost"] == 200
    assert counts["delivered"] == len(got) and 5 < counts["lost"] < 40
    delays = np.array([d for d, _ in got])
    assert delays.min() >= 0 and 0.015 < np.median(delays) < 0.035  # 20 ms, and the thread's wake
    stamps = [s for _, s in got]
    behind = sum(s < max(stamps[:i]) for i, s in enumerate(stamps) if i)
    assert behind == counts["reordered"] > 0, "10 ms of jitter on a 2 ms gap reorders"


def test_a_loopback_link_keeps_the_order():
    relay, got = _relay(Link(), 50)
    assert [s for _, s in got] == list(range(50)) and relay.counts["/t"]["reordered"] == 0


def test_the_robot_serves_its_topics_under_a_namespace_for_the_relay():
    robot = Topics().under("/robot/")
    assert robot.imu == "/robot/morf/imu" and robot.targets == "/robot/morf/joint_targets"
    assert Topics().under("") == Topics()
    with pytest.raises(ValueError, match="starts with '/'"):
        Topics().under("robot")
