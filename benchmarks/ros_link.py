"""Learning over a bad link: GOLLUM over ROS through an emulated link
(``gollum ros-link``: delay, jitter, loss) against the same seed in-process.

Each job starts a roscore of its own on 127.0.0.1, the simulated MORF node
(``gollum ros-sim``, real time), the relay between them (none for
``loopback``: the learner talks to the robot directly) and ``gollum
ros-learn`` for ``--episodes`` episodes, as on a robot; then the same seed
learns in-process. ``speed_ratio`` = the mean over seeds of the speed at the
last episode (the mean of the 10 episodes up to it) over the link ÷ the same
in-process. Every lost, reordered, refused or stale message is counted: the
relay's per-topic counts, the robot's targets refused as older than the last
applied (``targets_out_of_order``) and those applied out of order (must be
0), the learner's readings dropped as older than one received and its steps
whose feedback was older than the bound (``ros/stale_steps``: they trained
no skill), and the feedback's age when a command left (``ros/age_ms``).

Jobs run ``--workers`` at a time; each finished job's results stay in
``--runs`` (a job found finished there is not run again), so a stopped
benchmark given the same ``--runs`` resumes.

JSON: per profile the link, per seed the speeds, ages and counts, and
``speed_ratio``, ``crashes``, ``machine``.
"""

from __future__ import annotations

import argparse
import json
import platform
import shutil
import signal
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from gollum.atomic import write_json
from gollum.envs.morf.ros_link import LINKS
from gollum.envs.morf.ros_transport import local_core
from gollum.experiments.backends import machine
from gollum.experiments.summary import WINDOW
from gollum.learning.loop import RunConfig, learn
from gollum.progress import bar
from gollum.runs import Records

GOLLUM = [sys.executable, "-m", "gollum.cli"]
GOALS = {"wifi": 0.9, "poor": 0.75}
"""The speed ratio each profile must reach (issue 39)."""


def speed_at(records: Records, episode: int) -> float:
    return float(np.mean(records.column("learn/speed_cm_s")[episode - WINDOW : episode]))


