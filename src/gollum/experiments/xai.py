"""``gollum interpret --compare``: the XAI metrics of GOLLUM, CPG-RBF + PI^BB,
DNN + PPO and DNN + DroQ over seeds (paper Fig. interpretation d–g), with
t-tests against GOLLUM.

The controllers are the ones ``gollum compare`` saves (one folder per
method and seed); any that is missing is trained here first (200 flat
episodes by default), so ``--methods gollum,cpg-rbf`` works from nothing.
Each is trained and rolled out on one robot, ``env_id`` (the servo
profile with it: ``gollum/MORF-papersim-v0`` for a paper-sim comparison's
controllers). Rerunning some methods into an existing ``xai_compare.json``
(same seeds, budget and robot) keeps the metrics of the others, so one
retrained controller kind does not cost the rest again.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from scipy import stats

from gollum.atomic import write_figure, write_json
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.compare import announce, controller_dir, progress, train
from gollum.experiments.methods import METHODS, REFERENCE, method, rollout
from gollum.experiments.summary import read_results, reading
from gollum.interpret.metrics import as_dict, evaluate

FIELDS = ("sparsity", "tree_depth", "tree_nodes", "fidelity_mse", "fidelity_r2")


def ensure_controller(
    name: str, seed: int, episodes: int, root: Path, env_id: str = DEFAULT_ROBOT
) -> Path:
    """The folder of (method ``name``, seed) under ``root``, trained first on
    ``env_id`` if missing."""
    folder = controller_dir(root, name, seed)
    if not (folder / METHODS[name].controller).exists():
        print(f"training {name} seed {seed} ({episodes} episodes)", flush=True)
        train(name, seed, episodes, save=folder, env_id=env_id)
    return folder


def _metrics(name: str, seed: int, episodes: int, root: Path, env_id: str) -> dict[str, float]:
    """The XAI metrics of one controller on ``env_id`` (trained first if missing)."""
    folder = ensure_controller(name, seed, episodes, root, env_id)
    return as_dict(evaluate(rollout(name, folder, env_id)))


def compare(
    seeds: int,
    episodes: int,
    out: Path,
    controllers: Path | None = None,
    methods: tuple[str, ...] = tuple(METHODS),
    env_id: str = DEFAULT_ROBOT,
) -> dict:
    """Metrics per method over seeds 0…n−1 on the robot ``env_id``, t-tests
    GOLLUM vs each; JSON + figure.

    Methods of an earlier ``out/xai_compare.json`` with the same seeds,
    episodes and robot that are not in ``methods`` are kept with their
    controllers.
    """
    for m in methods:
        method(m)  # a clear error for an unknown one
    root = controllers or out / "controllers"
    kept, sources = _previous(out / "xai_compare.json", seeds, episodes, methods, env_id)
    if REFERENCE not in methods and METHODS[REFERENCE].display not in kept:
        raise ValueError(f"the comparison is against GOLLUM: include {REFERENCE!r} in methods")
    jobs = [(m, s) for m in methods for s in range(seeds)]
    missing = [
        m for m, s in jobs if not (controller_dir(root, m, s) / METHODS[m].controller).exists()
    ]
    announce(missing, episodes, 1)  # missing controllers are trained here, one at a time
    results = progress(
        ((m, s, _metrics(m, s, episodes, root, env_id)) for m, s in jobs),
        len(jobs),
        lambda r: (
            f"{METHODS[r[0]].display} seed {r[1]}: "
            + ", ".join(f"{k} {v:.4g}" for k, v in r[2].items())
        ),
    )
    measured: dict = {}
    for m, _, metrics in results:
        measured.setdefault(METHODS[m].display, {f: [] for f in FIELDS})
        for f in FIELDS:
            measured[METHODS[m].display][f].append(metrics[f])
        sources[METHODS[m].display] = str(root)
    order = [m.display for m in METHODS.values()]
    both = {**kept, **measured}
    table = {n: both[n] for n in order if n in both}
    tests: dict[str, dict[str, float]] = {}
    reference = METHODS[REFERENCE].display
    for name in (n for n in table if n != reference):
        tests[name] = {}
        for f in FIELDS:
            a, b = table[reference][f], table[name][f]
            tests[name][f] = _ttest(a, b)
    result = {
        "seeds": seeds,
        "episodes": episodes,
        "env_id": env_id,
        "controllers": {n: sources[n] for n in table},
        "metrics": table,
        "p_vs_gollum": tests,
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "xai_compare.json", result)
    _figure(table, out / "xai_compare.png")
    return result


def _previous(
    path: Path, seeds: int, episodes: int, methods: tuple[str, ...], env_id: str
) -> tuple[dict, dict[str, str]]:
    """Metrics and controller folders of ``path``'s methods not rerun now; a
    file of other seeds, budget or robot is refused (its metrics would be
    dropped)."""
    if not path.exists():
        return {}, {}
    old = read_results(path)
    held = (old.get("seeds"), old.get("episodes"), old.get("env_id", DEFAULT_ROBOT))
    if held != (seeds, episodes, env_id):
        raise ValueError(
            f"{path} holds the XAI metrics of {held[0]} seed(s) of {held[1]} episodes on "
            f"{held[2]}; writing {seeds} of {episodes} on {env_id} there would drop them: "
            "give another --out (or move it away)"
        )
    rerun = {METHODS[m].display for m in methods}
    with reading(path):
        folders = old.get("controllers", {})
        kept = {n: v for n, v in old["metrics"].items() if n not in rerun}
        return kept, {n: folders[n] if isinstance(folders, dict) else folders for n in kept}


def _ttest(a: list[float], b: list[float]) -> float:
    """Two-sided t-test p; NaN where it is undefined (n < 2, no variance)."""
    if min(len(a), len(b)) < 2 or np.ptp(a + b) == 0:
        return float("nan")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # near-constant samples
        return float(stats.ttest_ind(a, b).pvalue)


def _figure(table: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(FIELDS), figsize=(15, 3))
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
        ax.tick_params(axis="x", labelrotation=30, labelsize=8)
    fig.tight_layout()
    write_figure(fig, path)
    plt.close(fig)
    return path
