"""Settings chosen on the continual sequences: the strategies' constants and GOLLUM's defaults.

Each search gets the project's fair-tuning budget
(:mod:`gollum.experiments.tuning`: a small grid, the default among its
trials, on the tuning seeds 100 and 101, distinct from the league's seeds
0…4), at the sequences' full length:

- ``ewc``: EWC's λ (Kirkpatrick et al., PNAS 2017), how hard old tasks'
  weights are held, and ``rehearsal``: the rehearsal's β (CLEAR, Rolnick et
  al., NeurIPS 2019), how hard the remembered episodes' behaviour is
  cloned, each on the five continual sequences of
  ``benchmarks/continual.py``: no value carries over from deep networks to
  this network and learner. PackNet's share (an equal share of the free
  weights per task) and the rehearsal's half-and-half mix and memory are
  the published choices and are not tuned.
- ``defaults``: GOLLUM's own motor encoding × learned τ (σ_τ 0: the
  paper's fixed τ; 0.06) on the five sequences and the flat floor together
  (issue: the flat floor's fastest settings alone do not carry over).

A trial's score is its average frozen performance (the experiment's reward;
on the flat floor, its final frozen reward), mean over seeds, scaled to
[0, 1] between the worst and the best trial on the same experiment, and
averaged over the experiments, so every one weighs the same; the best trial
is ``chosen`` (a LearnerConfig default is changed by hand, and every
benchmark it affects rerun). Runs are kept under ``--runs`` (resumed and
reused as in continual.py); the JSON is rewritten after every run, and
keeps the results of the searches not named by ``--searches``.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments import continual as cl
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.presets import default_config
from gollum.experiments.tuning import TUNING_SEEDS
from gollum.learning.config import ENCODINGS
from gollum.learning.evaluate import Evaluations
from gollum.learning.loop import finish
from gollum.runs import Records

SEQUENCES = ("directions", "leg-loss", "slopes", "slopes-dysfunction", "terrains")


@dataclass(frozen=True)
class Search:
    """One search: the ablation its trials start from, the trials (learner
    overrides; the default first) and the experiments they are scored on."""

    ablation: str
    trials: tuple[dict[str, Any], ...]
    experiments: tuple[str, ...] = SEQUENCES


SEARCHES = {
    "ewc": Search("ewc", tuple({"ewc_lambda": x} for x in (0.001, 0.01, 0.1, 1.0))),
    "rehearsal": Search(
        "rehearsal", tuple({"rehearsal_cloning": x} for x in (0.001, 0.0, 0.0003, 0.003))
    ),
    "defaults": Search(
        "none",
        tuple({"encoding": e, "tau.sigma": t} for t in (0.0, 0.06) for e in ENCODINGS),
        ("flat", *SEQUENCES),
    ),
}


def label(trial: dict[str, Any]) -> str:
    """A trial's folder name (``0.001``, ``gait_0.06``)."""
    return "_".join(f"{v:g}" if isinstance(v, float) else str(v) for v in trial.values())


Job = tuple[str, int, str, int, str]  # search, trial index, experiment, seed, runs root


def one(job: Job) -> tuple[str, int, str, int, float]:
    """Run (or reuse) one trial on one experiment and seed; its average
    frozen performance."""
    name, i, experiment, seed, root = job
    trial = SEARCHES[name].trials[i]
    directory = Path(root) / name / label(trial) / experiment / f"seed{seed}"
    config = default_config(experiment, SEARCHES[name].ablation, seed)
    config = replace(config, learner=config.learner.updated(trial))
    finish(config, directory, progress=False)
    m = cl.run_metrics(Evaluations.load(directory), Records.load(directory), config.schedule)
    return name, i, experiment, seed, float(m["average_performance"])


def summary(
    scores: dict[tuple[str, int, str, int], float], kept: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Per search: every trial's per-experiment mean over seeds, its score
    (see module) and ``chosen`` (among the trials run on every experiment);
    the searches without a score here as ``kept`` (an earlier summary) has them."""
    out: dict[str, Any] = {"machine": machine(), "seeds": list(TUNING_SEEDS)}
    out |= {k: v for k, v in (kept or {}).items() if k in SEARCHES}
    for name, search in SEARCHES.items():
        means: dict[int, dict[str, float]] = {}
        for i in range(len(search.trials)):
            means[i] = {}
            for e in search.experiments:
                x = [s for (n, j, ex, _), s in scores.items() if (n, j, ex) == (name, i, e)]
                if x:
                    means[i][e] = float(np.mean(x))
        if not any(means.values()):
            continue
        trials = [
            {"settings": t, "average_performance": means[i], "score": _score(means, i)}
            for i, t in enumerate(search.trials)
        ]
        complete = [t for t in trials if len(t["average_performance"]) == len(search.experiments)]
        chosen = max(complete, key=lambda t: t["score"])["settings"] if complete else None
        out[name] = {"ablation": search.ablation, "trials": trials, "chosen": chosen}
    return out


def _score(means: dict[int, dict[str, float]], i: int) -> float:
    """Mean over the experiments of trial ``i``'s average performance scaled
    to [0, 1] between the worst and the best trial on that experiment."""
    scaled = []
    for e, x in means[i].items():
        column = [m[e] for m in means.values() if e in m]
        lo, hi = min(column), max(column)
        scaled.append((x - lo) / (hi - lo) if hi > lo else 1.0)
    return float(np.mean(scaled)) if scaled else float("nan")


def main() -> None:
    parser = sweep_parser(
        __doc__, Path("benchmarks/results/tune_continual.json"), seeds=None, episodes=None
    )
    parser.add_argument("--runs", type=Path, default=Path("runs/tune_continual"))
    parser.add_argument("--searches", nargs="+", choices=list(SEARCHES), default=list(SEARCHES))
    args = parser.parse_args()
    kept = None
    if args.json and args.json.exists():
        earlier = json.loads(args.json.read_text())
        kept = {k: v for k, v in earlier.items() if k in SEARCHES and k not in args.searches}
    todo = [
        (name, i, e, seed, str(args.runs))
        for name in args.searches
        for i in range(len(SEARCHES[name].trials))
        for e in SEARCHES[name].experiments
        for seed in TUNING_SEEDS
    ]
    scores: dict[tuple[str, int, str, int], float] = {}
    t0 = time.perf_counter()
    for n, (name, i, e, seed, score) in enumerate(
        unordered(one, todo, args.workers, args.backend, args.address), 1
    ):
        scores[(name, i, e, seed)] = score
        eta = (time.perf_counter() - t0) / n * (len(todo) - n)
        what = f"{name} {label(SEARCHES[name].trials[i])} {e} seed {seed}"
        print(f"[{n}/{len(todo)}] {what}: {score:.3f} (ETA {eta / 60:.0f} min)", flush=True)
        if args.json:
            write_json(args.json, summary(scores, kept), indent=1)
    result = summary(scores, kept)
    for name in args.searches:
        for t in result.get(name, {}).get("trials", []):
            print(f"{name} {label(t['settings'])}: score {t['score']:.3f}")
        print(f"{name} chosen: {result.get(name, {}).get('chosen')}")


if __name__ == "__main__":
    main()
