"""The online loop: episodes back to back, records, checkpoints, exact resume.

``learn`` runs a schedule of conditions on one environment without ever
resetting the simulation (the paper's protocol): the env is reset once at the
start, the network warms up once, and each episode of ``steps_per_episode``
control steps ends with the learner's update. Every episode appends one row
to ``records.csv`` and atomically rewrites ``checkpoint.npz`` (network,
learner, replay, RNG, env state; written from a background thread while the
next episode runs, :class:`gollum.learning.checkpoints.CheckpointWriter`), so ``resume(run_dir)``
continues a killed run and produces the same records as an uninterrupted
one. The run directory
itself (its files, their validation and the lock a run holds while it
writes) is :mod:`gollum.runs`.
"""

from __future__ import annotations

import copy
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_npz
from gollum.envs import feedback_names, make_env
from gollum.envs.conditions import Condition
from gollum.envs.contract import Robot, has, is_robot, optional
from gollum.learning.checkpoints import CheckpointWriter
from gollum.learning.evaluate import (
    EVALUATION,
    Evaluations,
    distinct_conditions,
    evaluate_segment,
    segment_ends,
)
from gollum.learning.learner import GollumLearner
from gollum.learning.run_config import RunConfig, differences
from gollum.network import GollumNetwork
from gollum.network.io import network_from_arrays, save
from gollum.progress import bar as progress_bar
from gollum.rewards import reward, total_power
from gollum.runs import (
    CHECKPOINT,
    CONFIG,
    NETWORK,
    RECORDS,
    RunError,
    RunLock,
    append_record,
    keep_records,
    read_checkpoint,
    read_config,
    remove_stale_temporaries,
    write_config,
)

CHECKPOINT_KEYS = ("env/meta", "obs", "learner/episode", "learner/rng")
"""Arrays a checkpoint must hold to be resumed (the network's are checked on load)."""


@dataclass
class Run:
    """A run in progress: env, network, learner, last observation, its
    frozen evaluations so far, and the lock on its directory (held until
    :meth:`close` or the process ends)."""

    config: RunConfig
    directory: Path
    env: Any
    learner: GollumLearner
    obs: np.ndarray
    lock: RunLock
    evaluations: Evaluations
    held: bool = False
    """The robot executes a :meth:`hold` that the next episode settles."""

    @property
    def episode(self) -> int:
        """Episodes done."""
        return self.learner.episode

    def close(self) -> None:
        """Release the run directory (another process may then resume it)."""
        self.lock.release()


def _make_env(config: RunConfig) -> Any:
    return make_env(config.env_id, config.schedule.at(0), config.schedule.commanded)


def start(config: RunConfig, directory: str | Path, network: GollumNetwork | None = None) -> Run:
    """A new run in ``directory`` (created; must not hold a run already).

    ``network`` (copied) continues a trained controller, e.g. the flat-floor
    gait on a new condition; by default a fresh one-ring network sized from
    the env: its observation and its ``output_spec`` (joints, gains,
    standing posture, limits). The env, network and learner are made first:
    a configuration they refuse leaves no directory behind.
    """
    directory = Path(directory)
    env, obs, learner = _fresh(config, network)
    lock = RunLock(directory).acquire()
    try:
        if (directory / CHECKPOINT).exists():
            raise FileExistsError(
                f"{directory} already holds a run; continue it with `gollum resume {directory}`"
            )
        remove_stale_temporaries(directory)
        write_config(directory, config.to_json() | _derived(env))
        (directory / RECORDS).unlink(missing_ok=True)
        (directory / EVALUATION).unlink(missing_ok=True)
        return Run(config, directory, env, learner, obs, lock, Evaluations.empty(config.schedule))
    except BaseException:
        lock.release()
        raise


