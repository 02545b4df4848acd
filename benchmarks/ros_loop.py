"""The ROS control loop: jitter, latency and drops at 20 Hz, and learning over
ROS against learning in-process.

Starts a roscore of its own on 127.0.0.1, the simulated MORF node (``gollum
ros-sim``, real time) and ``gollum ros-learn`` for ``--episodes`` episodes
(default 70: 2 100 steps) in separate processes, as on a robot. The loop is
measured at the robot's side (the node): jitter = |interval between two
commands − 50 ms|, latency = a command's arrival − the stamp of the joint
states it answers (the sensor-to-command latency: ROS transport both ways and
GOLLUM's step), dropped = sensor messages no command answered. Then the same
seed learns in-process (``gollum.learning.loop.learn``, same config):
``speed_ratio`` = speed over ROS ÷ in-process at episode 30 (each the mean
of the 10 episodes up to it).

JSON: ``jitter_ms`` {p50, p95, p99}, ``latency_ms`` {p50, p95, p99}, ``dropped``,
``steps``, ``speed_ratio``, ``speed_cm_s`` {ros, in_process} at 30 and at
the last episode, ``mean_abs_episode_difference_cm_s`` (the same seed over
ROS and in-process, episode by episode), ``machine``.
"""

from __future__ import annotations

import argparse
import json
import platform
import signal
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from gollum.atomic import write_json
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.morf.ros_transport import local_core
from gollum.experiments.backends import machine
from gollum.experiments.summary import WINDOW
from gollum.hardware.run import ENV_ID
from gollum.learning.loop import RunConfig, learn
from gollum.runs import Records

MARK = 30


def mean_at(speeds: np.ndarray, episode: int) -> float:
    return float(np.mean(speeds[episode - WINDOW : episode]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--episodes", type=int, default=70)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    gollum = [sys.executable, "-m", "gollum.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        with local_core(tmp_path / "ros") as env:
            stats = tmp_path / "stats.json"
            sim = subprocess.Popen(
                [*gollum, "ros-sim", "--stats", str(stats)],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            run = tmp_path / "ros-run"
            command = [*gollum, "ros-learn", "--episodes", str(args.episodes)]
            command += ["--seed", str(args.seed), "--out", str(run)]
            done = subprocess.run(command, env=env, capture_output=True, text=True)
            sim.send_signal(signal.SIGTERM)
            sim.wait(timeout=30)
            if done.returncode:
                raise RuntimeError(f"ros-learn failed: {done.stderr.strip()[-500:]}")
            loop = json.loads(stats.read_text())
            over_ros = Records.load(run).column("learn/speed_cm_s")
        config = RunConfig.from_json(json.loads((run / "config.json").read_text()))
        local = replace(config, env_id="gollum/MORF-v0")
        learn(local, tmp_path / "in-process", progress=False)
        in_process = Records.load(tmp_path / "in-process").column("learn/speed_cm_s")
    assert config.env_id == ENV_ID and config.schedule == Schedule.constant(
        Condition(), args.episodes
    )
    last = args.episodes
    out = {
        "jitter_ms": loop["jitter_ms"],
        "latency_ms": loop["latency_ms"],
        "dropped": loop["dropped"],
        "steps": loop["steps"],
        "speed_ratio": mean_at(over_ros, MARK) / mean_at(in_process, MARK),
        "speed_cm_s": {
            str(MARK): {"ros": mean_at(over_ros, MARK), "in_process": mean_at(in_process, MARK)},
            str(last): {"ros": mean_at(over_ros, last), "in_process": mean_at(in_process, last)},
        },
        "mean_abs_episode_difference_cm_s": float(np.mean(np.abs(over_ros - in_process))),
        "machine": f"{machine()}, {platform.python_version()}",
    }
    print(f"steps {out['steps']}, dropped {out['dropped']}")
    for what in ("jitter_ms", "latency_ms"):
        cells = "  ".join(f"{q} {v:.2f} ms" for q, v in out[what].items())
        print(f"{what.split('_')[0]:<8} {cells}")
    for mark, v in out["speed_cm_s"].items():
        print(f"episode {mark}: over ROS {v['ros']:.2f} cm/s, in-process {v['in_process']:.2f}")
    print(
        f"speed ratio at {MARK}: {out['speed_ratio']:.2f}; per-episode speeds differ by "
        f"{out['mean_abs_episode_difference_cm_s']:.2f} cm/s on average"
    )
    if args.json:
        write_json(args.json, out)


if __name__ == "__main__":
    main()
