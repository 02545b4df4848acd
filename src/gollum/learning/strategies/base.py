"""What every continual-learning strategy can change in one learner (none: fine-tuning).

GOLLUM keeps an old skill by growing a subnetwork for each new condition. The
continual-learning field keeps old tasks inside one network instead; the
strategies of this package are those methods, run on GOLLUM's own network and
PGPE learner with neurogenesis off, so that only the continual mechanism
differs between them and GOLLUM. This base class changes nothing: one network
fine-tuned through the schedule (the paper's ``no-neurogenesis`` ablation).

A strategy may be told which condition (task) each episode is on
(:meth:`Strategy.set_task`, task-aware training, as EWC and PackNet assume);
it may shape the exploration noise of W_M, the weights the network runs
with, which weights an update may change, θ after each update, extra
episodes each update learns on, and the weights each condition is
evaluated with (task-aware evaluation).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

Factors = tuple[np.ndarray, np.ndarray]
"""|∂M/∂W_M| ⊙ 𝓜 of one episode, factorised per step: rows (T × N), cols (T × N_a)."""
Rehearsed = tuple[np.ndarray, Factors]
"""A rehearsed episode as an update sees it: its explored W_M and its :data:`Factors`."""


@dataclass(frozen=True)
class Replayed:
    """What a finished task leaves for a strategy to consolidate: the motor
    gradient factors of the episodes the learner replayed at its end, and
    each subnetwork's τ with, on demand (it walks the network again: only a
    strategy that holds τ asks), E_t[Σ_j (∂M_j/∂τ)²] over those episodes (K;
    zeros with τ fixed: :meth:`gollum.learning.learner.GollumLearner.tau_sensitivity`)."""

    motor: list[Factors]
    tau: np.ndarray
    tau_sensitivity: Callable[[], np.ndarray]


def raw_fisher(replay: list[Factors]) -> np.ndarray:
    """Diagonal Fisher estimate E_t[(|∂M/∂W_M| ⊙ 𝓜)²] over the episodes' steps."""
    rows = np.concatenate([r for r, _ in replay])
    cols = np.concatenate([c for _, c in replay])
    return (rows**2).T @ (cols**2) / len(rows)


def fisher_scale(f: np.ndarray) -> float:
    """The mean of a Fisher estimate's nonzero entries (1 if it has none)."""
    nonzero = f[f > 0]
    return float(nonzero.mean()) if nonzero.size else 1.0


def fisher(replay: list[Factors]) -> np.ndarray:
    """:func:`raw_fisher` scaled to mean 1 over its nonzero entries (zeros: nothing)."""
    f = raw_fisher(replay)
    return f / fisher_scale(f)


def proximal(theta: np.ndarray, pull: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """The exact minimiser of ½‖θ' − θ‖² + ½ Σ pull ⊙ (θ' − anchor)²:
    θ' = (θ + pull ⊙ anchor) / (1 + pull) (stable for any pull ≥ 0)."""
    return (theta + pull * anchor) / (1.0 + pull)


class Strategy:
    """Fine-tuning: one network, every weight learned on every condition.

    Args:
        shape: the shape of W_M, N × N_a (fixed: the strategies other than
            this one run with neurogenesis off).
        seed: seed of the strategy's own random draws.
    """

    task_aware_evaluation = False
    """Whether :meth:`weights_for` depends on the task (told at evaluation)."""
    constants: tuple[str, ...] = ()
    """The LearnerConfig fields the strategy is built with, in its
    constructor's order after ``shape`` and ``seed`` (a run that does not
    use the strategy does not depend on them)."""

    def __init__(self, shape: tuple[int, int], seed: int = 0) -> None:
        self.shape = shape
        self.task = -1

    @classmethod
    def from_config(cls, config: Any, shape: tuple[int, int], seed: int) -> Strategy:  # noqa: ANN401
        """The strategy with its :attr:`constants` from ``config`` (a LearnerConfig)."""
        return cls(shape, seed, *(getattr(config, name) for name in cls.constants))

    def set_task(
        self,
        task: int,
        tasks: int,
        left: int,
        theta: np.ndarray,
        replay: Callable[[], Replayed],
    ) -> np.ndarray:
        """The coming episode is on ``task`` (of ``tasks``, the schedule's
        distinct conditions in order of first appearance), with ``left``
        episodes left in its segment (this one included); θ after what the
        strategy does then. At a change of task it consolidates the finished
        one (``replay()``: what the episodes the learner replayed at its end
        say of W_M and τ)."""
        if task != self.task and self.task >= 0:
            theta = self.consolidate(theta, tasks, replay())
        self.task = task
        return theta

    def consolidate(self, theta: np.ndarray, tasks: int, replay: Replayed) -> np.ndarray:
        """What the strategy keeps of the task that just ended; θ after it."""
        return theta

    def after_tau_update(self, tau: np.ndarray) -> np.ndarray:
        """Each subnetwork's τ (K × 1) after each of its updates, when learned."""
        return tau

    def exploration(self) -> np.ndarray | float:
        """Multiplier of W_M's exploration noise (1: explore every weight)."""
        return 1.0

    def running(self, theta: np.ndarray) -> np.ndarray:
        """The W_M the network runs with on the current task."""
        return self.weights_for(self.task, theta)

    def trainable(self) -> np.ndarray | bool:
        """Which entries of W_M an update may change on the current task
        (True: all, whatever the network's size)."""
        return True

    def after_update(self, theta: np.ndarray, rehearsed: list[Rehearsed]) -> np.ndarray:
        """θ after each PGPE update's own step (``rehearsed``: the episodes
        :meth:`rehearse` gave it)."""
        return theta

    def remember(self, episode: Any, number: int) -> None:  # noqa: ANN401 - a replay Episode
        """See episode ``number`` (after it is played)."""

    def rehearse(self, newest: int, recent: int) -> list[Any]:
        """Older episodes each update learns on beside the replay (whose
        ``recent`` episodes end with episode ``newest``)."""
        return []

    def weights_for(self, task: int, theta: np.ndarray) -> np.ndarray:
        """The W_M that condition ``task`` is evaluated (and run) with."""
        return theta

    def state_arrays(self) -> dict[str, Any]:
        """The strategy's state as named arrays (for the checkpoint)."""
        return {"task": np.array(self.task)}

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays`."""
        self.task = int(a.get("task", -1))
