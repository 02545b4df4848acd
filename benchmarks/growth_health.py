"""Growth health: rings that never stall, grown skills that are used, critics
that converge, supplementary learning that helps.

Four measurements (JSON keys in brackets):

- [``stalled_steps``, ``never_active``] the paper's three continual sequences
  (``slopes``, ``slopes-dysfunction``, ``terrains``), full method, ``--seeds``
  seeds: per run the total of the ``health/stalled_steps`` record (steps on
  which the leading C neuron had led for more than a ring period) and the
  final ``health/never_active`` (grown subnetworks that never led the ring);
  mean over seeds per experiment. Also ``growths`` (mean per run). With
  ``--runs`` the league's finished runs of the full method are read
  (``benchmarks/continual.py --runs``: the same settings and seeds).
- [``supplementary_synthetic``] the synthetic task whose optimum is reachable
  only through the cross-subnetwork W_PM (two skills; reward = −distance of M
  to the cycle skill 1 would draw if it borrowed skill 0's patterns with
  W_PM = 0.3 I), 400 episodes, 6 seeds, supplementary learning on vs off:
  mean reward of the last 10 episodes and a Welch t-test, with primary
  learning on (``on``, ``off``, ``p``) and frozen (``frozen``).
- [``critic_residual``] a one-basis critic fit to a target of 1 (b̂ = 1,
  4 episodes of 5 iterations at V's lr 2): final squared error ÷ initial;
  [``critic_residual_ring``] the same on a single ring's 240 steps of bases
  toward a smooth target, as excess error (L − L*) ÷ (L₀ − L*) over the
  least-squares optimum L*.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from gollum.atomic import write_json
from gollum.experiments.backends import machine, start_all, sweep_parser
from gollum.experiments.presets import default_config
from gollum.learning import critics
from gollum.learning.loop import finish
from gollum.learning.synthetic import FROZEN_PRIMARY, supplementary_task_reward
from gollum.network import GollumNetwork, OutputSpec
from gollum.runs import Records

SEQUENCES = ("slopes", "slopes-dysfunction", "terrains")


def one_run(args: tuple[str, int, Path | None]) -> dict[str, Any]:
    """One full-method run of a sequence; its health totals. Under ``runs``
    it is the league's run (``benchmarks/continual.py``'s layout, variant
    ``full``): reused when finished with these settings, else run there."""
    experiment, seed, runs = args
    config = default_config(experiment, "none", seed)
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp) if runs is None else runs / experiment / "full" / f"seed{seed}"
        finish(config, directory, progress=False)
        rec = Records.load(directory)
        stalled = rec.column("health/stalled_steps")
        never = rec.column("health/never_active")
        events = [g for g in rec.growth() if g[1] == "grow"]
    return {
        "experiment": experiment,
        "seed": seed,
        "stalled_steps": int(np.sum(stalled)),
        "never_active": int(never[-1]),
        "growths": len(events),
    }


def critic_residuals() -> tuple[float, float]:
    """One-basis and single-ring fits (see the module docstring)."""
    b, y, w = np.ones((25, 1)), np.ones(25), np.zeros(1)
    initial = float(np.mean((b @ w - y) ** 2))
    for _ in range(4):
        w = critics.descend(w, b, y, lr=2.0, iterations=5)
    one = float(np.mean((b @ w - y) ** 2)) / initial
    net = GollumNetwork(3, OutputSpec.uniform(2))
    net.reset()
    bases = []
    for _ in range(240):
        net.step(np.zeros(3))
        bases.append(net.B.copy())
    bn = np.array(bases) / np.array(bases).sum(axis=1, keepdims=True)
    y = np.sin(2 * np.pi * np.arange(240) / 11)
    best = np.linalg.lstsq(bn, y, rcond=None)[0]
    floor = float(np.mean((bn @ best - y) ** 2))
    w = np.zeros(4)
    initial = float(np.mean((bn @ w - y) ** 2))
    for _ in range(4):
        w = critics.descend(w, bn, y, lr=2.0, iterations=5)
    ring = (float(np.mean((bn @ w - y) ** 2)) - floor) / (initial - floor)
    return one, ring


def _synthetic(job: tuple[str, dict[str, Any], int]) -> float:
    """One seed of the synthetic supplementary task under one case."""
    _, overrides, seed = job
    return supplementary_task_reward(overrides, seed)


def main() -> None:
    parser = sweep_parser(__doc__, episodes=None)
    parser.add_argument(
        "--runs",
        type=Path,
        help="the league's runs (benchmarks/continual.py --runs): its finished full runs "
        "are read, not run again (default: each run in a temporary directory)",
    )
    args = parser.parse_args()
    jobs = [(e, s, args.runs) for e in SEQUENCES for s in range(args.seeds)]
    cases = {"on": ({}, True), "off": ({"supplementary.on": False}, True)}
    cases.update({"frozen_on": (FROZEN_PRIMARY, False)})
    cases["frozen_off"] = ({**FROZEN_PRIMARY, "supplementary.on": False}, False)
    runs = start_all(one_run, jobs, args.workers, args.backend, args.address).get()
    synth_jobs = [(name, o, s) for name, (o, _) in cases.items() for s in range(6)]
    rewards = start_all(_synthetic, synth_jobs, args.workers, args.backend, args.address).get()
    synth = {
        name: [r for (n, _, _), r in zip(synth_jobs, rewards, strict=True) if n == name]
        for name in cases
    }
    result: dict[str, Any] = {k: {} for k in ("stalled_steps", "never_active", "growths")}
    print(f"{'experiment':<20} {'stalled':>8} {'never':>6} {'growths':>8}   ({args.seeds} seeds)")
    for e in SEQUENCES:
        mine = [r for r in runs if r["experiment"] == e]
        for key in result:
            result[key][e] = float(np.mean([r[key] for r in mine]))
        print(
            f"{e:<20} {result['stalled_steps'][e]:8.1f} {result['never_active'][e]:6.1f} "
            f"{result['growths'][e]:8.1f}"
        )
    p = float(stats.ttest_ind(synth["on"], synth["off"], equal_var=False).pvalue)
    pf = float(stats.ttest_ind(synth["frozen_on"], synth["frozen_off"], equal_var=False).pvalue)
    result["supplementary_synthetic"] = {
        "on": float(np.mean(synth["on"])),
        "off": float(np.mean(synth["off"])),
        "p": p,
        "frozen": {
            "on": float(np.mean(synth["frozen_on"])),
            "off": float(np.mean(synth["frozen_off"])),
            "p": pf,
        },
        "seeds": 6,
    }
    s = result["supplementary_synthetic"]
    print(f"supplementary synthetic (6 seeds): on {s['on']:.4f} off {s['off']:.4f} p {p:.2g}")
    print(f"  primary frozen: on {s['frozen']['on']:.4f} off {s['frozen']['off']:.4f} p {pf:.2g}")
    one, ring = critic_residuals()
    result["critic_residual"], result["critic_residual_ring"] = one, ring
    print(f"critic residual: one basis {one:.2g}, single ring (excess) {ring:.2g}")
    result["seeds"] = args.seeds
    result["per_run"] = runs
    result["machine"] = machine()
    if args.json:
        write_json(args.json, result)


if __name__ == "__main__":
    main()
