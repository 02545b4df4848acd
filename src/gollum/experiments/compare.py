"""GOLLUM against its baselines on the flat floor (paper Fig. rewardcomparesim).

Same seeds, same budget (episodes × 30 steps), flat floor, speed reward, the
same continual protocol (no simulation reset). Each (method, seed) is one job
in a process pool. Reported: speed per episode (cm/s, one episode ≈ one gait
cycle of the baselines' CPG) with min–max bands over seeds, and a table at
episodes 100 and 200 (mean of the 10 episodes before) with t-tests against
GOLLUM.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from gollum.atomic import write_json
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.backends import unordered
from gollum.experiments.methods import METHODS, method

MARKS = (100, 200)
WINDOW = 10


def announce(methods: list[str], episodes: int, workers: int) -> None:
    """Before long work: the expected CPU time and wall time, on stderr."""
    import sys

    minutes = sum(method(m).cpu_minutes for m in methods) * episodes / 200
    if minutes >= 5:
        print(
            f"{len(methods)} runs, about {minutes:.0f} CPU minutes "
            f"(≈ {minutes / max(workers, 1):.0f} min on {workers} workers); "
            "partial results are written after every run",
            file=sys.stderr,
            flush=True,
        )


def progress(results: Iterator[Any], total: int, label: Callable[[Any], str]) -> Iterator[Any]:
    """``results`` with a progress bar (time estimate included) and one line
    per finished run."""
    from tqdm import tqdm

    with tqdm(total=total, unit="run", dynamic_ncols=True) as bar:
        for r in results:
            bar.write(label(r))
            bar.update(1)
            yield r


def speeds(
    name: str,
    seed: int,
    episodes: int,
    save: Path | None = None,
    settings: dict[str, Any] | None = None,
    env_id: str = DEFAULT_ROBOT,
) -> list[float]:
    """Per-episode forward speed (cm/s) of one training run of the method
    ``name`` on ``env_id`` (:mod:`gollum.experiments.methods`).

    ``settings`` override the method's defaults (GOLLUM: LearnerConfig
    fields and ``network``, a NetworkConfig; CPG-RBF: ``sigma0``, ``h``;
    PPO/DroQ: their settings dicts). ``save`` is a folder that receives the
    trained controller (:func:`gollum.interpret.controllers.rollout` reads
    it back).
    """
    return method(name).train(seed, episodes, save, dict(settings or {}), env_id)


Job = tuple[str, int, int, "Path | None", dict[str, Any], str]
"""(method, seed, episodes, where to save the controller, settings, env id)."""


def run_job(args: Job) -> tuple[str, int, list[float]]:
    name, seed, episodes, save, settings, env_id = args
    return name, seed, speeds(name, seed, episodes, save, settings, env_id)


def controller_dir(root: Path, method: str, seed: int) -> Path:
    """Where the trained controller of (method, seed) is kept."""
    return root / f"{method}_seed{seed}"


def run_comparison(
    methods: tuple[str, ...],
    seeds: int | list[int],
    episodes: int,
    workers: int,
    out: Path,
    controllers: Path | None = None,
    settings: dict[str, dict[str, Any]] | None = None,
    backend: str = "local",
    address: str | None = None,
    env_id: str = DEFAULT_ROBOT,
) -> dict[str, Any]:
    """Run every (method, seed) on the robot ``env_id``; write ``out`` (JSON)
    and a figure beside it.

    ``seeds`` is a count (0…n−1) or a list; ``controllers`` (default: the
    folder ``<out stem>_controllers`` beside ``out``) receives every trained
    controller, for ``gollum interpret --compare --controllers``;
    ``settings`` (method → overrides, e.g. the ``chosen`` ones of
    :mod:`gollum.experiments.tuning`) are recorded in ``out``. With ``out``
    already holding finished seeds of other methods, those are kept.
    ``backend``/``address``: the local pool or Ray (:mod:`gollum.experiments.backends`).
    """
    settings = settings or {}
    for m in methods:
        method(m)  # a clear error for an unknown one
    seed_list = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    root = controllers or out.with_name(out.stem + "_controllers")
    slowest_first = sorted(methods, key=lambda m: -list(METHODS).index(m))
    jobs: list[Job] = [
        (m, s, episodes, controller_dir(root, m, s), settings.get(m, {}), env_id)
        for m in slowest_first
        for s in seed_list
    ]
    curves, kept = _previous(out, episodes, methods)
    settings = {**kept, **settings}
    result: dict[str, Any] = {}
    announce([j[0] for j in jobs], episodes, workers)
    done = unordered(run_job, jobs, workers, backend, address)
    for m, s, v in progress(
        done,
        len(jobs),
        lambda r: f"done: {r[0]} seed {r[1]}: {np.mean(r[2][-WINDOW:]):.2f} cm/s",
    ):
        curves[m][s] = v
        result = _write(curves, episodes, out, settings)  # partial results survive a stop
    return result


def _previous(
    out: Path, episodes: int, methods: tuple[str, ...]
) -> tuple[dict[str, dict[int, list[float]]], dict[str, dict[str, Any]]]:
    """Curves and settings of ``out``'s methods not rerun now (same budget),
    plus empty rows for those that are."""
    curves: dict[str, dict[int, list[float]]] = {m: {} for m in methods}
    kept: dict[str, dict[str, Any]] = {}
    if out.exists():
        old = json.loads(out.read_text())
        if old.get("episodes") == episodes and "curves" in old:
            for m, per_seed in old["curves"].items():
                if m not in methods:
                    curves[m] = {int(s): v for s, v in per_seed.items()}
                    kept[m] = old.get("settings", {}).get(m, {})
    return curves, kept


def _write(
    curves: dict[str, dict[int, list[float]]],
    episodes: int,
    out: Path,
    settings: dict[str, dict[str, Any]],
) -> dict[str, Any]:
    """Summarise the finished (method, seed) runs and write JSON and figure."""
    curves = dict(sorted(curves.items(), key=lambda kv: list(METHODS).index(kv[0])))  # colours
    arrays = {m: np.array([c[s] for s in sorted(c)]) for m, c in curves.items() if c}
    result = summarise(arrays, min(len(a) for a in arrays.values()), episodes)
    result["seeds_per_method"] = {m: sorted(c) for m, c in curves.items()}
    result["curves"] = {m: {str(s): c[s] for s in sorted(c)} for m, c in curves.items()}
    result["settings"] = {m: settings.get(m, {}) for m in curves}
    write_json(out, result)
    figure(arrays, out.with_suffix(".png"))
    return result


def marks(episodes: int) -> list[int]:
    """Episodes reported: 100 and 200 where reached, and the last one."""
    return sorted({m for m in MARKS if m <= episodes} | {episodes})


def summarise(arrays: dict[str, np.ndarray], seeds: int, episodes: int) -> dict[str, Any]:
    """speed_cm_s (method → episode → stats), t-tests vs GOLLUM."""
    table: dict[str, Any] = {}
    for m, a in arrays.items():
        table[m] = {}
        for mark in marks(episodes):
            w = a[:, mark - WINDOW : mark].mean(axis=1)
            table[m][str(mark)] = {
                "mean": float(w.mean()),
                "min": float(w.min()),
                "max": float(w.max()),
            }
    p: dict[str, Any] = {}
    if "gollum" in arrays:
        g = arrays["gollum"]
        for m, a in arrays.items():
            if m == "gollum":
                continue
            p[m] = {}
            for mark in marks(episodes):
                wg, wm = (x[:, mark - WINDOW : mark].mean(axis=1) for x in (g, a))
                enough = len(wg) > 1 and len(wm) > 1
                p[m][str(mark)] = float(stats.ttest_ind(wg, wm).pvalue) if enough else None
    return {
        "speed_cm_s": table,
        "p_vs_gollum": p,
        "seeds": seeds,
        "episodes": episodes,
        "window": WINDOW,
    }


def figure(arrays: dict[str, np.ndarray], path: Path) -> Path:
    """Speed per episode vs episodes, min–max bands over seeds."""
    from gollum.viz.plots import learning_curves

    return learning_curves(dict(arrays), [], path, ylabel="speed per gait cycle (cm/s)")
