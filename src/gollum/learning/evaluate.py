"""Frozen evaluation: a network's skill on a condition, learning and exploration off.

The continual-learning field measures forgetting this way (e.g. Continual
World, Wołczyk et al., NeurIPS 2021): after each new task, every earlier task
is evaluated with the current weights frozen. Here a copy of the network
(its mean weights θ, no exploration noise) walks ``steps`` control steps on
a separate env instance set to the condition, so the run being evaluated —
its env, network state, learner and RNG — is left exactly as it was.

A run evaluates itself at the end of every segment of its schedule on every
distinct condition of the schedule (:class:`Evaluations`, written atomically
to ``evaluation.json`` in the run directory): the matrix R[segment][condition]
of :mod:`gollum.experiments.continual`'s metrics.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from gollum.atomic import write_text
from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.rollout import drive
from gollum.network.control import GollumNetwork
from gollum.rewards import RewardName, reward
from gollum.runs import RECORDS, Records, RunError

EVALUATION = "evaluation.json"
EVALUATION_STEPS = 100
"""5 s of walking at 20 Hz."""


@dataclass(frozen=True)
class Evaluation:
    """One frozen rollout: mean per-step reward and progress (cm/s along the
    command), and the share of its steps on which each subnetwork was the
    one the I layer selected."""

    reward: float
    speed_cm_s: float
    selected: tuple[float, ...] = ()


def frozen(
    network: GollumNetwork,
    condition: Condition,
    reward_name: RewardName,
    env_id: str = DEFAULT_ROBOT,
    steps: int = EVALUATION_STEPS,
    seed: int = 0,
    commands: bool = False,
) -> Evaluation:
    """Walk a copy of ``network`` on ``condition`` with learning off
    (``commands``: the env has command inputs, see :func:`gollum.envs.make_env`)."""
    net = copy.deepcopy(network)
    env = make_env(env_id, condition, commands)
    try:
        obs, _ = env.reset(seed=seed)
        net.reset(obs)
        rewards, speeds, chosen = [], [], np.zeros(net.n_subnetworks)
        for _, info in drive(env, net.step, obs, steps):
            rewards.append(reward(reward_name, info))
            speeds.append(info["velocity"])
            chosen[net.selected] += 1
    finally:
        env.close()
    share = tuple(float(c) for c in chosen / steps)
    return Evaluation(float(np.mean(rewards)), 100.0 * float(np.mean(speeds)), share)


def distinct_conditions(schedule: Schedule) -> list[Condition]:
    """The schedule's conditions, each once, in order of first appearance."""
    out: list[Condition] = []
    for _, c in schedule.changes:
        if c not in out:
            out.append(c)
    return out


def segment_ends(schedule: Schedule) -> list[int]:
    """Episodes done at the end of each segment of ``schedule``."""
    return [e for e, _ in schedule.changes[1:]] + [schedule.episodes]


def owners(records: Records, conditions: list[Condition]) -> list[int | None]:
    """Per condition, the subnetwork that last learned it (active at the end
    of the last episode on it), None if it was never met."""
    labels, active = records.text("condition"), records.column("growth/active")
    last = {label: int(a) for label, a in zip(labels, active, strict=True)}
    return [last.get(c.label) for c in conditions]


@dataclass
class Evaluations:
    """The frozen evaluations of one run, segment by segment, kept in
    ``evaluation.json`` (rewritten atomically after each segment).

    Attributes:
        conditions: the schedule's distinct conditions (matrix columns).
        episodes: episodes done at each evaluated segment end (matrix rows).
        results: R[segment][condition].
        owners: per segment and condition, the subnetwork that had learned
            the condition by then (None: not met yet).
    """

    conditions: list[Condition]
    episodes: list[int]
    results: list[list[Evaluation]]
    owners: list[list[int | None]]

    @classmethod
    def empty(cls, schedule: Schedule) -> Evaluations:
        """No segment evaluated yet."""
        return cls(distinct_conditions(schedule), [], [], [])

    @classmethod
    def load(cls, directory: str | Path) -> Evaluations:
        """Read ``directory/evaluation.json`` (a :class:`RunError` if it is
        missing or not an evaluation)."""
        path = Path(directory) / EVALUATION
        try:
            d = json.loads(path.read_text())
            return cls(
                [Condition.from_dict(c) for c in d["conditions"]],
                [int(e) for e in d["episodes"]],
                [
                    [Evaluation(e["reward"], e["speed_cm_s"], tuple(e["selected"])) for e in row]
                    for row in d["results"]
                ],
                [list(row) for row in d["owners"]],
            )
        except FileNotFoundError:
            raise RunError(f"{path}: missing (the run has not finished a segment)") from None
        except (ValueError, KeyError, TypeError) as e:
            raise RunError(f"{path}: not a frozen evaluation ({e})") from None

    def save(self, directory: Path) -> Path:
        """Write ``evaluation.json`` atomically."""
        d = {
            "conditions": [c.to_dict() for c in self.conditions],
            "labels": [c.label for c in self.conditions],
            "episodes": self.episodes,
            "results": [[asdict(e) for e in row] for row in self.results],
            "owners": self.owners,
        }
        return write_text(directory / EVALUATION, json.dumps(d, indent=1) + "\n")

    def keep(self, episodes: int) -> Evaluations:
        """Only the segments that ended by ``episodes`` (what a checkpoint at
        that episode had seen)."""
        n = sum(e <= episodes for e in self.episodes)
        return Evaluations(self.conditions, self.episodes[:n], self.results[:n], self.owners[:n])

    def matrix(self, key: str = "reward") -> np.ndarray:
        """R[segment][condition] of ``reward`` or ``speed_cm_s``."""
        return np.array([[getattr(e, key) for e in row] for row in self.results])


def evaluate_segment(
    evaluations: Evaluations,
    network_for: Callable[[int], GollumNetwork],
    directory: Path,
    episode: int,
    *,
    reward_name: RewardName,
    env_id: str,
    steps: int,
    seed: int,
    commands: bool,
) -> None:
    """Evaluate the network of each condition (``network_for(j)`` for the
    j-th: the learner's own, or a task-aware strategy's for that condition)
    on it at the end of a segment (``episode`` episodes done), append the
    row and save."""
    row = [
        frozen(network_for(j), c, reward_name, env_id, steps, seed, commands)
        for j, c in enumerate(evaluations.conditions)
    ]
    records = Records.load(directory) if (directory / RECORDS).exists() else None
    known: list[int | None] = (
        owners(records, evaluations.conditions) if records else [None] * len(row)
    )
    evaluations.episodes.append(episode)
    evaluations.results.append(row)
    evaluations.owners.append(known)
    evaluations.save(directory)
