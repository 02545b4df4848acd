"""The ROS bridge end to end: a real roscore on the loopback address, the
simulated MORF node and GOLLUM learning over ROS, in separate processes."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gollum.attacks import INTRUDER
from gollum.envs.morf import constants as K
from gollum.envs.morf.ros_sim import LoopStats
from gollum.envs.morf.ros_transport import local_core
from gollum.runs import Records

GOLLUM = [sys.executable, "-m", "gollum.cli"]


@pytest.fixture(scope="module")
def ros(tmp_path_factory):
    """A roscore of its own on 127.0.0.1, and the environment that reaches it."""
    with local_core(tmp_path_factory.mktemp("ros")) as env:
        yield env


def _default_ctrl_c() -> None:
    """Ctrl-C as in a terminal: a shell's background job (``make test &``)
    ignores SIGINT, and its children would inherit that."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _spawn(ros, *args: str, **pipes) -> subprocess.Popen:  # noqa: ANN003
    return subprocess.Popen(
        [*GOLLUM, *args], env=ros, text=True, preexec_fn=_default_ctrl_c, **pipes
    )


def _ros_learn(ros, run: Path, episodes: int, **pipes) -> subprocess.Popen:  # noqa: ANN003
    return _spawn(ros, "ros-learn", "--episodes", str(episodes), "--out", str(run), **pipes)


def _sim(ros, stats: Path) -> subprocess.Popen:
    return _spawn(ros, "ros-sim", "--stats", str(stats), stdout=subprocess.DEVNULL)


def _stop(sim: subprocess.Popen, stats: Path) -> dict:
    sim.send_signal(signal.SIGTERM)
    sim.wait(timeout=30)
    return json.loads(stats.read_text())


def _gollum(ros, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*GOLLUM, *args], env=ros, capture_output=True, text=True, timeout=timeout
    )


def _wait_for_episodes(run, n, timeout=120.0):
    """Until the run in ``run`` has recorded ``n`` episodes (or ``timeout`` s)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if (run / "records.csv").exists() and len(Records.load(run).column("episode")) >= n:
            return
        time.sleep(0.2)


def test_gollum_learns_over_ros_and_resumes_after_a_kill(ros, tmp_path):
    """One run of 30 episodes in real time, killed (SIGKILL) after its fourth
    episode and resumed: it numbers every episode once and learns."""
    stats = tmp_path / "stats.json"
    sim = _sim(ros, stats)
    run = tmp_path / "run"
    try:
        learner = _ros_learn(ros, run, 30, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _wait_for_episodes(run, 4)
        learner.kill()
        learner.wait()
        killed_at = len(Records.load(run).column("episode"))
        again = _gollum(ros, "resume", str(run))
        assert again.returncode == 0, again.stderr
    finally:
        out = _stop(sim, stats)
    assert 4 <= killed_at < 30
    assert list(Records.load(run).column("episode")) == list(range(30))
    speeds = Records.load(run).column("learn/speed_cm_s")
    assert np.mean(speeds[-10:]) > np.mean(speeds[:10])  # it learns
    assert (run / "network.npz").exists()
    assert out["steps"] > 30 * 30  # every step a command (drops: benchmarks/ros_loop.py)


def test_ctrl_c_leaves_the_robot_standing(ros, tmp_path):
    stats = tmp_path / "stats.json"
    sim = _sim(ros, stats)
    run = tmp_path / "run"
    learner = _ros_learn(ros, run, 100, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while not (run / "records.csv").exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        learner.send_signal(signal.SIGINT)
        _, err = learner.communicate(timeout=30)
    finally:
        learner.kill()  # a failure here must not leave a robot for the next tests
        out = _stop(sim, stats)
    assert learner.returncode == 130, err
    assert "interrupted" in err
    np.testing.assert_allclose(out["last_targets"], K.standing_pose())


def test_a_stale_sensor_holds_the_targets_and_says_so(ros, tmp_path):
    stats = tmp_path / "stats.json"
    sim = _sim(ros, stats)
    try:
        net = tmp_path / "net.npz"
        from gollum.network import GollumNetwork, save

        save(GollumNetwork(21, K.output_spec()), net)
        runner = _spawn(
            ros,
            "ros-run",
            str(net),
            "--seconds",
            "3",
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        first = runner.stderr.readline()  # after its reset: it is driving now
        time.sleep(0.5)
        sim.send_signal(signal.SIGSTOP)  # the robot goes silent for 0.6 s
        time.sleep(0.6)
        sim.send_signal(signal.SIGCONT)
        out, err = runner.communicate(timeout=60)
    finally:
        sim.send_signal(signal.SIGCONT)
        _stop(sim, stats)
    assert runner.returncode == 0, err
    assert "driving the robot for 3 s" in first
    assert "holding the last targets, learning paused" in err
    assert "is back: learning resumes" in err
    assert "ran 3.0 s over ROS" in out


def test_no_robot_is_one_clear_line(ros, tmp_path):
    net = tmp_path / "net.npz"
    from gollum.network import GollumNetwork, save

    save(GollumNetwork(21, K.output_spec()), net)
    done = _gollum(ros, "ros-run", str(net), "--seconds", "1", timeout=60)
    assert done.returncode == 2
    assert "no messages on /morf/imu" in done.stderr and "ros-sim" in done.stderr


def test_loop_statistics():
    stats = LoopStats()
    stats.published = [1.0, 1.05, 1.1, 1.15, 1.2, 1.25]
    stats.commands = [
        (0.0, 0.001, 1.0),
        (0.05, 0.002, 1.05),
        (0.151, 0.001, 1.15),  # 1.1 was never answered: dropped
        (0.2, 0.003, 1.2),
        (0.9, 0.0, 9.9),  # answers no reading (the standing posture on exit)
    ]
    out = stats.summary(0.05)
    assert out["steps"] == 4 and out["dropped"] == 1  # 1.25 after the end: not a drop
    assert out["jitter_ms"]["p50"] == pytest.approx(0.5, abs=0.01)  # 50 ms and 49 ms
    assert out["latency_ms"]["p50"] == pytest.approx(1.5)


def test_targets_from_anyone_are_guarded_and_never_crash_the_node(ros, tmp_path):
    """ROS 1 lets anything publish joint targets: a NaN message is dropped,
    1e9 rad is clipped to the joint limits, the node keeps running."""
    stats = tmp_path / "stats.json"
    sim = _sim(ros, stats)
    try:
        out = subprocess.run(
            [sys.executable, "-c", INTRUDER], env=ros, capture_output=True, text=True, timeout=60
        )
        assert out.returncode == 0, out.stderr
        assert sim.poll() is None, "the node died"
    finally:
        result = _stop(sim, stats)
    lo, hi = K.joint_limits()
    assert result["targets_dropped"] >= 1 and result["targets_clipped"] >= 18
    q = np.array(result["last_targets"])
    assert np.all(np.isfinite(q)) and np.all(q >= lo) and np.all(q <= hi)


SPOOFER = """
import time
from gollum.envs.morf.ros_transport import Topics, init_node, messages, rospy
init_node("spoofer")
ros, m = rospy(), messages()
pub = ros.Publisher(Topics().odometry, m["Odometry"], queue_size=1)
deadline = time.monotonic() + 20.0
while pub.get_num_connections() == 0 and time.monotonic() < deadline:  # the learner
    time.sleep(0.05)
