"""PackNet on W_M (Mallya & Lazebnik, CVPR 2018): one network, weights packed per task.

At the end of a task's first segment, of the weights no earlier task owns
PackNet keeps the largest in magnitude for that task and frees the rest
(set to 0, W_M's standing start here); the kept ones are frozen from then
on. A task is run and evaluated with the weights of the tasks up to it
(masking the later ones), so PackNet is told the task at evaluation: a
task-aware upper bound, beside ``isolated``. Each task keeps an equal share
of the weights still free (1 / the tasks not yet learned, as Continual
World's PackNet divides its capacity; the last keeps them all). Beyond the
paper's setting, which PackNet does not cover: a return to a task already
packed runs its frozen weights and learns nothing. The retraining epochs
PackNet spends on the kept weights after pruning are left out: the online
learner has no epochs to repeat (the pruned weights' share of the motor
output is what a task loses).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gollum.learning.strategies.base import Factors, Strategy

FREE = -1


class PackNet(Strategy):
    """PackNet (see module): ``owner`` holds each W_M entry's task (or FREE)."""

    task_aware_evaluation = True

    def __init__(self, shape: tuple[int, int], seed: int = 0) -> None:
        super().__init__(shape, seed)
        self.owner = np.full(shape, FREE)
        self.packed: set[int] = set()

    def consolidate(self, theta: np.ndarray, tasks: int, replay: list[Factors]) -> np.ndarray:
        """Pack the finished task (on its first segment only): keep its
        share of the free weights by magnitude, free the rest at 0."""
        if self.task in self.packed:
            return theta
        free = self.owner == FREE
        share = 1.0 / max(tasks - len(self.packed), 1)
        keep = math.ceil(share * int(free.sum()))
        order = np.argsort(-np.abs(np.where(free, theta, 0.0)), axis=None, kind="stable")
        kept = np.zeros(theta.size, dtype=bool)
        kept[order[:keep]] = True
        kept = kept.reshape(theta.shape) & free
        self.owner[kept] = self.task
        self.packed.add(self.task)
        return np.where(free & ~kept, 0.0, theta)

    def trainable(self) -> np.ndarray:
        """The free weights, on a task not packed yet; none on a packed one."""
        if self.task in self.packed:
            return np.zeros(self.shape, dtype=bool)
        return self.owner == FREE

    def exploration(self) -> np.ndarray:
        return self.trainable().astype(float)

    def weights_for(self, task: int, theta: np.ndarray) -> np.ndarray:
        """θ with the weights of the tasks packed up to ``task``, and the free
        ones while ``task`` is not packed yet."""
        visible = (self.owner != FREE) & (self.owner <= task)
        if task not in self.packed:
            visible |= self.owner == FREE
        return np.where(visible, theta, 0.0)

    def state_arrays(self) -> dict[str, Any]:
        return super().state_arrays() | {
            "owner": self.owner,
            "packed": np.array(sorted(self.packed), dtype=int),
        }

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        super().load_state_arrays(a)
        self.owner = np.array(a["owner"], dtype=int)
        self.packed = {int(t) for t in np.atleast_1d(a["packed"])}