def _fresh(
    config: RunConfig, network: GollumNetwork | None
) -> tuple[Any, np.ndarray, GollumLearner]:
    """The env (reset), its first observation and the learner of a new run."""
    env = _make_env(config)
    obs, _ = env.reset(seed=config.seed)
    if network is None:
        net = GollumNetwork(len(obs), _output_spec(env, config.env_id), config.network)
    elif network.n_feedback != len(obs):
        raise ValueError(
            f"the network takes {network.n_feedback} feedback signals, the env {len(obs)}"
        )
    else:
        net = copy.deepcopy(network)
    learner = _learner(env, net, config)
    net.reset(obs)
    return env, obs, learner


def _learner(env: Robot, net: GollumNetwork, config: RunConfig) -> GollumLearner:
    """The run's learner, with the env's feedback names, leg groups and
    fastest gait (the env contract's optional ``observation_structure``,
    ``gait``, ``sides`` and ``shortest_cycle``)."""
    names = feedback_names(optional(env, "observation_structure", {}) or {}, net.n_feedback)
    gait, sides = optional(env, "gait"), optional(env, "sides")
    cycle = optional(env, "shortest_cycle")
    return GollumLearner(net, config.learner, config.seed, names or None, gait, sides, cycle)


def _derived(env: Robot) -> dict[str, Any]:
    """What the env's adapter derived from the body (``body`` in config.json,
    not read back), where it says (:attr:`gollum.envs.body.Body.derived`)."""
    derived = optional(env, "derived")
    return {} if derived is None else {"body": derived}


def _output_spec(env: Any, env_id: str) -> Any:  # noqa: ANN401
    """The motor layer's spec from the env (the env contract, docs/robots.md)."""
    if not is_robot(env):
        raise ValueError(
            f"{env_id} has no output_spec (joints, gains, standing posture, limits) and is not a "
            "MuJoCo body GOLLUM's adapter can drive; see docs/robots.md for what a robot env "
            "must provide"
        )
    return env.output_spec


EVENTS = {
    "fell": "env/falls",
    "carried_back": "env/carried_back",
    "sunk": "env/sunk",
    "implausible": "env/implausible",
}
"""The optional per-step events of a robot's ``info`` (docs/robots.md) → the
record of how many steps of the episode had them; an implausible step's
episode is learned from for nothing."""


def run_episode(run: Run) -> dict[str, Any]:
    """One episode: condition, explore, act, learn; returns its record. A
    robot in real time that can ``hold`` (docs/robots.md) is sent its last
    targets again once the episode's steps are done, so the update, the
    record and the checkpoint run while it executes them, and no command
    waits for learning; the next episode starts from that hold's answer."""
    e = run.episode
    condition = run.config.schedule.at(e)
    if condition != optional(run.env, "condition", Condition()):
        run.env.set_condition(condition)
    tasks = distinct_conditions(run.config.schedule)
    left = next(end for end in segment_ends(run.config.schedule) if end > e) - e
    run.learner.set_task(tasks.index(condition), len(tasks), left)
    t0 = time.perf_counter()
    learner, cfg = run.learner, run.config.learner
    if run.held:
        run.obs, run.held = run.env.settle(), False
    learner.begin_episode(run.obs)
    speeds, powers, activity, links = [], [], [], []
    events = dict.fromkeys(EVENTS, 0)
    for _ in range(cfg.steps_per_episode):
        q = learner.act(run.obs)
        if run.config.record_activity:
            activity.append(learner.net.signals)
        run.obs, _, _, _, info = run.env.step(q)
        learner.reward(reward(cfg.reward, info), fresh=not info.get("stale", False))
        if "age_s" in info:
            links.append(info)
        speeds.append(info["velocity"])
        powers.append(total_power(info))
        for event in events:
            events[event] += info.get(event, False)
    if has(run.env, "hold"):  # a robot in real time keeps its rhythm while we learn
        run.env.hold()
        run.held = True
    record = {
        "episode": e,
        "condition": condition.label,
        **condition.record(),
        "learn/speed_cm_s": 100.0 * float(np.mean(speeds)),
        "learn/power_w": float(np.mean(powers)),
    }
    if activity:
        arrays = {k: np.array([a[k] for a in activity]) for k in activity[0]}
        write_npz(run.directory / "activity" / f"episode_{e:05d}.npz", arrays, compressed=True)
    record.update(learner.end_episode(learn=not events["implausible"]))
    record.update({EVENTS[event]: n for event, n in events.items()})
    record.update(link_record(links))
    record["time/episode_s"] = time.perf_counter() - t0
    return record


