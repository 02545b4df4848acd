"""Running experiments: run directories, seeds in parallel, aggregates.

A single run lives in ``runs/{experiment}__{variant}__{seed}__{time}/``
(config.json, records.csv, checkpoint.npz, network.npz, summary.json,
figures/, report.html). An experiment over several seeds gets a parent
directory ``runs/{experiment}__{variant}__{time}/`` holding the seeds' run
directories and the aggregate (``aggregate.json``, ``learning_curve.png``).
"""

from __future__ import annotations

import re
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import start_all
from gollum.experiments.presets import default_config
from gollum.experiments.report import REPORT, write_report
from gollum.experiments.summary import spread, summarise
from gollum.learning.loop import finish, refuse_other_settings
from gollum.learning.run_config import RunConfig, differences
from gollum.logs import NO_LOGS, Logs
from gollum.runs import NETWORK, Records, read_config
from gollum.viz.plots import learning_curves


def stamp() -> str:
    """The time part of run directory names."""
    return time.strftime("%Y%m%d-%H%M%S")


def run_dir_name(experiment: str, variant: str, seed: int, when: str, env_id: str) -> str:
    """``{experiment}__{robot}__{variant}__{seed}__{time}``, in ASCII
    (``learn__MORF-v0__flat_10deg__0__20261221-131500``)."""
    robot = env_id.rpartition("/")[2].rpartition(":")[2]
    return "__".join(ascii_name(x) for x in (experiment, robot, variant, str(seed), when))


def ascii_name(text: str) -> str:
    """``text`` for a file name: ° as ``deg``, spaces as ``_``, and any other
    character but letters, digits and ``.+-`` as ``-``."""
    text = text.replace("°", "deg").replace(" ", "_")
    return re.sub(r"[^A-Za-z0-9._+\-]", "-", text)


def run_one(
    config: RunConfig, directory: Path, progress: bool = True, logs: Logs = NO_LOGS
) -> Path:
    """Learn one run — or, in a directory that holds one, finish it: a
    finished run is left as it is, a started one resumes from its checkpoint
    — and write its summary, figures and report (and its records as
    TensorBoard scalars or a Weights & Biases run: :class:`gollum.logs.Logs`).
    A run is finished only with its report: one killed after ``network.npz``
    and before ``report.html`` gets its summary, figures and report now."""
    if (directory / NETWORK).exists():
        refuse_other_settings(config, directory)
        if not (directory / REPORT).exists():
            write_report(directory)
        return directory
    log = logs.open(directory, config.to_json())
    try:
        finish(config, directory, progress, log)
    finally:
        log.close()
    write_report(directory)
    return directory


Job = tuple[RunConfig, str, Logs]


def _worker(job: Job) -> str:
    config, directory, logs = job
    run_one(config, Path(directory), False, logs)
    return directory


def _watch(dirs: list[Path], total: int, pending: Any) -> None:  # noqa: ANN401
    """Progress over all seeds, from the records files as they grow."""
    from gollum.progress import bar as progress_bar

    with progress_bar(total) as bar:
        while not pending.ready():
            done = sum(_episodes_done(d) for d in dirs)
            bar.update(done - bar.n)
            pending.wait(1.0)
        bar.update(total - bar.n)


def _episodes_done(directory: Path) -> int:
    path = directory / "records.csv"
    if not path.exists():
        return 0
    with path.open() as f:
        return max(0, sum(1 for _ in f) - 1)


