"""Does supplementary learning (the cross-subnetwork W_PM) help on the robot?

Each ``--setting`` runs the paper's continual sequences (``--experiments``,
default: ``slopes-dysfunction``, where the paper reports +60 % on 10° + RF2,
and ``terrains``) for ``--seeds`` seeds with GOLLUM's default profile and
the given supplementary step size; ``off`` is the no-supplementary
ablation. Reported per run: the average frozen performance (the mean of the
final row of the frozen reward matrix), the frozen reward on the paper's
10° + RF2 condition where the sequence has it, and the mean |W_PM| of the
cross-subnetwork entries at the end; per setting against ``off``: the
difference and Welch's t-test p.

    python benchmarks/supplementary.py [--settings off 0.002 0.05 0.5] [--seeds 5]
        [--runs runs/supplementary] [--scale S] [--json benchmarks/results/supplementary.json]

Runs are kept under ``--runs`` and reused on a rerun (finished ones are not
run again); the JSON is rewritten after every run.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from gollum.atomic import write_json
from gollum.envs.conditions import Condition
from gollum.experiments import continual as cl
from gollum.experiments.backends import machine, unordered
from gollum.experiments.presets import default_config
from gollum.learning.evaluate import Evaluations
from gollum.learning.loop import finish
from gollum.network.io import load
from gollum.runs import NETWORK

TARGET = Condition(slope_deg=10, frozen=("RF_CF",)).label
"""The condition the paper reports supplementary learning's +60 % on."""


def config(experiment: str, setting: str, seed: int, scale: float | None) -> Any:  # noqa: ANN401
    """The run (a RunConfig) of ``experiment`` with supplementary ``setting``
    (``off`` or a step size), every segment ``scale`` times as long."""
    if setting == "off":
        return default_config(experiment, "no-supplementary", seed, scale=scale)
    c = default_config(experiment, "none", seed, scale=scale)
    return replace(c, learner=c.learner.updated({"supplementary.lr": float(setting)}))


def one_run(job: tuple[str, str, int, str, float | None]) -> dict[str, Any]:
    """One run (kept under its folder); its frozen measures."""
    experiment, setting, seed, root, scale = job
    directory = Path(root) / experiment / setting / f"seed{seed}"
    t0 = time.perf_counter()
    if not (directory / NETWORK).exists():
        finish(config(experiment, setting, seed, scale), directory, progress=False)
    evaluations = Evaluations.load(directory)
    r = evaluations.matrix("reward")
    labels = [c.label for c in evaluations.conditions]
    net = load(directory / NETWORK)
    cross = ~net.structure.same_subnetwork()
    return {
        "experiment": experiment,
        "setting": setting,
        "seed": seed,
        "average_performance": cl.average_performance(r),
        "target": float(r[-1, labels.index(TARGET)]) if TARGET in labels else None,
        "cross_w_pm": float(np.abs(net.params.W_PM[cross]).mean()) if cross.any() else 0.0,
        "s": round(time.perf_counter() - t0, 1),
    }


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per experiment and setting: means, and the difference to ``off`` with Welch's p."""
    out: dict[str, Any] = {}
    for experiment in sorted({r["experiment"] for r in rows}):
        mine = [r for r in rows if r["experiment"] == experiment]
        block: dict[str, Any] = {}
        for setting in dict.fromkeys(r["setting"] for r in mine):
            runs = sorted((r for r in mine if r["setting"] == setting), key=lambda r: r["seed"])
            block[setting] = {
                key: float(np.mean([r[key] for r in runs]))
                for key in ("average_performance", "target", "cross_w_pm")
                if all(r[key] is not None for r in runs)
            }
            block[setting]["per_seed"] = {r["seed"]: r["average_performance"] for r in runs}
        off = [r["average_performance"] for r in mine if r["setting"] == "off"]
        for setting, values in block.items():
            on = list(values["per_seed"].values())
            if setting != "off" and len(on) > 1 and len(off) > 1:
                values["difference"] = float(np.mean(on) - np.mean(off))
                values["welch_p"] = float(stats.ttest_ind(on, off, equal_var=False).pvalue)
        out[experiment] = block
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--settings", nargs="+", default=["off", "0.002", "0.05", "0.5"])
    ap.add_argument("--experiments", nargs="+", default=["slopes-dysfunction", "terrains"])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--runs", type=Path, default=Path("runs/supplementary"))
    ap.add_argument("--scale", type=float, help="every segment this many times as long")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    jobs = [
        (e, s, seed, str(args.runs), args.scale)
        for e in args.experiments
        for s in args.settings
        for seed in range(args.seeds)
    ]
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for i, row in enumerate(unordered(one_run, jobs, args.workers), 1):
        rows.append(row)
        eta = (time.perf_counter() - t0) / i * (len(jobs) - i)
        print(
            f"[{i}/{len(jobs)}] {row['experiment']} {row['setting']} seed {row['seed']}: "
            f"average {row['average_performance']:.3f} ({row['s']} s, ETA {eta / 60:.0f} min)",
            flush=True,
        )
        if args.json:
            write_json(args.json, {"machine": machine(), "runs": rows, "summary": summarise(rows)})
    summary = summarise(rows)
    for experiment, block in summary.items():
        print(f"\n{experiment}")
        head = ("setting", "average", "10°+RF2", "|W_PM|", "Δ vs off", "p")
        print(" ".join(f"{h:>8}" for h in head))
        for setting, v in block.items():
            target = f"{v['target']:.3f}" if "target" in v else "-"
            diff = f"{v['difference']:+.3f}" if "difference" in v else ""
            p = f"{v['welch_p']:.3f}" if "welch_p" in v else ""
            print(
                f"{setting:>8} {v['average_performance']:8.3f} {target:>8} "
                f"{v['cross_w_pm']:8.4f} {diff:>9} {p:>6}"
            )


if __name__ == "__main__":
    main()