def link_record(infos: list[dict[str, Any]]) -> dict[str, float]:
    """A robot link's episode (the steps of an env reporting ``age_s``, as
    over ROS; nothing otherwise): the feedback's mean and largest age when
    its command left (ms), the steps whose age passed the link's bound
    (``stale``: they trained no skill) and the readings that arrived older
    than one already received (dropped)."""
    if not infos:
        return {}
    ages = 1000.0 * np.array([i["age_s"] for i in infos])
    return {
        "ros/age_ms": float(ages.mean()),
        "ros/age_max_ms": float(ages.max()),
        "ros/stale_steps": sum(bool(i["stale"]) for i in infos),
        "ros/readings_dropped": sum(int(i["readings_dropped"]) for i in infos),
    }


def reopen(directory: str | Path) -> Run:
    """The run in ``directory`` as of its last checkpoint (locked; a
    :class:`gollum.runs.RunError` saying what is wrong if it cannot be)."""
    directory = Path(directory)
    if not directory.is_dir():
        raise RunError(f"{directory}: no such run directory")
    lock = RunLock(directory).acquire()
    try:
        remove_stale_temporaries(directory)
        return _restore(directory, lock)
    except BaseException:
        lock.release()
        raise


def _restore(directory: Path, lock: RunLock) -> Run:
    fix = "fix it or start a new run"
    try:
        config = RunConfig.from_json(read_config(directory))
    except RunError:
        raise
    except ValueError as e:
        raise RunError(f"{directory / CONFIG}: {e}; {fix}") from None
    try:
        env = _make_env(config)
        env.reset(seed=config.seed)
    except Exception as e:  # noqa: BLE001 - an env id or condition it cannot make
        raise RunError(f"{directory / CONFIG}: cannot make its env ({e}); {fix}") from None
    a = read_checkpoint(directory, CHECKPOINT_KEYS)
    path = directory / CHECKPOINT
    try:
        meta = json.loads(str(a["env/meta"]))
        arrays = {k[4:]: v for k, v in a.items() if k.startswith("env/") and k != "env/meta"}
        env.set_state_from({**arrays, **meta})
        net = network_from_arrays({k[4:]: v for k, v in a.items() if k.startswith("net/")})
        learner = _learner(env, net, config)
        learner.load_state_arrays({k[8:]: v for k, v in a.items() if k.startswith("learner/")})
        obs = np.array(a["obs"], dtype=float)
    except Exception as e:  # noqa: BLE001 - whatever a damaged state breaks, say so once
        raise RunError(
            f"{path}: does not match its run ({type(e).__name__}: {e}); "
            "the run cannot be resumed, start it again"
        ) from None
    if obs.shape != (net.n_feedback,) or not np.isfinite(obs).all():
        raise RunError(f"{path}: its observation is not {net.n_feedback} finite numbers")
    if not 0 <= learner.episode <= config.schedule.episodes:
        raise RunError(
            f"{path}: its episode count {learner.episode} is outside the run's 0…"
            f"{config.schedule.episodes}; the run cannot be resumed, start it again"
        )
    if "config" in a:  # checkpoints of before it did not record their config
        changed = differences(json.loads(str(a["config"])), config)
        if changed:
            raise RunError(
                f"{directory / CONFIG} differs from the configuration its checkpoint was made "
                f"with ({', '.join(changed)}); restore it, or start a new run with "
                f"`gollum learn --config {directory / CONFIG} --out NEW_DIR`"
            )
    keep_records(directory, learner.episode)
    evaluations = (
        Evaluations.load(directory).keep(learner.episode)
        if (directory / EVALUATION).exists()
        else Evaluations.empty(config.schedule)
    )
    run = Run(config, directory, env, learner, obs, lock, evaluations)
    _evaluate_if_due(run)  # a run stopped between its checkpoint and its evaluation
    return run


