"""PackNet on W_M (Mallya & Lazebnik, CVPR 2018): one network, weights packed per task.

Near the end of a task's first segment (``retrain``, a share of its
episodes, before the end), of the weights no earlier task owns PackNet
keeps the largest in magnitude for that task and frees the rest (set to 0,
W_M's standing start here); the rest of the segment retrains the kept
weights alone (PackNet's retraining after pruning), and from the segment's
end they are frozen. A task is run and evaluated with the weights of the
tasks up to it (masking the later ones), so PackNet is told the task at
evaluation: a task-aware upper bound, beside ``isolated``. Each task keeps
an equal share of the weights still free (1 / the tasks not yet packed, as
Continual World's PackNet divides its capacity; the last keeps them all).
Beyond what PackNet covers (each task is trained once): a return to a task
already packed runs its frozen weights and learns nothing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from gollum.learning.strategies.base import Replayed, Strategy

FREE = -1


class PackNet(Strategy):
    """PackNet (see module): ``owner`` holds each W_M entry's task (or FREE)."""

    task_aware_evaluation = True
    constants = ("packnet_retrain",)

    def __init__(self, shape: tuple[int, int], seed: int = 0, retrain: float = 0.2) -> None:
        super().__init__(shape, seed)
        self.retrain = retrain
        self.owner = np.full(shape, FREE)
        self.pruned: set[int] = set()  # tasks that own their weights (retraining or frozen)
        self.packed: set[int] = set()  # tasks whose weights are frozen
        self.length = 0  # episodes of the current segment

    def set_task(
        self,
        task: int,
        tasks: int,
        left: int,
        theta: np.ndarray,
        replay: Callable[[], Replayed],
    ) -> np.ndarray:
        """Pack the finished task at a change; prune the current one when
        its retraining share of the segment is what is left."""
        if task != self.task:
            self.length = left
        theta = super().set_task(task, tasks, left, theta, replay)
        due = left <= math.ceil(self.retrain * self.length)
        if due and task not in self.pruned:
            theta = self._prune(theta, tasks)
        return theta

    def consolidate(self, theta: np.ndarray, tasks: int, replay: Replayed) -> np.ndarray:
        """Freeze the finished task's weights (pruning first if its segment
        was too short to reach the pruning point)."""
        if self.task not in self.pruned:
            theta = self._prune(theta, tasks)
        self.packed.add(self.task)
        return theta

    def _prune(self, theta: np.ndarray, tasks: int) -> np.ndarray:
        """Keep the current task's share of the free weights by magnitude;
        free the rest at 0."""
        free = self.owner == FREE
        share = 1.0 / max(tasks - len(self.pruned), 1)
        keep = math.ceil(share * int(free.sum()))
        order = np.argsort(-np.abs(np.where(free, theta, 0.0)), axis=None, kind="stable")
        kept = np.zeros(theta.size, dtype=bool)
        kept[order[:keep]] = True
        kept = kept.reshape(theta.shape) & free
        self.owner[kept] = self.task
        self.pruned.add(self.task)
        return np.where(free & ~kept, 0.0, theta)

    def trainable(self) -> np.ndarray:
        """The free weights before pruning, the task's own while it
        retrains, none once it is packed."""
        if self.task in self.packed:
            return np.zeros(self.shape, dtype=bool)
        if self.task in self.pruned:
            return self.owner == self.task
        return self.owner == FREE

    def exploration(self) -> np.ndarray:
        return self.trainable().astype(float)

    def weights_for(self, task: int, theta: np.ndarray) -> np.ndarray:
        """θ with the weights of the tasks up to ``task``, and the free ones
        while ``task`` owns none yet."""
        visible = (self.owner != FREE) & (self.owner <= task)
        if task not in self.pruned:
            visible |= self.owner == FREE
        return np.where(visible, theta, 0.0)

    def state_arrays(self) -> dict[str, Any]:
        return super().state_arrays() | {
            "owner": self.owner,
            "pruned": np.array(sorted(self.pruned), dtype=int),
            "packed": np.array(sorted(self.packed), dtype=int),
            "length": np.array(self.length),
        }

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        super().load_state_arrays(a)
        self.owner = np.array(a["owner"], dtype=int)
        self.pruned = {int(t) for t in np.atleast_1d(a["pruned"])}
        self.packed = {int(t) for t in np.atleast_1d(a["packed"])}
        self.length = int(a["length"])
