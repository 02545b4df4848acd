"""GOLLUM against its baselines on the flat floor (paper Fig. rewardcomparesim).

Same seeds, same budget (episodes × 30 steps), flat floor, speed reward, the
same continual protocol (no simulation reset). Each (method, seed) is one job
in a process pool. Reported: speed per episode (cm/s, one episode ≈ one gait
cycle of the baselines' CPG) with min–max bands over seeds, and a table at
episodes 100 and 200 (mean of the 10 episodes before) with t-tests against
GOLLUM; beside the speed, the energy at the last mark: the mean electrical
power of all motors (W) and the cost of transport CoT = P̄ / (m g v̄) (P̄, v̄
the means over seeds and the 10 episodes; m the robot's mass), the
dimensionless energy per weight and distance of Tucker (1975), "The energetic
cost of moving about", American Scientist 63(4).
"""

from __future__ import annotations

import inspect
import sys
from collections import defaultdict
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from gollum.atomic import locked, write_json
from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.experiments.backends import machine, unordered
from gollum.experiments.methods import METHODS, REFERENCE, Episodes, method
from gollum.experiments.summary import (
    WINDOW,
    at_marks,
    read_results,
    reading,
    refuse_other_budget,
)
from gollum.progress import bar as progress_bar
from gollum.rewards import cost_of_transport

MARKS = (100, 200)


def announce(methods: list[str], episodes: int, workers: int) -> None:
    """Before long work: the expected CPU time and wall time, on stderr."""
    minutes = sum(method(m).cpu_minutes for m in methods) * episodes / 200
    if minutes >= 5:
        print(
            f"{len(methods)} runs, about {minutes:.0f} CPU minutes "
            f"(≈ {minutes / max(workers, 1):.0f} min on {workers} "
            f"worker{'s' if workers != 1 else ''}); "
            "partial results are written after every run",
            file=sys.stderr,
            flush=True,
        )


def progress(results: Iterator[Any], total: int, label: Callable[[Any], str]) -> Iterator[Any]:
    """``results`` with a progress bar (time estimate included) and one line
    per finished run."""
    with progress_bar(total, unit="run") as bar:
        for r in results:
            bar.write(label(r))
            bar.update(1)
            yield r


def train(
    name: str,
    seed: int,
    episodes: int,
    save: Path | None = None,
    settings: dict[str, Any] | None = None,
    env_id: str = DEFAULT_ROBOT,
    log_dir: Path | None = None,
) -> Episodes:
    """Per-episode forward speed (cm/s) and power (W) of one training run of
    the method ``name`` on ``env_id`` (:mod:`gollum.experiments.methods`).

    ``settings`` override the method's defaults (GOLLUM: LearnerConfig
    fields and ``network``, a NetworkConfig; CPG-RBF: ``sigma0``, ``h``;
    PPO/DroQ: their settings dicts). ``save`` is a folder that receives the
    trained controller (:func:`gollum.experiments.methods.rollout` reads
    it back). ``log_dir`` receives TensorBoard logs: every method's speed and
    power per episode, and the method's own logs where its training takes a
    ``log_dir`` (PPO's and DroQ's SB3 logs).
    """
    m, settings = method(name), dict(settings or {})
    own_logs = log_dir and "log_dir" in inspect.signature(m.train).parameters  # PPO, DroQ
    e = m.train(
        seed, episodes, save, settings, env_id, **({"log_dir": log_dir} if own_logs else {})
    )
    if log_dir:
        from gollum.logs import TensorBoard

        run = {"method": name, "seed": seed, "env_id": env_id, "settings": settings}
        board = TensorBoard(log_dir, run)
        for i, (v, w) in enumerate(zip(e.speed_cm_s, e.power_w, strict=False)):
            board({"episode": i, "learn/speed_cm_s": v, "learn/power_w": w})
        board.close()
    return e


Job = tuple[str, int, int, "Path | None", dict[str, Any], str, "Path | None"]
"""(method, seed, episodes, where to save the controller, settings, env id,
where to write TensorBoard logs)."""


