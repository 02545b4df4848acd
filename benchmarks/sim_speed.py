"""Real-time factor of gollum/MORF-v0 under the scripted tripod gait, per terrain.

Simulated seconds per wall second on one core (the env's full step: 10
physics steps, power read-out, observation, info). Prints a table and writes
JSON with key ``realtime_factor`` (terrain → factor). Goals (issue): ≥ 50× on
flat, ≥ 15× on the height-field terrains, ≥ 5× on gravel.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

from gollum.atomic import write_json
from gollum.envs.morf.env import MorfEnv
from gollum.envs.morf.gaits import Tripod
from gollum.envs.terrains import TERRAINS


def realtime_factor(terrain: str, seconds: float, repeats: int) -> tuple[float, float]:
    """Best-of-``repeats`` real-time factor and the gait's speed (cm/s)."""
    gait, best, speed = Tripod(), 0.0, 0.0
    for _ in range(repeats):
        env = MorfEnv(terrain)
        env.reset(seed=0)
        steps = int(seconds / env.dt)
        actions = [gait(i * env.dt) for i in range(steps)]
        progress = 0.0
        t0 = time.perf_counter()
        for a in actions:
            progress += env.step(a)[1] * env.dt
        best = max(best, seconds / (time.perf_counter() - t0))
        speed = 100 * progress / seconds
    return best, speed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    factors, speeds = {}, {}
    print(f"{'terrain':16s} {'× real time':>12s} {'tripod cm/s':>12s}")
    for name in TERRAINS:
        factors[name], speeds[name] = realtime_factor(name, args.seconds, args.repeats)
        print(f"{name:16s} {factors[name]:12.1f} {speeds[name]:12.1f}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "realtime_factor": {k: round(v, 1) for k, v in factors.items()},
            "tripod_speed_cm_s": {k: round(v, 2) for k, v in speeds.items()},
            "simulated_seconds": args.seconds,
            "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
