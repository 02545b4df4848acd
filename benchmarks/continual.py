"""Forgetting, measured as continual learning measures it, on every sequence.

Experiments: ``directions`` (forward → backward → forward → left → right →
backward → forward, 150 episodes each, speed reward), ``leg-loss`` (intact →
middle legs lost → intact → lost, 150 each, speed reward) and the paper's
``slopes``, ``slopes-dysfunction`` and ``terrains`` (inverse CoT reward), and
``held-out`` (:mod:`gollum.experiments.presets`: designed after GOLLUM's
defaults were chosen, on which no setting of any method was tuned).
Variants, ``--seeds`` seeds each:

- ``full``, ``no-neurogenesis``, ``no-supplementary``, ``naive-init``: GOLLUM
  and the paper's ablations (:mod:`gollum.experiments.presets`);
- ``paper-growth``: GOLLUM with the paper's growth rule (value AND
  observation mismatch, at once, copying the previously active skill);
- ``paper``: the paper's mechanism as written, the ``paper`` profile
  (:mod:`gollum.learning.profiles`: that growth rule, κ as a tree, the
  horizon return, the paper's basis shaping, no template anchors);
- ``fixed-tau``, ``sided-encoding``, ``paper-motor``: GOLLUM with the
  paper's fixed τ, with W_M in the gait encoding per side, or with the
  paper's motor layer (one W_M column per joint, τ fixed: the default
  before the defaults search), in place of the default's gait encoding
  with learned τ (:mod:`gollum.experiments.presets`);
- ``kin-trials``, ``kin-sharing``: GOLLUM with kin trials (a skill handed
  the robot tries its kin's motor weights, :mod:`gollum.learning.trials`)
  or kin sharing (skills grown for compatible conditions learn one motor
  pattern together, :mod:`gollum.learning.kinship`); ``blend-links``:
  W_PM's cross links learned as one blend α per pair of kin
  (:mod:`gollum.learning.links`);
- ``ewc``, ``packnet``, ``rehearsal``: the continual-learning field's
  methods on GOLLUM's one network and learner with neurogenesis off
  (:mod:`gollum.learning.strategies`: EWC, Kirkpatrick et al. 2017, λ from
  ``benchmarks/tune_continual.py``; PackNet, Mallya & Lazebnik 2018, told
  the condition at evaluation: a task-aware upper bound like ``isolated``;
  CLEAR-style replay of earlier conditions, Rolnick et al. 2019; PackNet on
  the paper's motor layer, whose weights it can pack one by one);
  ``no-neurogenesis`` is fine-tuning;
- ``isolated``: an upper bound, a fresh GOLLUM per condition that learns only
  that condition's segments (it is told which condition it is); also the
  from-scratch reference of forward transfer;
- ``cpg-rbf``: CPG-RBF + PI^BB fine-tuned through the same sequence
  (:func:`gollum.baselines.cpg_rbf_pibb.fine_tune`).

Every run evaluates its frozen controller at each segment end on every
condition (5 s each); metrics: :mod:`gollum.experiments.continual`. Runs are
kept under ``--runs`` (default ``runs/continual``): a rerun resumes the
unfinished ones and reuses the finished, so results land as they finish
(``--json`` is rewritten after every ten runs). Each run's row in the
``--json`` file carries its seed and a fingerprint of its settings, and a
later invocation counts a row whose fingerprint matches as finished even
without its run directory: the league, hours long, goes on from the
committed JSON on another machine or day (``--rerun`` runs them again,
after a change of the code that keeps every setting). ``--experiments NAME ...``
runs only those and keeps the others' results from the ``--json`` file
(after a change that affects some sequences only); ``--variants NAME ...``
runs only those variants (and the ``isolated`` references every metric
needs) and keeps the other variants' rows.

JSON: experiment → variant → {metric: mean over seeds}, with ``per_seed``
and ``seeds``; ``supplementary`` holds the Welch test of ``full`` against
``no-supplementary`` on average performance per experiment.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from gollum.atomic import write_json
from gollum.baselines.cpg_rbf_pibb import fine_tune
from gollum.envs.conditions import Schedule
from gollum.experiments import continual as cl
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.presets import default_config
from gollum.learning.evaluate import Evaluations, distinct_conditions
from gollum.learning.loop import RunConfig, finish
from gollum.learning.profiles import DEFAULT_PROFILE
from gollum.learning.run_config import settings
from gollum.runs import NETWORK, Records

EXPERIMENTS = ("directions", "leg-loss", "slopes", "slopes-dysfunction", "terrains", "held-out")
ABLATION_OF = {
    "full": "none",
    "no-neurogenesis": "no-neurogenesis",
    "no-supplementary": "no-supplementary",
    "naive-init": "naive-init",
    "paper-growth": "paper-growth",
    "fixed-tau": "fixed-tau",
    "sided-encoding": "sided-encoding",
    "paper-motor": "paper-motor",
    "ewc": "ewc",
    "packnet": "packnet",
    "rehearsal": "rehearsal",
    "kin-trials": "kin-trials",
    "kin-sharing": "kin-sharing",
    "blend-links": "blend-links",
}
PROFILE_OF = {"paper": "paper"}
"""Variants that are a named profile (with no ablation)."""
VARIANTS = (*ABLATION_OF, *PROFILE_OF, "isolated", "cpg-rbf")
FIRST = ("full", "isolated", "no-neurogenesis", "ewc", "rehearsal", "packnet", "cpg-rbf", "paper")
"""Run first: GOLLUM, the references, and the methods it must beat."""
METRICS = (
    "average_performance",
    "forgetting",
    "forward_transfer",
    "forward_transfer_difference",
    "average_speed_cm_s",
    "forgetting_speed",
    "forgetting_pooled",
    "forgetting_pooled_speed",
    "selection_accuracy",
    "recovery",
    "growths",
    "reuses",
    "false_growths",
    "stalled_episodes",
    "deadlocks",
)


Job = tuple[str, str, int, int | None, str, float | None]


def variant_config(experiment: str, variant: str, seed: int, scale: float | None) -> RunConfig:
    """The run configuration of one ``variant`` run (of ``isolated``: the
    sequence's, each condition then learned alone)."""
    return default_config(
        experiment,
        ABLATION_OF.get(variant, "none"),
        seed,
        scale=scale,
        profile=PROFILE_OF.get(variant, DEFAULT_PROFILE),
    )


def fingerprint(experiment: str, variant: str, seed: int, scale: float | None) -> str:
    """What a row of the JSON was made with: a hash of the run's settings
    (:func:`gollum.learning.run_config.settings`) and the variant. A kept
    row counts as finished only while it matches; a change of the code
    that keeps every setting needs ``--rerun``."""
    config = settings(variant_config(experiment, variant, seed, scale))
    text = json.dumps([variant, config], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def one_job(job: Job) -> tuple[str, str, int, float]:
    """One run of the sweep (``condition`` set: one isolated condition)."""
    experiment, variant, seed, condition, root, scale = job
    t0 = time.perf_counter()
    directory = run_dir(Path(root), experiment, variant, seed, condition)
    config = variant_config(experiment, variant, seed, scale)
    if variant == "cpg-rbf":
        if not (directory / "evaluation.json").exists():
            fine_tune(config.schedule, config.learner.reward, seed, directory)
    elif condition is None:
        finish(config, directory, progress=False)
    else:
        c = distinct_conditions(config.schedule)[condition]
        schedule = cl.isolated_schedule(config.schedule, c)
        finish(replace(config, schedule=schedule), directory, progress=False)
    return experiment, variant, seed, time.perf_counter() - t0


def run_dir(root: Path, experiment: str, variant: str, seed: int, condition: int | None) -> Path:
    """Where one run of the sweep lives."""
    leaf = f"seed{seed}" + ("" if condition is None else f"/condition{condition}")
    return root / experiment / variant / leaf


def kept_run(
    kept: dict[str, Any] | None, experiment: str, variant: str, seed: int, scale: float | None
) -> dict[str, Any] | None:
    """The metrics of run ``seed`` kept in an earlier JSON, if it was made
    with the settings this run would have (:func:`fingerprint`)."""
    row = (kept or {}).get(experiment, {}).get(variant, {})
    mark = fingerprint(experiment, variant, seed, scale)
    for m in row.get("per_seed", []):
        if m.get("seed") == seed and m.get("fingerprint") == mark:
            return dict(m)
    return None


def jobs(
    seeds: int,
    root: Path,
    scale: float | None,
    experiments: tuple[str, ...] = EXPERIMENTS,
    variants: tuple[str, ...] = VARIANTS,
    kept: dict[str, Any] | None = None,
) -> list[Job]:
    """Every run of the sweep's ``variants`` (with the ``isolated``
    references) that ``kept`` does not hold yet; :data:`FIRST` first, then
    the rest."""
    chosen = {*variants, "isolated"}
    order = [v for v in FIRST if v in chosen] + [v for v in VARIANTS if v in chosen - set(FIRST)]
    out = []
    for variant in order:
        for experiment in experiments:
            n = len(distinct_conditions(default_config(experiment).schedule))
            for seed in range(seeds):
                if kept_run(kept, experiment, variant, seed, scale):
                    continue
                for c in range(n) if variant == "isolated" else [None]:
                    out.append((experiment, variant, seed, c, str(root), scale))
    return out


def references(
    root: Path, experiment: str, seed: int, scale: float | None, kept: dict[str, Any] | None
) -> dict[str, Any] | None:
    """The ``isolated`` run of ``seed``'s metrics, with per condition the
    ``reference`` of forward transfer: the AUC of its first segment and its
    final frozen reward (None while it is not finished)."""
    schedule = default_config(experiment, scale=scale).schedule
    conditions = distinct_conditions(schedule)
    iso = {}
    for j, c in enumerate(conditions):
        d = run_dir(root, experiment, "isolated", seed, j)
        if not (d / NETWORK).exists():
            return kept_run(kept, experiment, "isolated", seed, scale)
        iso[c] = (Evaluations.load(d), Records.load(d))
    evaluations = cl.isolated_matrix(schedule, conditions, {c: e for c, (e, _) in iso.items()})
    out = described(cl.run_metrics(evaluations, None, schedule), evaluations, schedule)
    out["reference"] = {
        c.label: {
            "auc": cl.first_segment_auc(r, cl.isolated_schedule(schedule, c), c),
            "final": e.results[-1][0].reward,
        }
        for c, (e, r) in iso.items()
    }
    return out | transfer(out["reference"], {k: v["auc"] for k, v in out["reference"].items()})


def transfer(reference: dict[str, Any], auc: dict[str, float]) -> dict[str, float]:
    """Forward transfer, as a ratio and as a difference, of the first-segment
    AUCs ``auc`` against the ``reference`` (every condition but the first)."""
    labels = list(reference)[1:]
    ratios = [
        cl.forward_transfer(auc[c], reference[c]["auc"], reference[c]["final"]) for c in labels
    ]
    gains = [auc[c] - reference[c]["auc"] for c in labels]
    return {
        "forward_transfer": float(np.nanmean(ratios)) if ratios else float("nan"),
        "forward_transfer_difference": float(np.mean(gains)) if gains else float("nan"),
    }


def described(out: dict[str, Any], evaluations: Evaluations, schedule: Schedule) -> dict[str, Any]:
    """``out`` with the run's matrices and the labels of its rows and columns."""
    out["matrix_reward"] = evaluations.matrix("reward").round(5).tolist()
    out["matrix_speed_cm_s"] = evaluations.matrix("speed_cm_s").round(2).tolist()
    out["conditions"] = [c.label for c in evaluations.conditions]
    out["segments"] = [f"{s.condition.label} (ep {s.end})" for s in cl.segments(schedule)]
    return out


def metrics(
    root: Path,
    experiment: str,
    variant: str,
    seed: int,
    scale: float | None,
    kept: dict[str, Any] | None = None,
) -> dict[str, Any] | None:
    """The metrics of one finished run, from its run directory or else from
    ``kept`` (None while it is not finished), marked with its seed and
    :func:`fingerprint`."""
    reference = references(root, experiment, seed, scale, kept)
    if variant == "isolated" or reference is None:
        out = reference
    else:
        out = variant_metrics(root, experiment, variant, seed, scale, reference["reference"])
        out = out or kept_run(kept, experiment, variant, seed, scale)
    if out is None:
        return None
    mark = {"seed": seed, "fingerprint": fingerprint(experiment, variant, seed, scale)}
    return out | pooled(out, default_config(experiment, scale=scale).schedule) | mark


def pooled(out: dict[str, Any], schedule: Schedule) -> dict[str, float]:
    """The pooled forgetting of a run's stored matrices (rows kept from
    before the metric get it as fresh ones do)."""
    conditions = distinct_conditions(schedule)
    return {
        f"forgetting_pooled{suffix}": cl.pooled_forgetting(
            np.array(out[matrix], dtype=float), schedule, conditions
        )
        for suffix, matrix in (("", "matrix_reward"), ("_speed", "matrix_speed_cm_s"))
    }


def variant_metrics(
    root: Path,
    experiment: str,
    variant: str,
    seed: int,
    scale: float | None,
    reference: dict[str, Any],
) -> dict[str, Any] | None:
    """The metrics of one finished run of ``variant`` in its run directory."""
    d = run_dir(root, experiment, variant, seed, None)
    if not (d / "evaluation.json").exists() or (
        variant != "cpg-rbf" and not (d / NETWORK).exists()
    ):
        return None
    schedule = default_config(experiment, scale=scale).schedule
    evaluations, records = Evaluations.load(d), Records.load(d)
    out = described(cl.run_metrics(evaluations, records, schedule), evaluations, schedule)
    auc = {c.label: cl.first_segment_auc(records, schedule, c) for c in evaluations.conditions}
    return out | transfer(reference, auc)


def _mean(values: list[float]) -> float | None:
    v = [x for x in values if x is not None and np.isfinite(x)]
    return float(np.mean(v)) if v else None


def summary(
    root: Path,
    seeds: int,
    scale: float | None = None,
    experiments: tuple[str, ...] = EXPERIMENTS,
    kept: dict[str, Any] | None = None,
    variants: tuple[str, ...] = VARIANTS,
) -> dict[str, Any]:
    """Everything finished so far (in ``root`` or, with matching settings,
    in ``kept``, an earlier summary), aggregated over seeds; the other
    experiments' blocks, and the other variants' rows of these, come from
    ``kept`` as they are."""
    out: dict[str, Any] = {
        "seeds": seeds,
        "machine": machine(),
    }
    out |= {e: b for e, b in (kept or {}).items() if e in EXPERIMENTS and e not in experiments}
    for experiment in experiments:
        block: dict[str, Any] = {}
        earlier = (kept or {}).get(experiment, {})
        for variant in VARIANTS:
            if variant not in variants and variant != "isolated":
                if variant in earlier:
                    block[variant] = earlier[variant]
                continue
            per_seed = [
                m for s in range(seeds) if (m := metrics(root, experiment, variant, s, scale, kept))
            ]
            if per_seed:
                block[variant] = aggregate(per_seed)
        if "full" in block and "no-supplementary" in block:
            a = [m["average_performance"] for m in block["full"]["per_seed"]]
            b = [m["average_performance"] for m in block["no-supplementary"]["per_seed"]]
            if len(a) > 1 and len(b) > 1:
                block["supplementary"] = {
                    "full": float(np.mean(a)),
                    "no_supplementary": float(np.mean(b)),
                    "p_welch": float(stats.ttest_ind(a, b, equal_var=False).pvalue),
                }
        if block:
            out[experiment] = block
    return out


def aggregate(per_seed: list[dict[str, Any]]) -> dict[str, Any]:
    """One variant's row: every metric's mean over its finished seeds."""
    row: dict[str, Any] = {k: _mean([m.get(k) for m in per_seed]) for k in METRICS}
    labels = per_seed[0]["conditions"]
    row["final_speed_cm_s"] = {
        c: _mean([m["final_speed_cm_s"][c] for m in per_seed]) for c in labels
    }
    row["matrix_speed_cm_s"] = (
        np.nanmean(np.array([m["matrix_speed_cm_s"] for m in per_seed], dtype=float), axis=0)
        .round(2)
        .tolist()
    )
    row["seeds"] = len(per_seed)
    row["per_seed"] = per_seed
    return row


REFERENCES = ("full",)
"""The variants every other one is compared with: GOLLUM's defaults."""


def league(result: dict[str, Any]) -> dict[str, Any]:
    """``result`` with, per experiment, ``statistics``: for every variant of
    at least 2 seeds the IQM of its average performance (the experiment's
    reward, and speed: the mean final frozen cm/s over the conditions) with
    a stratified-bootstrap 95 % CI, and each of :data:`REFERENCES` against
    it (``<reference>_minus_this``): the difference with its CI,
    P(reference > variant), Welch's p and the verdict
    (:mod:`gollum.experiments.statistics`)."""
    from gollum.experiments import statistics

    def scores(row: dict[str, Any]) -> dict[str, list[float]]:
        runs = row["per_seed"]
        return {
            "reward": [m["average_performance"] for m in runs],
            "speed": [float(np.mean(list(m["final_speed_cm_s"].values()))) for m in runs],
        }

    for experiment in EXPERIMENTS:
        block = result.get(experiment, {})
        rows = {v: scores(block[v]) for v in VARIANTS if v in block and block[v]["seeds"] > 1}
        stats_block: dict[str, Any] = {}
        for variant, by in rows.items():
            stats_block[variant] = {k: statistics.iqm(x) for k, x in by.items()}
            for ref in REFERENCES:
                if variant != ref and ref in rows:
                    stats_block[variant][f"{ref}_minus_this"] = {
                        k: statistics.difference(rows[ref][k], x) for k, x in by.items()
                    }
        if stats_block:
            block["statistics"] = stats_block
    return result


def table(result: dict[str, Any]) -> str:
    """The summary as a text table."""
    keys = tuple(k for k in METRICS if k != "reuses")
    lines = [f"{'experiment':<19}{'variant':<17}" + "".join(f"{k[:12]:>13}" for k in keys)]
    for experiment in EXPERIMENTS:
        for variant, row in result.get(experiment, {}).items():
            if variant in ("supplementary", "statistics"):
                continue
            cells = "".join(
                f"{row[k]:13.3f}" if row.get(k) is not None else f"{'-':>13}" for k in keys
            )
            lines.append(f"{experiment:<19}{variant:<17}{cells}")
    return "\n".join(lines)


def main() -> None:
    parser = sweep_parser(__doc__, episodes=None)
    parser.add_argument("--runs", type=Path, default=Path("runs/continual"))
    parser.add_argument("--scale", type=float, help="every segment this many times as long")
    parser.add_argument("--summary-only", action="store_true", help="only aggregate the runs kept")
    parser.add_argument(
        "--experiments",
        nargs="+",
        choices=EXPERIMENTS,
        default=list(EXPERIMENTS),
        help="run these; the others' results are kept from the --json file",
    )
    parser.add_argument(
        "--variants",
        nargs="+",
        choices=VARIANTS,
        default=list(VARIANTS),
        help="run these (and the isolated references); the others' rows are kept",
    )
    parser.add_argument(
        "--rerun",
        action="store_true",
        help="run again the runs of these variants the --json file holds (after a change "
        "of the code that keeps every setting)",
    )
    args = parser.parse_args()
    experiments, variants = tuple(args.experiments), tuple(args.variants)
    kept = json.loads(args.json.read_text()) if args.json and args.json.exists() else None
    if kept and args.rerun:
        for experiment in experiments:
            for variant in {*variants, "isolated"}:
                kept.get(experiment, {}).pop(variant, None)
    todo = (
        []
        if args.summary_only
        else jobs(args.seeds, args.runs, args.scale, experiments, variants, kept)
    )
    t0 = time.perf_counter()
    finished = unordered(one_job, todo, args.workers, args.backend, args.address) if todo else []
    for i, (experiment, variant, seed, seconds) in enumerate(finished, 1):
        eta = (time.perf_counter() - t0) / i * (len(todo) - i)
        print(
            f"[{i}/{len(todo)}] {experiment} {variant} seed {seed}: {seconds:.0f} s "
            f"(ETA {eta / 60:.0f} min)",
            flush=True,
        )
        if args.json and i % 10 == 0:
            result = summary(args.runs, args.seeds, args.scale, experiments, kept, variants)
            write_json(args.json, result, indent=1)
    result = league(summary(args.runs, args.seeds, args.scale, experiments, kept, variants))
    if args.json:
        write_json(args.json, result, indent=1)
    print(table(result))


if __name__ == "__main__":
    main()