def run_job(args: Job) -> tuple[str, int, Episodes]:
    name, seed, episodes, save, settings, env_id, log_dir = args
    return name, seed, train(name, seed, episodes, save, settings, env_id, log_dir)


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
    rerun: bool = False,
    tensorboard: Path | None = None,
) -> dict[str, Any]:
    """Run every (method, seed) on the robot ``env_id``; write ``out`` (JSON)
    and a figure beside it after each run.

    ``seeds`` is a count (0…n−1) or a list; ``controllers`` (default: the
    folder ``<out stem>_controllers`` beside ``out``) receives every trained
    controller, for ``gollum interpret --compare --controllers``;
    ``settings`` (method → overrides, e.g. the ``chosen`` ones of
    :mod:`gollum.experiments.tuning`) are recorded in ``out``. A stopped
    comparison resumes: the seeds ``out`` already holds for the same robot,
    budget and settings are kept and not run again (``rerun`` runs them
    anew), and so are other methods' seeds; a kept run recorded without its
    power curve (written before power was recorded) is run again, and kept
    in ``out`` until its new run replaces it. Several comparisons may write
    one ``out`` at once (other methods, or other seeds of one method at the
    same settings): each finished run is merged into the file as it is then,
    under its lock (:func:`gollum.atomic.locked`).
    ``backend``/``address``: the local pool or Ray (:mod:`gollum.experiments.backends`);
    ``tensorboard``: a folder receiving each run's TensorBoard logs in
    ``<method>_seed<seed>/`` (:func:`train`).
    """
    settings = settings or {}
    for m in methods:
        method(m)  # a clear error for an unknown one
    refuse_other_budget(out, episodes, env_id, DEFAULT_ROBOT)
    seed_list = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    root = controllers or out.with_name(out.stem + "_controllers")
    runs, kept = previous_runs(out, episodes, env_id)
    anew = {m for m in methods if rerun or kept.get(m, {}) != settings.get(m, {})}
    for m in anew:
        runs[m] = {}
    settings = {**kept, **settings}
    slowest_first = sorted(methods, key=lambda m: -list(METHODS).index(m))
    todo = {
        m: [s for s in seed_list if s not in runs[m] or not runs[m][s].power_w] for m in methods
    }
    jobs: list[Job] = [
        (
            m,
            s,
            episodes,
            controller_dir(root, m, s),
            settings.get(m, {}),
            env_id,
            controller_dir(tensorboard, m, s) if tensorboard else None,
        )
        for m in slowest_first
        for s in todo[m]
    ]
    kept_runs = sum(len(seed_list) - len(todo[m]) for m in methods)
    without_power = sum(s in runs[m] for m in methods for s in todo[m])
    if kept_runs:
        print(
            f"kept {kept_runs} finished run(s) from {out} (--rerun runs them again)",
            file=sys.stderr,
        )
    if without_power:
        print(f"running again {without_power} run(s) recorded without power", file=sys.stderr)
    mass = getattr(make_env(env_id).unwrapped, "mass", None)  # None: no cost of transport
    fresh: Runs = {m: {} for m in methods}
    result: dict[str, Any] = {}
    announce([j[0] for j in jobs], episodes, workers)
    done = unordered(run_job, jobs, workers, backend, address)
    for m, s, e in progress(
        done,
        len(jobs),
        lambda r: f"done: {r[0]} seed {r[1]}: {np.mean(r[2].speed_cm_s[-WINDOW:]):.2f} cm/s",
    ):
        fresh[m][s] = e
        result = _update(out, fresh, anew, settings, episodes, mass, env_id)  # survives a stop
        anew = set()  # the first write replaced their old rows
    return result or _update(out, fresh, anew, settings, episodes, mass, env_id)


def _update(
    out: Path,
    fresh: Runs,
    anew: set[str],
    settings: dict[str, dict[str, Any]],
    episodes: int,
    mass: float | None,
    env_id: str,
) -> dict[str, Any]:
    """Merge this comparison's ``fresh`` runs into ``out`` as it is now
    (what other processes wrote since is kept; the rows of the methods in
    ``anew``, started again or at other settings, are replaced), under the
    file's lock; write it and return its summary."""
    with locked(out):
        runs, kept = previous_runs(out, episodes, env_id)
        for m in anew:
            runs[m] = {}
        for m, per_seed in fresh.items():
            runs[m].update(per_seed)
        mine = {m: settings.get(m, {}) for m in fresh}
        return _write(runs, episodes, out, {**kept, **mine}, mass, env_id)


Runs = dict[str, dict[int, Episodes]]
"""method → seed → its run."""


def previous_runs(out: Path, episodes: int, env_id: str) -> tuple[Runs, dict[str, dict[str, Any]]]:
    """Runs and settings of ``out`` of the same budget and robot, every
    method (empty rows for the others); a run written before power was
    recorded keeps an empty power curve."""
    runs: Runs = defaultdict(dict)
    kept: dict[str, dict[str, Any]] = {}
    if out.exists():
        old = read_results(out)
        same = (old.get("episodes"), old.get("env_id", DEFAULT_ROBOT)) == (episodes, env_id)
        with reading(out):
            if same and "curves" in old:
                power = old.get("power_curves", {})
                for m, per_seed in old["curves"].items():
                    runs[m] = {
                        int(s): Episodes([float(x) for x in v], power.get(m, {}).get(s, []))
                        for s, v in per_seed.items()
                    }
                    kept[m] = dict(old.get("settings", {}).get(m, {}))
    return runs, kept


