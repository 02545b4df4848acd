"""Fair tuning: the same small grid-search budget for every method.

The paper tuned each method by grid search. Here every method gets the same
number of trials (each method's ``grid``, :mod:`gollum.experiments.methods`:
two settings × two values, its published or
default value and a larger one, the default trial included) on the same
tuning seeds — distinct from the comparison's seeds 0…n−1 — at the comparison's
budget. A trial's score is the mean forward speed of its last 10 episodes,
averaged over the tuning seeds; the best trial's settings are ``chosen``
and ``gollum compare --settings`` runs with them. Each trial also keeps the
mean power of those episodes (W), shown beside the score. ``env_id`` picks
the robot and with it the servo profile (``gollum/MORF-papersim-v0``).

Every finished (method, trial, seed) is written at once and skipped when the
same command runs again, so a stopped search resumes where it was (one
recorded before power was recorded runs again, its score kept until it is
replaced); searches run at once on one file (other methods, other seeds)
merge their runs into it under its lock (:func:`gollum.atomic.locked`). On
``backend="ray"`` the grid runs on Ray Tune (:func:`on_ray_tune`).
"""

from __future__ import annotations

import itertools
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import locked, write_json
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.backends import connect, machine, unordered
from gollum.experiments.compare import Job, announce, progress, run_job
from gollum.experiments.methods import Episodes, method
from gollum.experiments.summary import WINDOW, read_results, reading, refuse_other_budget

TUNING_SEEDS = (100, 101)


def trials(name: str) -> list[dict[str, Any]]:
    """The grid of the method ``name`` as a list of settings (the default first).

    A grid axis named by a tuple sets those settings together (one value
    tuple per point).
    """
    axes = [
        [dict(zip(k, v, strict=True)) if isinstance(k, tuple) else {k: v} for v in values]
        for k, values in method(name).grid.items()
    ]
    return [{k: v for part in point for k, v in part.items()} for point in itertools.product(*axes)]


def load_search(out: Path, episodes: int, env_id: str) -> dict[str, Any]:
    if out.exists():
        old = read_results(out)
        if old.get("episodes") == episodes and old.get("env_id", DEFAULT_ROBOT) == env_id:
            with reading(out):
                _check(old)
            return old
    return {"episodes": episodes, "window": WINDOW, "env_id": env_id, "methods": {}}


def tune(
    methods: tuple[str, ...],
    seeds: tuple[int, ...] = TUNING_SEEDS,
    episodes: int = 200,
    workers: int = 1,
    out: Path = Path("runs/tune_flat.json"),
    backend: str = "local",
    address: str | None = None,
    env_id: str = DEFAULT_ROBOT,
) -> dict[str, Any]:
    """Run the grid of every method on ``seeds`` on the robot ``env_id``;
    write ``out`` after each run (on the local pool or Ray:
    :mod:`gollum.experiments.backends`); a file ``out`` holding a search
    of another budget or robot is refused, never overwritten."""
    refuse_other_budget(out, episodes, env_id, DEFAULT_ROBOT)
    result = load_search(out, episodes, env_id)
    jobs: list[Job] = []
    for m in methods:
        entry = result["methods"].setdefault(m, {"trials": []})
        done = {json.dumps(t["settings"], sort_keys=True): t for t in entry["trials"]}
        entry["trials"] = [  # a changed grid drops the trials no longer in it
            done.get(json.dumps(t, sort_keys=True), {"settings": t, "last_speeds": {}})
            for t in trials(m)
        ]
        for t in entry["trials"]:
            jobs += [
                (m, s, episodes, None, t["settings"], env_id, None)
                for s in seeds
                if str(s) not in t["last_speeds"] or str(s) not in t.get("last_power_w", {})
            ]
    again = sum(str(j[1]) in _trial(result, j[0], j[4])["last_speeds"] for j in jobs)
    if again:
        print(f"running again {again} run(s) recorded without power", file=sys.stderr)
    announce([j[0] for j in jobs], episodes, workers)

    def take(done: Done) -> None:
        m, s, e, settings = done
        trial = _trial(result, m, settings)
        trial["last_speeds"][str(s)] = float(np.mean(e.speed_cm_s[-WINDOW:]))
        power = float(np.mean(e.power_w[-WINDOW:]))
        trial.setdefault("last_power_w", {})[str(s)] = power if np.isfinite(power) else None
        _update(result, seeds, out, episodes, env_id)

    if backend == "ray" and jobs:
        on_ray_tune(jobs, workers, address, take)
    else:
        finished = unordered(_tuning_job, jobs, workers, backend, address) if jobs else iter(())
        for done in progress(
            finished,
            len(jobs),
            lambda r: (
                f"done: {r[0]} {r[3]} seed {r[1]}: {np.mean(r[2].speed_cm_s[-WINDOW:]):.2f} cm/s"
            ),
        ):
            take(done)
    _update(result, seeds, out, episodes, env_id)
    return result


def _check(search: dict[str, Any]) -> None:
    """Read what :func:`tune`, :func:`_merge` and :func:`_score` read, so a
    file of another shape fails here (inside :func:`reading`)."""
    for entry in search["methods"].values():
        for t in entry["trials"]:
            dict(t["settings"]), dict(t["last_speeds"]), dict(t.get("last_power_w", {}))


