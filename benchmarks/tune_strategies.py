"""The continual-learning strategies' own constants, tuned on the continual sequences.

EWC's λ (Kirkpatrick et al., PNAS 2017) sets how hard old tasks' weights are
held, the rehearsal's β (CLEAR, Rolnick et al., NeurIPS 2019) how hard the
behaviour of remembered episodes is cloned; no value carries over from deep
networks to this network and learner, so each is chosen here by the project's fair-tuning budget
(:mod:`gollum.experiments.tuning`: four trials, the default among them, on
the tuning seeds 100 and 101, distinct from the league's seeds 0…4), on all
five continual sequences of ``benchmarks/continual.py`` at their full
length. A trial's score is its average frozen performance (the experiment's
reward) scaled to [0, 1] between the worst and the best trial on the same
sequence (mean over seeds), averaged over the sequences, so every sequence
weighs the same; the best trial is ``chosen`` (set it as the
LearnerConfig default and rerun the league). PackNet's share (an equal
share of the free weights per task) and the rehearsal's half-and-half mix
and memory are the published choices and are not tuned.

Runs are kept under ``--runs`` (resumed and reused as in continual.py).
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments import continual as cl
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.presets import default_config
from gollum.experiments.tuning import TUNING_SEEDS
from gollum.learning.evaluate import Evaluations
from gollum.learning.loop import finish
from gollum.runs import Records

EXPERIMENTS = ("directions", "leg-loss", "slopes", "slopes-dysfunction", "terrains")
GRIDS: dict[str, tuple[str, tuple[float, ...]]] = {
    "ewc": ("ewc_lambda", (0.001, 0.01, 0.1, 1.0)),
    "rehearsal": ("rehearsal_cloning", (0.0, 0.01, 0.1, 1.0)),
}
"""Strategy → (its LearnerConfig constant, the four trials)."""


def config_of(strategy: str, value: float, experiment: str, seed: int) -> Any:  # noqa: ANN401
    """The run configuration of one trial."""
    config = default_config(experiment, strategy, seed)
    key = GRIDS[strategy][0]
    return replace(config, learner=replace(config.learner, **{key: value}))


def one(job: tuple[str, float, str, int, str]) -> tuple[str, float, str, int, float]:
    """Run (or reuse) one trial; its average frozen performance."""
    strategy, value, experiment, seed, root = job
    directory = Path(root) / strategy / f"{value:g}" / experiment / f"seed{seed}"
    config = config_of(strategy, value, experiment, seed)
    finish(config, directory, progress=False)
    m = cl.run_metrics(Evaluations.load(directory), Records.load(directory), config.schedule)
    return strategy, value, experiment, seed, float(m["average_performance"])


def summary(scores: dict[tuple[str, float, str, int], float]) -> dict[str, Any]:
    """Per strategy: every trial's per-sequence mean over seeds, its score
    (see module) and ``chosen`` (among the trials run on every sequence)."""
    out: dict[str, Any] = {"machine": machine(), "seeds": list(TUNING_SEEDS)}
    for strategy, (key, values) in GRIDS.items():
        means = {v: {} for v in values}
        for e in EXPERIMENTS:
            for v in values:
                x = [s for (g, w, ex, _), s in scores.items() if (g, w, ex) == (strategy, v, e)]
                if x:
                    means[v][e] = float(np.mean(x))
        trials = [
            {key: v, "average_performance": means[v], "score": _score(means, v)} for v in values
        ]
        complete = [t for t in trials if len(t["average_performance"]) == len(EXPERIMENTS)]
        chosen = max(complete, key=lambda t: t["score"])[key] if complete else None
        out[strategy] = {"constant": key, "trials": trials, "chosen": chosen}
    return out


def _score(means: dict[float, dict[str, float]], v: float) -> float:
    """Mean over the sequences of trial ``v``'s average performance scaled
    to [0, 1] between the worst and the best trial on that sequence."""
    scaled = []
    for e, x in means[v].items():
        column = [m[e] for m in means.values() if e in m]
        lo, hi = min(column), max(column)
        scaled.append((x - lo) / (hi - lo) if hi > lo else 1.0)
    return float(np.mean(scaled)) if scaled else float("nan")


def main() -> None:
    parser = sweep_parser(
        __doc__, Path("benchmarks/results/tune_strategies.json"), seeds=None, episodes=None
    )
    parser.add_argument("--runs", type=Path, default=Path("runs/tune_strategies"))
    parser.add_argument("--strategies", nargs="+", choices=list(GRIDS), default=list(GRIDS))
    args = parser.parse_args()
    todo = [
        (strategy, v, e, seed, str(args.runs))
        for strategy, (_, values) in GRIDS.items()
        if strategy in args.strategies
        for v in values
        for e in EXPERIMENTS
        for seed in TUNING_SEEDS
    ]
    scores: dict[tuple[str, float, str, int], float] = {}
    t0 = time.perf_counter()
    for i, (strategy, v, e, seed, score) in enumerate(
        unordered(one, todo, args.workers, args.backend, args.address), 1
    ):
        scores[(strategy, v, e, seed)] = score
        eta = (time.perf_counter() - t0) / i * (len(todo) - i)
        label = f"{strategy} {v:g} {e} seed {seed}"
        print(f"[{i}/{len(todo)}] {label}: {score:.3f} (ETA {eta / 60:.0f} min)", flush=True)
        if args.json:
            write_json(args.json, summary(scores), indent=1)
    result = summary(scores)
    for strategy in GRIDS:
        for t in result[strategy]["trials"]:
            print(f"{strategy} {t[result[strategy]['constant']]:g}: score {t['score']:.3f}")
        print(f"{strategy} chosen: {result[strategy]['chosen']}")


if __name__ == "__main__":
    main()
