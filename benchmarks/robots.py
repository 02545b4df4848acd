"""GOLLUM and CPG-RBF + PI^BB on every registered robot, flat floor, speed reward.

Robots: ``morf`` (``gollum/MORF-v0``, 18 joints), ``morf-amputated``
(``gollum/MORF-amputated-v0``, 12 joints, the paper's supplementary robot)
``ant`` (``gollum/Ant-v0``: Gymnasium's Ant-v5 through a PD adapter, 8
joints) and ``half-cheetah`` (``gollum/HalfCheetah-v0``, 6 joints, a rhythmic
bound); and Gymnasium's MuJoCo bodies by their own ids through the generic
adapter (``gollum.envs.body``: joints, posture, PD gains, heading and falls
derived from the model): ``ant-v5``, ``half-cheetah-v5``, ``swimmer-v5``,
``hopper-v5``, ``walker2d-v5`` (``--robots`` picks some).
Each method learns ``--episodes`` episodes (default 200) from scratch on
each robot, ``--seeds`` seeds; CPG-RBF's indirect encoding follows the
body's ``gait`` (MORF's tripods; the amputated body's diagonal pairs, a
trot; on the Ant and the HalfCheetah, whose legs are not MORF's, the direct
encoding: one row of RBF weights per joint). Speed at an episode = mean of
the 10 episodes up to it (cm/s).

JSON: ``speed_cm_s``: robot → method → {"100": mean, "200": mean}, plus
``per_seed`` (the same per seed), ``seeds``, ``machine``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.compare import MARKS, train
from gollum.experiments.summary import at_marks

ROBOTS = {
    "morf": "gollum/MORF-v0",
    "morf-amputated": "gollum/MORF-amputated-v0",
    "ant": "gollum/Ant-v0",
    "half-cheetah": "gollum/HalfCheetah-v0",
    "ant-v5": "Ant-v5",
    "half-cheetah-v5": "HalfCheetah-v5",
    "swimmer-v5": "Swimmer-v5",
    "hopper-v5": "Hopper-v5",
    "walker2d-v5": "Walker2d-v5",
}
METHODS = ("gollum", "cpg-rbf")


def one_run(job: tuple[str, str, int, int]) -> tuple[str, str, int, list[float]]:
    """Per-episode speeds (cm/s) of one method on one robot, one seed (the
    method registry's training, :mod:`gollum.experiments.methods`)."""
    robot, method, seed, episodes = job
    return robot, method, seed, train(method, seed, episodes, env_id=ROBOTS[robot]).speed_cm_s


def means(curves: list[list[float]]) -> dict[str, float]:
    """Speed at each mark, mean over the seeds (the rows of ``curves``)."""
    return {m: s["mean"] for m, s in at_marks(np.array(curves), MARKS).items()}


def main() -> None:
    parser = sweep_parser(__doc__)
    parser.add_argument("--robots", nargs="+", choices=list(ROBOTS), default=list(ROBOTS))
    args = parser.parse_args()
    robots = args.robots
    jobs = [(r, m, s, args.episodes) for r in robots for m in METHODS for s in range(args.seeds)]
    curves: dict[str, dict[str, dict[int, list[float]]]] = {
        r: {m: {} for m in METHODS} for r in robots
    }
    for robot, method, seed, speeds in unordered(
        one_run, jobs, args.workers, args.backend, args.address
    ):
        curves[robot][method][seed] = speeds
    per_seed = {
        r: {m: {s: means([c]) for s, c in sorted(by_seed.items())} for m, by_seed in row.items()}
        for r, row in curves.items()
    }
    result: dict[str, Any] = {"speed_cm_s": {}, "per_seed": per_seed, "seeds": args.seeds}
    print(f"{'robot':<16}{'method':<10}" + "".join(f"{'ep ' + str(m):>10}" for m in MARKS))
    for robot in robots:
        result["speed_cm_s"][robot] = {}
        for method in METHODS:
            runs = [curves[robot][method][s] for s in sorted(curves[robot][method])]
            if not runs:
                continue
            row = means(runs)
            result["speed_cm_s"][robot][method] = row
            print(f"{robot:<16}{method:<10}" + "".join(f"{v:10.2f}" for v in row.values()))
    result["machine"] = machine()
    if args.json:
        write_json(args.json, result)


if __name__ == "__main__":
    main()
