"""Robot topics anyone on the network may publish on."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np

from gollum.attacks.tally import Tally

INTRUDER = textwrap.dedent(
    """
    import time
    import numpy as np
    from gollum.envs.morf import constants as K
    from gollum.envs.morf.ros_transport import Topics, init_node, messages, rospy
    init_node("intruder")
    ros, m = rospy(), messages()
    pub = ros.Publisher(Topics().targets, m["JointState"], queue_size=1)
    deadline = time.monotonic() + 20.0
    while pub.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.05)  # a message sent before the node is connected is lost
    time.sleep(0.5)
    names = list(K.JOINTS)
    for position, joints in [
        (np.full(18, np.nan), names), (np.full(18, np.inf), names), (np.full(18, 1e9), names),
        (np.full(18, -1e9), names), (np.zeros(3), names[:3]), (np.zeros(18), ["x"] * 18),
        (np.zeros(0), []), (np.full(18, 1e300), names),
    ]:
        msg = m["JointState"]()
        msg.header.stamp = ros.get_rostime()
        msg.name, msg.position = joints, position.tolist()
        pub.publish(msg)
        time.sleep(0.3)
    print("sent", flush=True)
    """
)  # fmt: skip
"""Target messages no learner would send, published by a stranger."""


def ros_messages(work: Path, cases: int = 0) -> Tally:
    """Malformed joint targets published to the simulated MORF node by a
    stranger: a case gets through when the node dies or its last targets
    leave the joint limits (needs ROS 1: ``make ros``)."""
    from gollum.envs.morf import constants as K
    from gollum.envs.morf.ros_transport import local_core

    tally = Tally()
    work.mkdir(parents=True, exist_ok=True)
    stats = work / "stats.json"
    with local_core(work / "ros") as env:
        sim = subprocess.Popen(
            [sys.executable, "-m", "gollum.cli", "ros-sim", "--stats", str(stats)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            sent = subprocess.run(
                [sys.executable, "-c", INTRUDER],
                env=env,
                capture_output=True,
                text=True,
                timeout=120,
            )
            alive = sim.poll() is None
        finally:
            sim.terminate()
            sim.wait(timeout=30)
    tally.add(
        not alive or "sent" not in sent.stdout, "the node died, or the intruder could not send"
    )
    lo, hi = K.joint_limits()
    q = np.array(json.loads(stats.read_text())["last_targets"]) if stats.exists() else np.array([])
    inside = q.shape == lo.shape and bool(np.all(np.isfinite(q)) and np.all((q >= lo) & (q <= hi)))
    tally.add(not inside, f"last targets {q.round(2).tolist()}")
    return tally
