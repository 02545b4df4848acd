"""Fault injection for run directories (used by the tests and ``benchmarks/faults.py``).

- :func:`kill_and_resume`: a run killed with SIGKILL at random moments and
  resumed each time must end with the records of an uninterrupted run.
- :func:`mutate` and :func:`probe`: a corrupted run file must either load or
  raise one clear error (a ``ValueError`` naming the file), never anything
  else, and must be left as it was.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.learning.config import LearnerConfig
from gollum.learning.evaluate import EVALUATION
from gollum.learning.learner import GollumLearner
from gollum.learning.loop import CHECKPOINT_KEYS, RunConfig, learn, reopen
from gollum.network.control import GollumNetwork
from gollum.network.io import load
from gollum.network.output import OutputSpec
from gollum.runs import (
    CHECKPOINT,
    CONFIG,
    NETWORK,
    RECORDS,
    Records,
    RunError,
    read_checkpoint,
    write_checkpoint,
    write_config,
)

_WORKER = """
import sys
from pathlib import Path
from gollum.learning.loop import RunConfig, learn, resume
from gollum.runs import read_config
d = Path(sys.argv[1])
if (d / "checkpoint.npz").exists():
    resume(d, progress=False)
else:
    learn(RunConfig.from_json(read_config(Path(sys.argv[2]))), d, progress=False)
"""


def records_without_times(directory: Path) -> list[dict[str, Any]]:
    """The records with the wall-time column left out (the rest must match)."""
    return [
        {k: v for k, v in r.items() if not k.startswith("time/")}
        for r in Records.load(directory).rows
    ]


@dataclass(frozen=True)
class KillReport:
    """What :func:`kill_and_resume` saw: kills tried, kills that hit a running
    process, checkpoints left unreadable by a kill, and whether the resumed
    run's records and frozen evaluations equal the uninterrupted run's."""

    tried: int
    killed_mid_run: int
    corrupted_checkpoints: int
    identical: bool


def _episodes_done(directory: Path) -> int:
    """Lines of the records file: the episodes a run has written so far."""
    try:
        return (directory / RECORDS).read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


def _kill_later(child: subprocess.Popen, directory: Path, episodes: int, delay: float) -> bool:
    """SIGKILL ``child`` once its run has written ``episodes`` more episodes
    and ``delay`` seconds more have passed; whether it was still running."""
    target = _episodes_done(directory) + episodes
    while child.poll() is None and _episodes_done(directory) < target:
        time.sleep(0.01)
    time.sleep(delay)
    alive = child.poll() is None
    if alive:
        os.kill(child.pid, signal.SIGKILL)
    child.wait()
    return alive


def kill_and_resume(
    config: RunConfig,
    directory: Path,
    kills: int,
    seed: int = 0,
    reference: Path | None = None,
    apart: int = 5,
) -> KillReport:
    """Run ``config`` in a child process and SIGKILL it at a random moment,
    ``kills`` times (resuming each time), then run it to the end; compare the
    records with an uninterrupted run (``reference``, learned here if absent).
    Each kill lands after 0 … ``apart`` − 1 more episodes and a random part
    of a second (while the interpreter starts, inside an episode or while a
    checkpoint is written), so the run's progress, not the machine's speed,
    decides where: ``kills`` × ``apart`` episodes must stay below the run's."""
    rng = np.random.default_rng(seed)
    spec = directory.parent / f"{directory.name}.config"
    write_config(spec, config.to_json())
    cmd = [sys.executable, "-c", _WORKER, str(directory), str(spec)]
    killed = corrupted = 0
    for _ in range(kills):
        child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        killed += _kill_later(child, directory, int(rng.integers(apart)), rng.uniform(0, 0.3))
        if (directory / CHECKPOINT).exists():
            try:
                read_checkpoint(directory, CHECKPOINT_KEYS)
            except RunError:
                corrupted += 1
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    if reference is None:
        reference = directory.parent / f"{directory.name}.reference"
        learn(config, reference, progress=False)
    same = records_without_times(directory) == records_without_times(reference) and (
        (directory / EVALUATION).read_bytes() == (reference / EVALUATION).read_bytes()
    )
    return KillReport(kills, killed, corrupted, same)


CLI = [sys.executable, "-m", "gollum.cli"]