end = time.monotonic() + 2.0
while time.monotonic() < end:
    msg = m["Odometry"]()
    msg.header.stamp = ros.get_rostime()  # stamped now: older readings are dropped anyway
    msg.twist.twist.linear.x = 5.0  # 5 m/s: twenty times MORF's walk
    pub.publish(msg)
    time.sleep(0.01)
"""


def test_sensor_readings_no_robot_could_make_are_not_learned_from(ros, tmp_path):
    """ROS 1 lets anything publish odometry: a spoofed 5 m/s is flagged, the
    episodes that saw it are recorded as skipped and train nothing."""
    stats, run = tmp_path / "stats.json", tmp_path / "run"
    sim = _sim(ros, stats)
    try:
        learner = _ros_learn(ros, run, 6, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 60
        while not (run / "records.csv").exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        spoof = subprocess.run(
            [sys.executable, "-c", SPOOFER], env=ros, capture_output=True, text=True, timeout=60
        )
        _, err = learner.communicate(timeout=120)
    finally:
        learner.kill()
        _stop(sim, stats)
    assert spoof.returncode == 0, spoof.stderr
    assert learner.returncode == 0, err
    records = Records.load(run)
    flagged = records.column("env/implausible")
    events = records.text("growth/event")
    assert flagged.sum() > 0, "the spoofed odometry was not flagged"
    assert all((e == "skipped") == (f > 0) for e, f in zip(events, flagged, strict=True))
    assert records.column("learn/speed_cm_s").max() < 100, "a spoofed speed was recorded"


def test_over_a_poor_link_no_target_is_applied_out_of_order_and_every_loss_is_counted(
    ros, tmp_path
):
    """Through ``gollum ros-link --profile poor`` (50 ± 25 ms one way, 5 %
    of the messages lost): the robot refuses the targets the link reordered
    and applies the rest in order; the learner drops the readings the link
    reordered, records the feedback's age, and a burst of loss longer than
    the stale-sensor timeout (the relay stopped for 0.6 s) holds the robot
    and pauses learning, the steps answering the stale feedback it left
    behind training nothing (``ros/stale_steps``)."""
    robot_stats, link_stats, run = tmp_path / "robot.json", tmp_path / "link.json", tmp_path / "run"
    quiet = {"stdout": subprocess.DEVNULL}
    sim = _spawn(ros, "ros-sim", "--namespace", "/robot", "--stats", str(robot_stats), **quiet)
    link = _spawn(ros, "ros-link", "--profile", "poor", "--stats", str(link_stats), **quiet)
    try:
        learner = _ros_learn(ros, run, 8, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _wait_for_episodes(run, 3)
        link.send_signal(signal.SIGSTOP)  # every message lost for 0.6 s
        time.sleep(0.6)
        link.send_signal(signal.SIGCONT)
        _, err = learner.communicate(timeout=300)
    finally:
        link.send_signal(signal.SIGCONT)
        learner.kill()
        _stop(link, link_stats)
        robot = _stop(sim, robot_stats)
    assert learner.returncode == 0, err
    assert "holding the last targets, learning paused" in err and "is back" in err
    records = Records.load(run)
    assert list(records.column("episode")) == list(range(8))
    assert 40 < np.median(records.column("ros/age_ms")) < 150  # 50 ms one way, and GOLLUM's step
    assert records.column("ros/stale_steps").sum() > 0
    assert records.column("ros/readings_dropped").sum() > 0
    assert records.column("env/implausible").sum() == 0  # an honest robot, however late
    steady = np.median(records.column("time/episode_s")[3:]) / (30 * 0.05)  # 30 steps at 20 Hz
    assert 0.9 < steady < 1.08, f"a lost or late reading stretched the steps: {steady:.2f}"
    assert robot["applied_out_of_order"] == 0
    topics = json.loads(link_stats.read_text())["topics"]
    reordered = topics["/robot/morf/joint_targets"]["reordered"]
    assert 0 < robot["targets_out_of_order"] <= reordered
    for counts in topics.values():
        assert counts["lost"] > 0 and counts["delivered"] + counts["lost"] <= counts["sent"]
