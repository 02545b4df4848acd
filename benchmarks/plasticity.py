"""Forgetting vs plasticity on the paper's slope sequence (0° → 10° → 15° → 25° → 0°).

Two plasticities of primary learning:

- ``project``: this project's defaults (σ₀ 0.08 in [0.001, 0.08], step scale
  6e−5, symmetric advantages);
- ``authors``: the authors' code (σ₀ 0.03 in [0.001, 0.05], step scale 2e−4,
  negative advantages × 0.1): about 9× the per-episode change.

Each with and without neurogenesis, ``--seeds`` seeds, inverse-CoT reward.
At the end of every segment the network is evaluated frozen (learning and
exploration off, 5 s on a separate env) on every condition of the sequence
(the run's own ``evaluation.json``, :mod:`gollum.learning.evaluate`). Reported per variant:

- ``recall``: frozen reward on 0° after the 25° segment ÷ frozen reward on 0°
  after the first 0° segment (the paper: ≈ 20 % without neurogenesis);
- ``recall_end``: the same after the final 0° segment;
- ``learning_speed_cm_s``: mean speed of episodes 150–159 (the end of the
  first 0° segment), how fast the plasticity learns;
- ``frozen_0deg_first``: the frozen 0° reward after the first segment;
- ``growths``: mean growths per run.

JSON: variant → those keys as {mean, min, max}, plus ``per_seed`` and
``seeds``. Partial results are written after every finished run, and a
rerun with the same ``--json`` keeps the runs already there (resume).
"""

from __future__ import annotations

import json
import tempfile
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.presets import default_config
from gollum.learning.config import LearnerConfig
from gollum.learning.evaluate import Evaluations
from gollum.learning.loop import learn
from gollum.runs import Records

PLASTICITY: dict[str, dict[str, Any]] = {
    "project": {},
    "authors": {
        "primary": {"sigma": 0.03, "sigma_max": 0.05},
        "step_scale": 2e-4,
        "negative_advantage_scale": 0.1,
    },
    "project-x3": {"step_scale": 1.8e-4},
}
ABLATIONS = ("none", "no-neurogenesis")
KEYS = ("recall", "recall_end", "learning_speed_cm_s", "frozen_0deg_first", "growths")


def one_run(args: tuple[str, str, int]) -> dict[str, Any]:
    """One seed of one variant: recall and learning speed."""
    plasticity, ablation, seed = args
    config = default_config(
        "slopes", ablation, seed, learner=LearnerConfig.from_dict(PLASTICITY[plasticity])
    )
    with tempfile.TemporaryDirectory() as tmp:
        learn(config, tmp, progress=False)
        evaluations, records = Evaluations.load(tmp), Records.load(tmp).rows
    level = evaluations.conditions.index(config.schedule.at(0))
    matrix = evaluations.results
    first, after_25, end = (matrix[i][level].reward for i in (0, 3, 4))
    return {
        "variant": f"{plasticity}/{ablation}",
        "seed": seed,
        "recall": after_25 / first,
        "recall_end": end / first,
        "learning_speed_cm_s": float(np.mean([r["learn/speed_cm_s"] for r in records[150:160]])),
        "frozen_0deg_first": first,
        "growths": sum(r["growth/event"] == "grow" for r in records),
        "matrix_reward": [[e.reward for e in row] for row in matrix],
    }


def _summary(runs: list[dict[str, Any]], seeds: int) -> dict[str, Any]:
    out: dict[str, Any] = {"seeds": seeds, "per_seed": runs}
    for variant in sorted({r["variant"] for r in runs}):
        mine = [r for r in runs if r["variant"] == variant]
        out[variant] = {
            k: {
                "mean": float(np.mean([r[k] for r in mine])),
                "min": float(np.min([r[k] for r in mine])),
                "max": float(np.max([r[k] for r in mine])),
            }
            for k in KEYS
        }
        out[variant]["n"] = len(mine)
    out["machine"] = machine()
    return out


def main() -> None:
    parser = sweep_parser(__doc__, episodes=None)
    args = parser.parse_args()
    runs: list[dict[str, Any]] = []
    if args.json and args.json.exists():
        runs = json.loads(args.json.read_text()).get("per_seed", [])
    done = {(r["variant"], r["seed"]) for r in runs}
    jobs = [
        (p, a, s)
        for p in PLASTICITY
        for a in ABLATIONS
        for s in range(args.seeds)
        if (f"{p}/{a}", s) not in done
    ]
    for run in unordered(one_run, jobs, args.workers, args.backend, args.address) if jobs else []:
        runs.append(run)
        if args.json:
            write_json(args.json, _summary(runs, args.seeds))
    result = _summary(runs, args.seeds)
    print(f"{'variant':<28}" + "".join(f"{k:>22}" for k in KEYS))
    for variant in sorted({r["variant"] for r in runs}):
        row = result[variant]
        print(f"{variant:<28}" + "".join(f"{row[k]['mean']:22.3f}" for k in KEYS))


if __name__ == "__main__":
    main()