def over_link(profile: str, seed: int, episodes: int, job: Path) -> dict:
    """One seed over ROS through the profile's link (directly for loopback)."""
    stats = {"robot": job / "robot.json", "link": job / "link.json"}
    namespace = [] if profile == "loopback" else ["--namespace", "/robot"]
    with local_core(job / "ros") as env:
        nodes = [
            subprocess.Popen(
                [*GOLLUM, "ros-sim", "--stats", str(stats["robot"]), *namespace],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        ]
        if namespace:
            relay = [*GOLLUM, "ros-link", "--profile", profile, "--seed", str(seed)]
            nodes.append(
                subprocess.Popen(
                    [*relay, "--stats", str(stats["link"])],
                    env=env,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        command = [*GOLLUM, "ros-learn", "--episodes", str(episodes), "--seed", str(seed)]
        done = subprocess.run(
            [*command, "--out", str(job / "run")], env=env, capture_output=True, text=True
        )
        for node in reversed(nodes):
            node.send_signal(signal.SIGTERM)
            node.wait(timeout=30)
    if done.returncode:
        return {"crashed": done.stderr.strip()[-500:]}
    records = Records.load(job / "run")
    robot = json.loads(stats["robot"].read_text())
    link = json.loads(stats["link"].read_text())["topics"] if namespace else {}
    config = RunConfig.from_json(json.loads((job / "run" / "config.json").read_text()))
    with tempfile.TemporaryDirectory() as tmp:
        learn(replace(config, env_id="gollum/MORF-v0"), Path(tmp) / "run", progress=False)
        in_process = Records.load(Path(tmp) / "run")
    ages = records.column("ros/age_ms")
    return {
        "speed_cm_s": {
            str(episodes // 2): speed_at(records, episodes // 2),
            str(episodes): speed_at(records, episodes),
        },
        "in_process_cm_s": {
            str(episodes // 2): speed_at(in_process, episodes // 2),
            str(episodes): speed_at(in_process, episodes),
        },
        "age_ms": {
            "mean": float(ages.mean()),
            "max": float(records.column("ros/age_max_ms").max()),
        },
        "stale_steps": int(records.column("ros/stale_steps").sum()),
        "readings_dropped": int(records.column("ros/readings_dropped").sum()),
        "steps": episodes * config.learner.steps_per_episode,
        "robot": {
            k: robot[k]
            for k in (
                "jitter_ms",
                "latency_ms",
                "dropped",
                "targets_out_of_order",
                "applied_out_of_order",
                "targets_dropped",
            )
        },
        "link": link,
    }


def job_result(profile: str, seed: int, episodes: int, runs: Path) -> dict:
    """A job's result, from ``runs`` if it finished before (resume)."""
    job = runs / f"{profile}__{seed}"
    done = job / "result.json"
    if done.exists():
        kept = json.loads(done.read_text())
        if kept.get("episodes") == episodes:
            return kept["result"]
    job.mkdir(parents=True, exist_ok=True)
    for old in ("run", "robot.json", "link.json"):  # an unfinished job starts again
        path = job / old
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
    result = over_link(profile, seed, episodes, job)
    write_json(done, {"episodes": episodes, "result": result})
    return result


def summarise(results: dict[str, dict[int, dict]], episodes: int) -> dict:
    out = {}
    for profile, seeds in results.items():
        ok = [r for r in seeds.values() if "crashed" not in r]
        ros = np.array([r["speed_cm_s"][str(episodes)] for r in ok])
        local = np.array([r["in_process_cm_s"][str(episodes)] for r in ok])
        out[profile] = {
            "link": asdict(LINKS[profile]),
            "seeds": {str(s): r for s, r in seeds.items()},
            "speed_ratio": float(ros.mean() / local.mean()) if ok else None,
            "speed_cm_s": float(ros.mean()) if ok else None,
            "in_process_cm_s": float(local.mean()) if ok else None,
            "goal": GOALS.get(profile),
            "crashes": len(seeds) - len(ok),
            "applied_out_of_order": sum(r["robot"]["applied_out_of_order"] for r in ok),
            "stale_steps": sum(r["stale_steps"] for r in ok),
            "readings_dropped": sum(r["readings_dropped"] for r in ok),
        }
    return out


def table(profiles: dict) -> None:
    """One row per profile."""
    print(
        "profile   link                 ROS cm/s  in-process  ratio (goal)  age ms  stale  lost"
        "  refused  crashes"
    )
    for name, p in profiles.items():
        link, nan = p["link"], float("nan")
        ok = [r for r in p["seeds"].values() if "crashed" not in r]
        lost = sum(n["lost"] for r in ok for n in r["link"].values())
        refused = sum(r["robot"]["targets_out_of_order"] for r in ok)
        age = np.mean([r["age_ms"]["mean"] for r in ok]) if ok else nan
        where = f"{link['delay_ms']:.0f} ± {link['jitter_ms']:.0f} ms, {100 * link['loss']:.0f} %"
        speeds = f"{p['speed_cm_s'] or nan:>8.2f} {p['in_process_cm_s'] or nan:>11.2f}"
        ratio = f"{p['speed_ratio'] or nan:>5.2f} ({p['goal'] or '-'})"
        counts = f"{age:>6.1f} {p['stale_steps']:>6} {lost:>5} {refused:>8} {p['crashes']:>8}"
        print(f"{name:<9} {where:<20} {speeds}  {ratio}  {counts}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--profiles", nargs="+", default=list(LINKS), choices=list(LINKS))
    parser.add_argument("--workers", type=int, default=3, help="jobs at a time (each real time)")
    parser.add_argument("--runs", type=Path, default=Path("runs/ros_link"))
    args = parser.parse_args()
    jobs = [(p, s) for p in args.profiles for s in range(args.seeds)]
    results: dict[str, dict[int, dict]] = {p: {} for p in args.profiles}
    progress = bar(len(jobs), unit="job")
    with ThreadPoolExecutor(args.workers) as pool:
        futures = {pool.submit(job_result, p, s, args.episodes, args.runs): (p, s) for p, s in jobs}
        for future in as_completed(futures):
            p, s = futures[future]
            results[p][s] = future.result()
            progress.update(1)
    progress.close()
    out = {
        "episodes": args.episodes,
        "profiles": summarise(results, args.episodes),
        "machine": f"{machine()}, {platform.python_version()}",
    }
    table(out["profiles"])
    if args.json:
        write_json(args.json, out)


if __name__ == "__main__":
    main()