def _write(
    runs: Runs,
    episodes: int,
    out: Path,
    settings: dict[str, dict[str, Any]],
    mass: float | None,
    env_id: str,
) -> dict[str, Any]:
    """Summarise the finished (method, seed) runs and write JSON and figure."""
    runs = dict(
        sorted(((m, r) for m, r in runs.items() if r), key=lambda kv: list(METHODS).index(kv[0]))
    )
    speed = {m: np.array([r[s].speed_cm_s for s in sorted(r)]) for m, r in runs.items() if r}
    power = {
        m: np.array([r[s].power_w for s in sorted(r)])
        for m, r in runs.items()
        if mass and r and all(e.power_w and np.isfinite(e.power_w).all() for e in r.values())
    }
    result = summarise(speed, min(len(a) for a in speed.values()), episodes)
    result.update(energy(speed, power, float(mass or 0.0), episodes))
    result["seeds_per_method"] = {m: sorted(r) for m, r in runs.items()}
    result["curves"] = {m: {str(s): r[s].speed_cm_s for s in sorted(r)} for m, r in runs.items()}
    result["power_curves"] = {  # every recorded curve, so a stopped power rerun resumes
        m: {str(s): r[s].power_w for s in sorted(r) if r[s].power_w} for m, r in runs.items()
    }
    result["settings"] = {m: settings.get(m, {}) for m in runs}
    result["env_id"] = env_id
    result["machine"] = machine()
    write_json(out, result)
    figure(speed, power, float(mass or 0.0), episodes, out.with_suffix(".png"))
    return result


def _last_window(a: np.ndarray, episodes: int) -> np.ndarray:
    """Each seed's mean over the 10 episodes before the last mark."""
    mark = marks(episodes)[-1]
    return a[:, mark - WINDOW : mark].mean(axis=1)


def energy(
    speed: dict[str, np.ndarray], power: dict[str, np.ndarray], mass: float, episodes: int
) -> dict[str, Any]:
    """``power_w`` (method → P̄, W) and ``cot`` (method → P̄ / (m g v̄), None
    for a method that does not walk forward) at the last mark, and ``mass_kg``."""
    p = {m: float(_last_window(a, episodes).mean()) for m, a in power.items()}
    v = {m: float(_last_window(speed[m], episodes).mean()) / 100.0 for m in power}
    cot = {m: cost_of_transport(mass, v[m], p[m]) for m in power}
    return {"power_w": p, "cot": cot, "mass_kg": mass or None}


def marks(episodes: int) -> list[int]:
    """Episodes reported: 100 and 200 where reached, and the last one."""
    return sorted({m for m in MARKS if m <= episodes} | {episodes})


def summarise(arrays: dict[str, np.ndarray], seeds: int, episodes: int) -> dict[str, Any]:
    """speed_cm_s (method → episode → stats), t-tests vs GOLLUM."""
    table = {m: at_marks(a, marks(episodes)) for m, a in arrays.items()}
    p: dict[str, Any] = {}
    if REFERENCE in arrays:
        g = arrays[REFERENCE]
        for m, a in arrays.items():
            if m == REFERENCE:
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


def table(result: dict[str, Any]) -> str:
    """The comparison as text: speed at the marks (mean [min, max] over
    seeds), t-test p against GOLLUM at the last, power and CoT there."""
    keys = [str(k) for k in marks(result["episodes"])]
    head = " ".join(f"{'ep ' + k + ' (cm/s)':>22s}" for k in keys)
    lines = [f"{'method':10s} {head} {'p':>8s} {'power (W)':>9s} {'CoT':>6s}"]
    for m, row in result["speed_cm_s"].items():
        cells = [f"{row[k]['mean']:.2f} [{row[k]['min']:.1f}, {row[k]['max']:.1f}]" for k in keys]
        p = result["p_vs_gollum"].get(m, {}).get(keys[-1])
        power, cot = result.get("power_w", {}).get(m), result.get("cot", {}).get(m)
        lines.append(
            f"{m:10s} "
            + " ".join(f"{c:>22s}" for c in cells)
            + f" {'—' if p is None else f'{p:.2g}':>8s}"
            + f" {'—' if power is None else f'{power:.1f}':>9s}"
            + f" {'—' if cot is None else f'{cot:.2f}':>6s}"
        )
    return "\n".join(lines)


def figure(
    speed: dict[str, np.ndarray],
    power: dict[str, np.ndarray],
    mass: float,
    episodes: int,
    path: Path,
) -> Path:
    """Speed per episode vs episodes (min–max bands over seeds), and each
    seed's speed against its cost of transport at the last mark (seeds that
    walk forward)."""
    from gollum.viz.plots import comparison_figure

    scatter = {}
    for m, a in power.items():
        v, p = _last_window(speed[m], episodes), _last_window(a, episodes)
        cot = [cost_of_transport(mass, vi / 100.0, pi) for vi, pi in zip(v, p, strict=True)]
        forward = np.array([c is not None for c in cot], dtype=bool)
        scatter[m] = (v[forward], np.array([c for c in cot if c is not None]))
    return comparison_figure(speed, scatter, path)
