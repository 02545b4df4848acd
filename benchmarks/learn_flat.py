"""GOLLUM learning to walk on the flat floor (speed reward), several seeds.

200 episodes × 30 steps per seed (the paper's primitive-learning setting).
Reports the forward speed in cm/s (each episode's mean; at episode e the mean
of episodes e−9 … e, then mean and min–max over seeds) at episodes 50, 100
and 200, the wall time per episode and the share of wall time spent in the
network and learner versus the simulator. Writes JSON with keys
``speed_cm_s`` (episode → {mean, min, max}), ``seeds``, ``overhead_share``.
Paper: ≈ 5 cm/s at episode 100 and ≈ 10 cm/s at 200.

``--tau`` changes the walking frequency (τ; default the paper's 0.18, a
22-step gait cycle): 0.1 gives ≈ 28 steps (about the CPG-RBF's 30-step
cycle), 0.38 ≈ 15 steps (two cycles per episode).
"""

from __future__ import annotations

import tempfile
import time

import numpy as np

from gollum.atomic import write_json
from gollum.envs.conditions import PRESETS, Schedule
from gollum.experiments.backends import machine, start_all, sweep_parser
from gollum.experiments.summary import WINDOW, at_marks
from gollum.learning.loop import RunConfig, run_episode, start
from gollum.network.control import NetworkConfig

MARKS = (50, 100, 200)


def one_seed(args: tuple[int, int, float]) -> dict:
    """Learn one seed; return its per-episode speeds and timings."""
    seed, episodes, tau = args
    schedule = Schedule(PRESETS["flat"].changes, episodes)
    with tempfile.TemporaryDirectory() as tmp:
        run = start(RunConfig(schedule, network=NetworkConfig(tau=tau), seed=seed), tmp)
        sim = [0.0]
        step = run.env.step

        def timed_step(action):  # noqa: ANN001, ANN202
            t0 = time.perf_counter()
            out = step(action)
            sim[0] += time.perf_counter() - t0
            return out

        run.env.step = timed_step
        speeds, t0 = [], time.perf_counter()
        for _ in range(episodes):
            speeds.append(run_episode(run)["learn/speed_cm_s"])
        wall = time.perf_counter() - t0
    return {"seed": seed, "speeds": speeds, "wall": wall, "sim": sim[0]}


def main() -> None:
    parser = sweep_parser(__doc__)
    parser.add_argument("--tau", type=float, default=NetworkConfig().tau, help="walking frequency")
    args = parser.parse_args()
    jobs = [(s, args.episodes, args.tau) for s in range(args.seeds)]
    runs = start_all(one_seed, jobs, args.workers, args.backend, args.address).get()
    speeds = np.array([r["speeds"] for r in runs])
    table = at_marks(speeds, MARKS, 2)
    wall = sum(r["wall"] for r in runs)
    overhead = 1.0 - sum(r["sim"] for r in runs) / wall
    per_episode_ms = 1000 * wall / (args.seeds * args.episodes)
    print(f"{'episode':>8} {'mean':>7} {'min':>7} {'max':>7}   (cm/s, {args.seeds} seeds)")
    for mark, row in table.items():
        print(f"{mark:>8} {row['mean']:7.2f} {row['min']:7.2f} {row['max']:7.2f}")
    print(
        f"wall per episode {per_episode_ms:.1f} ms; network + learner share {100 * overhead:.1f} %"
    )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "speed_cm_s": table,
            "seeds": args.seeds,
            "episodes": args.episodes,
            "tau": args.tau,
            "window": WINDOW,
            "overhead_share": round(overhead, 4),
            "wall_ms_per_episode": round(per_episode_ms, 1),
            "per_seed_final_cm_s": [round(float(s[-WINDOW:].mean()), 2) for s in speeds],
            "machine": machine(),
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
