"""ROS 1 plumbing shared by the robot env and the simulated robot node:
importing rospy from Debian's packages, the topics, the node.

GOLLUM uses ROS 1 as Debian packages it (``ros-core``, ``python3-rospy``,
``python3-sensor-msgs``, ``python3-std-msgs``, ``python3-nav-msgs``; ``make
ros`` installs them). They live in Debian's ``dist-packages``, outside the
project's virtual environment, so :func:`rospy` appends that folder to the
import path (after everything else: the venv's packages win) when rospy is
not importable otherwise.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, fields
from pathlib import Path
from types import ModuleType
from typing import Any

DEBIAN_PYTHON = "/usr/lib/python3/dist-packages"
INSTALL = (
    "ROS 1 is not installed: run `make ros` (as root on Debian: apt-get install "
    "--no-install-recommends ros-core python3-rospy python3-sensor-msgs python3-std-msgs "
    "python3-nav-msgs)"
)


def rospy() -> ModuleType:
    """The rospy module (Debian's, found on demand), or a clear error."""
    try:
        import rospy as module
    except ImportError:
        if DEBIAN_PYTHON not in sys.path:
            sys.path.append(DEBIAN_PYTHON)
        try:
            import rospy as module
        except ImportError:
            raise RuntimeError(INSTALL) from None
    return module


def messages() -> dict[str, Any]:
    """The message classes GOLLUM speaks."""
    rospy()
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, JointState
    from std_msgs.msg import Float64MultiArray

    return {
        "JointState": JointState,
        "Imu": Imu,
        "Odometry": Odometry,
        "Float64MultiArray": Float64MultiArray,
    }


@dataclass(frozen=True)
class Topics:
    """The topics of one robot (defaults: MORF's, docs/hardware.md).

    Attributes:
        joint_states: ``sensor_msgs/JointState`` from the robot: measured
            angle, velocity and torque (effort) per joint.
        imu: ``sensor_msgs/Imu`` from the robot: the body orientation (pitch).
        odometry: ``nav_msgs/Odometry`` from the robot (on MORF, its
            tracking camera): ``twist.linear.x`` is the progress (m/s).
        terrain: ``std_msgs/Float64MultiArray`` from the robot's camera:
            [hue mean, hue standard deviation] of the ground ahead.
        targets: ``sensor_msgs/JointState`` to the robot: joint targets
            (positions, by name); its header stamp is the stamp of the joint
            states it answers.
    """

    joint_states: str = "/morf/joint_states"
    imu: str = "/morf/imu"
    odometry: str = "/morf/odometry"
    terrain: str = "/morf/terrain"
    targets: str = "/morf/joint_targets"

    @classmethod
    def from_params(cls) -> Topics:
        """The defaults, each overridden by the ROS parameter
        ``/gollum/<field>`` if set (``rosparam set /gollum/imu /my/imu``);
        the robot env and the simulated node read the same ones."""
        ros = rospy()
        return cls(**{f.name: ros.get_param(f"/gollum/{f.name}", f.default) for f in fields(cls)})

    def under(self, namespace: str) -> Topics:
        """The same topics under ``namespace`` (``/robot`` → ``/robot/morf/imu``):
        where the robot serves them when a relay (``gollum ros-link``) stands
        between it and the learner; the topics themselves for ``""``."""
        if namespace and not namespace.startswith("/"):
            raise ValueError(f"a ROS namespace starts with '/', got {namespace!r}")
        prefix = namespace.rstrip("/")
        return type(self)(**{f.name: prefix + getattr(self, f.name) for f in fields(self)})


def init_node(name: str) -> None:
    """Start this process's ROS node once (later calls keep the first).
    Ctrl-C stays Python's KeyboardInterrupt (``disable_signals``), so the
    caller can leave the robot standing before it exits."""
    ros = rospy()
    if not ros.core.is_initialized():
        ros.init_node(name, anonymous=True, disable_signals=True)


def stop_on_sigterm() -> None:
    """SIGTERM ends this node as Ctrl-C does (a ``KeyboardInterrupt``), so a
    node stopped by its parent still writes what it measured."""

    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, interrupt)


def stamp_seconds(msg: Any) -> float:  # noqa: ANN401 - any stamped ROS message
    """A stamped message's time (s, ROS clock)."""
    return float(msg.header.stamp.to_sec())


@contextmanager
def local_core(home: Path, timeout: float = 20.0) -> Iterator[dict[str, str]]:
    """A roscore of its own on a free port of 127.0.0.1 (logs in ``home``),
    for tests and benchmarks: yields the environment (``ROS_MASTER_URI``,
    ``ROS_IP``, ``ROS_HOME``) that reaches it; stopped on leaving."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(
        os.environ,
        ROS_MASTER_URI=f"http://127.0.0.1:{port}",
        ROS_IP="127.0.0.1",
        ROS_HOME=str(home),
        ROS_LOG_DIR=str(home / "log"),
    )
    core = subprocess.Popen(
        ["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT
    )
    try:
        master = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        deadline = time.monotonic() + timeout
        while True:
            try:
                master.getSystemState("/gollum")
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise RuntimeError(f"roscore did not come up within {timeout:.0f} s") from None
                time.sleep(0.1)
        yield env
    finally:
        core.send_signal(signal.SIGINT)
        core.wait(timeout=30)