@contextmanager
def writing(run_dir: Path) -> Iterator[int]:
    """A ``gollum learn`` writing ``run_dir`` in a child process (its PID is
    yielded once its first checkpoint exists); killed on exit."""
    first = subprocess.Popen(
        [*CLI, "learn", "--episodes", "400", "--out", str(run_dir)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        for _ in range(300):
            if (run_dir / CHECKPOINT).exists():
                break
            time.sleep(0.1)
        yield first.pid
    finally:
        first.kill()
        first.wait()


def cli(*argv: str) -> subprocess.CompletedProcess:
    """``gollum ARGV`` in a child process, its output captured."""
    return subprocess.run([*CLI, *argv], capture_output=True, text=True)


MUTATIONS = ("flip", "truncate", "insert", "zero", "empty")


def mutate(data: bytes, kind: str, position: float, length: int, payload: bytes) -> bytes:
    """``data`` damaged one way: flip bits, cut it short, insert bytes, zero a
    span, or empty it (``position`` in [0, 1) picks where)."""
    i = int(position * len(data)) if data else 0
    if kind == "flip":
        out = bytearray(data)
        for j in range(i, min(len(out), i + max(1, length))):
            out[j] ^= 0xFF
        return bytes(out)
    if kind == "truncate":
        return data[:i]
    if kind == "insert":
        return data[:i] + payload + data[i:]
    if kind == "zero":
        return data[:i] + bytes(min(length, len(data) - i)) + data[i + length :]
    if kind == "empty":
        return b""
    raise ValueError(f"unknown mutation {kind!r}; choose one of {MUTATIONS}")


Damage = tuple[str, float, int, bytes]
"""How :func:`mutate` damages a file: kind, position, length, payload."""


def random_damage(rng: np.random.Generator) -> Damage:
    """One random way to damage a file (the fuzzing of run files and of
    what others send, :mod:`gollum.attacks`)."""
    return (
        str(rng.choice(MUTATIONS)),
        float(rng.random()),
        int(rng.integers(1, 64)),
        rng.bytes(int(rng.integers(1, 32))),
    )


READERS: dict[str, tuple[str, Callable[[Path], object]]] = {
    "checkpoint": (CHECKPOINT, lambda d: reopen(d).close()),
    "network": (NETWORK, lambda d: load(d / NETWORK)),
    "records": (RECORDS, lambda d: reopen(d).close()),
    "config": (CONFIG, lambda d: reopen(d).close()),
}
"""What each file is read by: resuming the run, or loading its network."""


@dataclass(frozen=True)
class Probe:
    """The outcome of reading one damaged file."""

    outcome: str  # "loaded", "clear error" or "traceback"
    changed: bool
    message: str


def probe(run_dir: Path, work: Path, target: str, damage: Callable[[bytes], bytes]) -> Probe:
    """Copy ``run_dir`` to ``work``, damage its ``target`` file, read it back."""
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(run_dir, work)
    name, reader = READERS[target]
    path = work / name
    path.write_bytes(damage(path.read_bytes()))
    before = path.read_bytes()
    try:
        reader(work)
        outcome, message = "loaded", ""
    except ValueError as e:
        message = str(e)
        clear = name in message and "\n" not in message
        outcome = "clear error" if clear else "traceback"
    except Exception as e:  # noqa: BLE001 - anything else is what the probe looks for
        outcome, message = "traceback", f"{type(e).__name__}: {e}"
    truncated = outcome == "loaded" and target == "records"  # resume drops unsaved rows
    changed = path.read_bytes() != before and not truncated
    return Probe(outcome, changed, message)


def _nan_reward() -> None:
    learner = GollumLearner(GollumNetwork(1, OutputSpec.uniform(2)), LearnerConfig(), seed=0)
    learner.begin_episode(np.zeros(1))
    learner.act(np.zeros(1))
    learner.reward(float("nan"))


def _nan_feedback() -> None:
    GollumNetwork(1, OutputSpec.uniform(2)).step(np.array([np.nan]))


def _nan_reset() -> None:
    GollumNetwork(1, OutputSpec.uniform(2)).reset(np.array([np.inf]))


def _nan_weights() -> None:
    net = GollumNetwork(1, OutputSpec.uniform(2))
    net.reset()
    net.params.W_M[:] = np.nan
    net.step(np.zeros(1))


def _nan_action() -> None:
    env = make_env(DEFAULT_ROBOT)
    env.reset(seed=0)
    env.step(np.full(env.action_space.shape, np.nan))


def _scalar_action() -> None:
    env = make_env(DEFAULT_ROBOT)
    env.reset(seed=0)
    env.step(np.float64(0.1))


def _nan_checkpoint() -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        write_checkpoint(Path(d), {"net/W_M": np.array([np.nan])})


NAN_PROBES: dict[str, Callable[[], None]] = {
    "non-finite reward": _nan_reward,
    "non-finite feedback": _nan_feedback,
    "non-finite reset feedback": _nan_reset,
    "NaN weights set in place": _nan_weights,
    "non-finite action": _nan_action,
    "scalar action": _scalar_action,
    "non-finite checkpoint": _nan_checkpoint,
}
"""Each must raise a ValueError or FloatingPointError; one that returns is a
silent NaN."""