def _trial(result: dict[str, Any], m: str, settings: dict[str, Any]) -> dict[str, Any]:
    """The trial of method ``m`` with ``settings``."""
    return next(t for t in result["methods"][m]["trials"] if t["settings"] == settings)


def _update(
    result: dict[str, Any], seeds: tuple[int, ...], out: Path, episodes: int, env_id: str
) -> None:
    """Write ``result`` to ``out`` with what other searches wrote there since
    (:func:`_merge`), under the file's lock."""
    with locked(out):
        _merge(result, load_search(out, episodes, env_id))
        _save(result, seeds, out)


def _merge(result: dict[str, Any], disk: dict[str, Any]) -> None:
    """Add to ``result`` what ``disk`` (the file as it is now) holds and it
    lacks: other methods, and the seeds other searches ran of its trials."""
    for m, entry in disk["methods"].items():
        if m not in result["methods"]:
            result["methods"][m] = entry
            continue
        others = {json.dumps(t["settings"], sort_keys=True): t for t in entry["trials"]}
        for t in result["methods"][m]["trials"]:
            other = others.get(json.dumps(t["settings"], sort_keys=True), {})
            for key in ("last_speeds", "last_power_w"):
                t[key] = {**other.get(key, {}), **t.get(key, {})}


def on_ray_tune(
    jobs: list[Job],
    workers: int,
    address: str | None,
    take: Callable[[Done], None],
) -> None:
    """The grid on Ray Tune: one trial per (method, settings, seed), a grid
    search over them (``tune.grid_search``), ``workers`` at a time (a local
    Ray, or the cluster at ``address``); each finished trial is handed to
    ``take`` at once, so the JSON is written as on the pool."""
    import tempfile

    connect(workers, address)
    from ray import tune as ray_tune

    def trainable(config: dict[str, Any]) -> None:
        m, s, e, settings = _tuning_job(config["job"])
        ray_tune.report(
            {
                "method": m,
                "seed": s,
                "speeds": e.speed_cm_s,
                "powers": e.power_w,
                "settings": settings,
            }
        )

    class Stream(ray_tune.Callback):
        def on_trial_result(
            self, iteration: int, trials: Any, trial: Any, result: Any, **info: Any
        ) -> None:  # noqa: ANN401
            e = Episodes(result["speeds"], result["powers"])
            take((result["method"], result["seed"], e, result["settings"]))

    with tempfile.TemporaryDirectory() as storage:
        tuner = ray_tune.Tuner(
            ray_tune.with_resources(trainable, {"cpu": 1}),
            param_space={"job": ray_tune.grid_search(jobs)},
            tune_config=ray_tune.TuneConfig(max_concurrent_trials=workers),
            run_config=ray_tune.RunConfig(
                storage_path=storage, name="gollum_tune", verbose=0, callbacks=[Stream()]
            ),
        )
        tuner.fit()


def _save(result: dict[str, Any], seeds: tuple[int, ...], out: Path) -> None:
    _score(result, seeds)
    result["machine"] = machine()
    write_json(out, result)


Done = tuple[str, int, Episodes, dict[str, Any]]
"""A finished tuning run: method, seed, its episodes, its settings."""


def _tuning_job(job: Job) -> Done:
    m, s, e = run_job(job)
    return m, s, e, job[4]


def _score(result: dict[str, Any], seeds: tuple[int, ...]) -> None:
    """Each trial's score (mean over the seeds run) and each method's best."""
    for entry in result["methods"].values():
        for t in entry["trials"]:
            done = [t["last_speeds"][str(s)] for s in seeds if str(s) in t["last_speeds"]]
            power = [t.get("last_power_w", {}).get(str(s)) for s in seeds]
            t["score"] = float(np.mean(done)) if done else None
            known = [p for p in power if p is not None]
            t["power_w"] = float(np.mean(known)) if known else None
            t["complete"] = len(done) == len(seeds)
        scored = [t for t in entry["trials"] if t["complete"]]
        entry["complete"] = len(scored) == len(entry["trials"])
        entry["chosen"] = max(scored, key=lambda t: t["score"])["settings"] if scored else None


def chosen_settings(path: Path) -> dict[str, dict[str, Any]]:
    """method → chosen settings of a tuning file (methods fully tuned only)."""
    result = read_results(path)
    with reading(path):
        return {m: dict(e["chosen"]) for m, e in result["methods"].items() if e.get("complete")}


def table(result: dict[str, Any]) -> str:
    """The trials of every method as text, the chosen one marked."""
    rows = [(m, e, t) for m, e in result["methods"].items() for t in e["trials"]]
    width = max([len(json.dumps(t["settings"])) for _, _, t in rows] + [8])
    lines = [f"{'method':8s} {'settings':{width}s} {'score (cm/s)':>12s} {'power (W)':>9s}"]
    for m, entry, t in rows:
        mark = " <- chosen" if t["settings"] == entry.get("chosen") else ""
        score = "-" if t.get("score") is None else f"{t['score']:.2f}"
        power = "-" if t.get("power_w") is None else f"{t['power_w']:.1f}"
        lines.append(f"{m:8s} {json.dumps(t['settings']):{width}s} {score:>12s} {power:>9s}{mark}")
    return "\n".join(lines)
