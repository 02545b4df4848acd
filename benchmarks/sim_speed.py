"""Real-time factor of gollum/MORF-v0 under the scripted tripod gait, per condition.

Simulated seconds per wall second on one core (the env's full step: 10
physics steps, power read-out, observation, info) on the flat floor and on
every condition of the paper (:data:`gollum.envs.conditions.PAPER_CONDITIONS`:
slopes, the RF2 dysfunction, terrains). Prints a table and writes JSON with
keys ``realtime_factor`` and ``tripod_speed_cm_s`` (condition key → value).
Goal (issue 11): every condition ≥ 10× real time.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from gollum.atomic import write_json
from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.conditions import PAPER_CONDITIONS, Condition
from gollum.envs.morf.gaits import Tripod
from gollum.experiments.backends import machine


def realtime_factor(c: Condition, seconds: float, repeats: int) -> tuple[float, float]:
    """Best-of-``repeats`` real-time factor and the gait's speed (cm/s) on ``c``."""
    gait, best, speed = Tripod(), 0.0, 0.0
    for _ in range(repeats):
        env = make_env(DEFAULT_ROBOT, c)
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
    print(f"{'condition':16s} {'× real time':>12s} {'tripod cm/s':>12s}")
    for name, c in {"flat": Condition(), **PAPER_CONDITIONS}.items():
        factors[name], speeds[name] = realtime_factor(c, args.seconds, args.repeats)
        print(f"{name:16s} {factors[name]:12.1f} {speeds[name]:12.1f}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "realtime_factor": {k: round(v, 1) for k, v in factors.items()},
            "tripod_speed_cm_s": {k: round(v, 2) for k, v in speeds.items()},
            "simulated_seconds": args.seconds,
            "machine": machine(),
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