def _evaluate_if_due(run: Run) -> None:
    """At a segment end not evaluated yet, evaluate the frozen network."""
    cfg = run.config
    due = run.episode in segment_ends(cfg.schedule) and run.episode not in run.evaluations.episodes
    if cfg.evaluation_steps and due:
        evaluate_segment(
            run.evaluations,
            run.learner.network_for,
            run.directory,
            run.episode,
            reward_name=cfg.learner.reward,
            env_id=cfg.env_id,
            steps=cfg.evaluation_steps,
            seed=cfg.seed,
            commands=cfg.schedule.commanded,
        )


def advance(
    run: Run,
    until: int | None = None,
    progress: bool = True,
    on_record: Callable[[dict[str, Any]], None] | None = None,
) -> Run:
    """Run episodes up to ``until`` (default: the schedule's end), writing a
    record and a checkpoint after each."""
    total = run.config.schedule.episodes if until is None else until
    bar = progress_bar(run.config.schedule.episodes, run.episode, enabled=progress)
    writer = CheckpointWriter()
    try:
        while run.episode < total:
            record = run_episode(run)
            append_record(run.directory, record)
            writer.submit(run)
            _evaluate_if_due(run)
            bar.set_postfix(
                speed=f"{record['learn/speed_cm_s']:.1f}cm/s",
                skill=record["growth/active"],
                K=record["growth/n_subnetworks"],
            )
            bar.update(1)
            if on_record:
                on_record(record)
    finally:
        try:
            writer.join()
        finally:
            bar.close()
    if run.episode >= run.config.schedule.episodes:
        save(run.learner.net, run.directory / NETWORK)
    return run


def learn(
    config: RunConfig,
    directory: str | Path,
    progress: bool = True,
    on_record: Callable[[dict[str, Any]], None] | None = None,
) -> Run:
    """A whole run from scratch (see the module docstring); the directory is
    released at the end. ``on_record`` sees every record (e.g.
    :class:`gollum.logs.TensorBoard`)."""
    run = start(config, directory)
    try:
        return advance(run, progress=progress, on_record=on_record)
    finally:
        run.close()


def finish(
    config: RunConfig,
    directory: str | Path,
    progress: bool = True,
    on_record: Callable[[dict[str, Any]], None] | None = None,
) -> None:
    """Bring the run in ``directory`` to its end: nothing if it is finished
    (``network.npz``), :func:`resume` if it has a checkpoint, else
    :func:`learn` ``config`` from scratch (a sweep given again after a stop);
    a directory holding a run of other settings is refused
    (:func:`refuse_other_settings`)."""
    directory = Path(directory)
    refuse_other_settings(config, directory)
    if (directory / NETWORK).exists():
        return
    if (directory / CHECKPOINT).exists():
        resume(directory, progress, on_record)
    else:
        learn(config, directory, progress, on_record)


def refuse_other_settings(config: RunConfig, directory: Path) -> None:
    """A :class:`RunError` if ``directory`` holds a run of other settings:
    going on with it (or reusing its results) would silently ignore
    ``config`` — a sweep after a default changed, ``learn --out`` with new
    options."""
    if not (directory / CONFIG).is_file():
        return
    try:
        held = RunConfig.from_json(read_config(directory))
    except ValueError as e:
        raise RunError(f"{directory / CONFIG}: {e}") from None
    changed = differences(held, config)
    if changed:
        raise RunError(
            f"{directory} holds a run with other settings ({', '.join(changed)}): resume it "
            f"with `gollum resume {directory}`, or give another directory for the new run"
        )


def resume(
    directory: str | Path,
    progress: bool = True,
    on_record: Callable[[dict[str, Any]], None] | None = None,
) -> Run:
    """Continue the run in ``directory`` from its last checkpoint to its end."""
    run = reopen(directory)
    try:
        return advance(run, progress=progress, on_record=on_record)
    finally:
        run.close()