def run_experiment(
    experiment: str,
    ablation: str = "none",
    seeds: int = 1,
    workers: int = 1,
    root: str | Path = "runs",
    episodes: int | None = None,
    first_seed: int = 0,
    logs: Logs = NO_LOGS,
    backend: str = "local",
    address: str | None = None,
    out: str | Path | None = None,
    **config: Any,  # noqa: ANN401
) -> Path:
    """Run ``seeds`` seeds of an experiment variant; return its directory
    (the run directory for one seed, else the parent with the aggregate).

    ``backend``: ``local`` (a process pool of ``workers``) or ``ray`` (a local
    Ray with ``workers`` CPUs, or the cluster at ``address``); the runs are
    the same either way. ``out``: the experiment directory (default
    ``root/{experiment}__{ablation}__{time}``); given again after a stop, the
    sweep goes on: finished runs are kept, started ones resume from their
    checkpoints. ``logs``: TensorBoard / Weights & Biases for every run.
    """
    if seeds < 1 or workers < 1:
        raise ValueError("seeds and workers must be >= 1")
    when = Path(out).name.split("__")[-1] if out else stamp()
    configs = [
        default_config(experiment, ablation, s, episodes, **config)
        for s in range(first_seed, first_seed + seeds)
    ]
    root = Path(root)
    if seeds == 1 and backend == "local" and out is None:
        directory = root / run_dir_name(experiment, ablation, first_seed, when, configs[0].env_id)
        return run_one(configs[0], directory, True, logs)
    parent = Path(out) if out else root / f"{experiment}__{ablation}__{when}"
    dirs = [parent / run_dir_name(experiment, ablation, c.seed, when, c.env_id) for c in configs]
    jobs = [(c, str(d), logs) for c, d in zip(configs, dirs, strict=True)]
    pending = start_all(_worker, jobs, workers, backend, address)
    _watch(dirs, sum(c.schedule.episodes for c in configs), pending)
    pending.get()
    aggregate(parent)
    return parent


def seed_dirs(parent: str | Path) -> list[Path]:
    """The run directories below an experiment directory (or itself)."""
    parent = Path(parent)
    if (parent / "records.csv").exists():
        return [parent]
    return sorted(p for p in parent.iterdir() if (p / "records.csv").exists())


def report_folder(path: Path) -> Iterator[str]:
    """Reports of the run ``path``, or of every finished run below it (and
    their aggregate when they are seeds of one experiment); a line for each
    thing done or skipped."""
    runs = seed_dirs(path)
    if not runs:
        raise ValueError(f"{path} holds no run (no records.csv)")
    if runs == [path]:
        yield f"report: {write_report(path)}"
        return
    finished = [r for r in runs if (r / NETWORK).exists()]
    for r in sorted(set(runs) - set(finished)):
        yield f"skipped: {r} (not finished; `gollum resume {r}`)"
    for r in finished:
        yield f"report: {write_report(r)}"
    if len(finished) < 2:
        return
    configs = [read_config(r) for r in finished]
    changed = {k for c in configs[1:] for k in differences(configs[0], c)}
    differ = sorted(k for k in changed if k != "seed" and not k.startswith("software."))
    if differ:
        what = ", ".join(differ[:5])
        yield f"no aggregate: the runs are not seeds of one experiment ({what} differ)"
        return
    aggregate(path, finished)
    yield f"aggregate: {path / 'aggregate.json'}"


def aggregate(parent: str | Path, runs: list[Path] | None = None) -> dict[str, Any]:
    """Mean and min–max over seeds (``runs``, default: every run below
    ``parent``); writes ``aggregate.json`` and a figure."""
    parent = Path(parent)
    runs = seed_dirs(parent) if runs is None else runs
    summaries = [summarise(d) for d in runs]
    records = [Records.load(d) for d in runs]
    speed = np.array([r.column("learn/speed_cm_s") for r in records])
    reward = np.array([r.column("learn/reward") for r in records])
    result = {
        "seeds": [read_config(d)["seed"] for d in runs],
        "final_speed_cm_s": spread([s["final_speed_cm_s"] for s in summaries]),
        "final_reward": spread([s["final_reward"] for s in summaries]),
        "subnetworks": spread([s["subnetworks"] for s in summaries]),
        "runs": [d.name for d in runs],
    }
    write_json(parent / "aggregate.json", result)
    changes = records[0].changes()
    learning_curves({"speed": speed}, changes, parent / "learning_curve.png")
    learning_curves({"reward": reward}, changes, parent / "reward_curve.png", ylabel="reward")
    return result
