"""``gollum interpret --compare``: the XAI metrics of GOLLUM and CPG-RBF over seeds
(paper Fig. interpretation d–g), with t-tests. DNN + PPO / DroQ controllers
join the comparison once their trained policies are saved by the baselines
runner (see docs/interpretability.md)."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
from scipy import stats

from gollum.baselines.cpg_rbf_pibb import train as train_cpg_rbf
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.morf.env import MorfEnv
from gollum.interpret.metrics import as_dict, cpg_rbf_rollout, evaluate, gollum_rollout
from gollum.learning.loop import RunConfig, learn

FIELDS = ("sparsity", "tree_depth", "tree_nodes", "fidelity_mse")


def metrics_for_seed(seed: int, episodes: int) -> dict[str, dict[str, float]]:
    """Train both controllers on the flat floor; their metrics."""
    with tempfile.TemporaryDirectory() as tmp:
        learn(RunConfig(Schedule.constant(Condition(), episodes), seed=seed), tmp, progress=False)
        gollum = as_dict(evaluate(gollum_rollout(str(Path(tmp) / "network.npz"))))
    weights = train_cpg_rbf(MorfEnv(), episodes, seed)["controller"].weights
    return {"GOLLUM": gollum, "CPG-RBF": as_dict(evaluate(cpg_rbf_rollout(weights)))}


def compare(seeds: int, episodes: int, out: Path) -> dict:
    """Metrics per method over seeds, t-tests GOLLUM vs each; JSON + figure."""
    runs = [metrics_for_seed(s, episodes) for s in range(seeds)]
    methods = list(runs[0])
    table: dict = {m: {f: [r[m][f] for r in runs] for f in FIELDS} for m in methods}
    tests: dict[str, dict[str, float]] = {}
    for m in methods[1:]:
        tests[m] = {}
        for f in FIELDS:
            a, b = table["GOLLUM"][f], table[m][f]
            tests[m][f] = float(stats.ttest_ind(a, b).pvalue) if seeds > 1 else float("nan")
    result = {"seeds": seeds, "episodes": episodes, "metrics": table, "p_vs_gollum": tests}
    out.mkdir(parents=True, exist_ok=True)
    (out / "xai_compare.json").write_text(json.dumps(result, indent=2) + "\n")
    _figure(table, out / "xai_compare.png")
    return result


def _figure(table: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(FIELDS), figsize=(12, 3))
    for ax, f in zip(axes, FIELDS, strict=True):
        names = list(table)
        values = [np.asarray(table[m][f]) for m in names]
        ax.bar(
            names,
            [v.mean() for v in values],
            yerr=[[v.mean() - v.min() for v in values], [v.max() - v.mean() for v in values]],
            color=["tab:blue", "tab:orange", "tab:green", "tab:red"][: len(names)],
            capsize=4,
        )
        ax.set_title(f, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
