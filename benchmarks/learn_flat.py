"""GOLLUM learning to walk on the flat floor (speed reward), several seeds.

200 episodes × 30 steps per seed (the paper's primitive-learning setting).
Reports the forward speed in cm/s (each episode's mean; at episode e the mean
of episodes e−9 … e, then mean and min–max over seeds) at episodes 50, 100
and 200, the wall time per episode and the share of wall time spent in the
network and learner versus the simulator. Writes JSON with keys
``speed_cm_s`` (episode → {mean, min, max}), ``seeds``, ``overhead_share``.
Paper: ≈ 5 cm/s at episode 100 and ≈ 10 cm/s at 200.

``--skills K`` starts from a network of K subnetworks (the first copied
K − 1 times, as direct transfer copies a skill) to measure the network's and
learner's share as the network grows (the speeds are then not the paper's
setting: K copies share the floor).

``--tau`` changes the walking frequency (τ; default the paper's 0.18, a
22-step gait cycle): 0.1 gives ≈ 28 steps (about the CPG-RBF's 30-step
cycle), 0.38 ≈ 15 steps (two cycles per episode).
"""

from __future__ import annotations

import tempfile
import time

import numpy as np

from gollum.atomic import write_json
from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.conditions import PRESETS, Schedule
from gollum.experiments.backends import machine, start_all, sweep_parser
from gollum.experiments.summary import WINDOW, at_marks
from gollum.learning.loop import RunConfig, run_episode, start
from gollum.network.control import GollumNetwork, NetworkConfig

MARKS = (50, 100, 200)


def grown(skills: int, config: NetworkConfig) -> GollumNetwork | None:
    """A fresh MORF network of ``skills`` subnetworks (None for one: the
    run's own), each a copy of the first."""
    if skills == 1:
        return None
    env = make_env(DEFAULT_ROBOT)
    net = GollumNetwork(env.observation_space.shape[0], env.output_spec, config)
    env.close()
    for _ in range(skills - 1):
        net.grow(0)
    return net


def one_seed(args: tuple[int, int, float, int]) -> dict:
    """Learn one seed; return its per-episode speeds and timings."""
    seed, episodes, tau, skills = args
    schedule = Schedule(PRESETS["flat"].changes, episodes)
    network = NetworkConfig(tau=tau)
    with tempfile.TemporaryDirectory() as tmp:
        config = RunConfig(schedule, network=network, seed=seed)
        run = start(config, tmp, grown(skills, network))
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
    parser.add_argument("--skills", type=int, default=1, help="subnetworks at the start")
    args = parser.parse_args()
    if args.skills < 1:
        parser.error("--skills must be at least 1")
    jobs = [(s, args.episodes, args.tau, args.skills) for s in range(args.seeds)]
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
            "skills": args.skills,
            "window": WINDOW,
            "overhead_share": round(overhead, 4),
            "wall_ms_per_episode": round(per_episode_ms, 1),
            "per_seed_final_cm_s": [round(float(s[-WINDOW:].mean()), 2) for s in speeds],
            "machine": machine(),
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
