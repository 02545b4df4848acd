"""Kin trials (beyond the paper; ``LearnerConfig.kin_trials``): a skill tries
the motor weights of the other skills on its own condition and keeps the best.

GOLLUM's skills each learn only on their own episodes, so a skill learns from
fewer episodes than one network that learns from all of them, and where the
conditions do not conflict a skill trained longer elsewhere can walk a
condition better than the skill that serves it. Measured on the final
networks of the default's runs (seed 0, frozen 5 s evaluations): on the
slopes with dysfunction the flat skill's W_M and τ walk 10° at a reward of
0.418 where the 10° skill's own walk 0.365; on the terrains another skill's
walk the thick sponge at 0.437 against its own skill's 0.259
(docs/learning.md).

When the I layer hands the robot to a skill ``s`` it did not run in the
episode before (a return to a known condition, or a skill just grown), and
``s`` had no trial in the last ``trial_every`` episodes, ``s`` walks one
episode with its own weights and one with each other skill's distinct W_M
rows and τ in place of its own, exploration off. If the best earned a mean
reward above its own by more than ``trial_margin`` of its own's size, ``s``
adopts that skill's W_M rows and τ (its σ, critics, template and links stay
its own). A trial episode trains nothing (as a skipped one); one the I layer
did not give to ``s`` on most of its steps ends the trial (the condition
changed) and ``s`` keeps its weights.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import numpy as np

from gollum.learning.replay import Episode
from gollum.network.control import GollumNetwork


class KinTrials:
    """The trial in progress, if any, and when each skill had its last."""

    def __init__(self, every: int, margin: float) -> None:
        self.every, self.margin = every, margin
        self.skill = -1  # the skill under trial (-1: none)
        self.queue: list[int] = []  # the skills whose weights it is still to walk with
        self.scores: dict[int, float] = {}  # skill whose weights were walked → mean reward
        self.last: dict[int, int] = {}  # skill → episode its last trial began
        self.previous = -1  # the skill that ran the episode before

    @property
    def candidate(self) -> int | None:
        """Whose weights the coming episode walks with (None: no trial)."""
        return self.queue[0] if self.queue else None

    def consider(
        self,
        skill: int,
        episode: int,
        theta_M: np.ndarray,  # noqa: N803 - the paper's symbol
        taus: np.ndarray,
        rows: Callable[[int], slice],
    ) -> None:
        """After a learned episode run by ``skill``: start its trial if the
        I layer just handed it the robot, its last trial is old enough and
        some other skill's weights differ from its own (``rows(k)``: skill
        k's rows of W_M; ``taus``: each skill's τ)."""
        handed = skill != self.previous
        self.previous = skill
        if not handed or episode - self.last.get(skill, -self.every) < self.every:
            return
        own = theta_M[rows(skill)]
        others = [
            k
            for k in range(len(taus))
            if not (np.array_equal(theta_M[rows(k)], own) and taus[k] == taus[skill])
        ]
        if others:
            self.skill, self.queue, self.scores = skill, [skill, *others], {}
            self.last[skill] = episode

    def begin(
        self,
        net: GollumNetwork,
        theta_M: np.ndarray,  # noqa: N803 - the paper's symbols
        theta_PM: np.ndarray,  # noqa: N803
        theta_tau: np.ndarray,
    ) -> None:
        """The network runs the coming trial episode on the candidate's W_M
        rows and τ in place of the skill's, exploration off."""
        k, s, rows = self.queue[0], self.skill, net.structure.neurons
        net.params.W_M[:], net.params.W_PM[:] = theta_M, theta_PM
        net.params.W_M[rows(s)] = theta_M[rows(k)]
        tau = theta_tau.copy()
        tau[s] = theta_tau[k]
        net.set_taus(tau)

    def end(
        self,
        e: Episode,
        theta_M: np.ndarray,  # noqa: N803 - the paper's symbol
        theta_tau: np.ndarray,
        net: GollumNetwork,
    ) -> dict[str, Any]:
        """Score trial episode ``e`` by its mean reward; when the trial ends
        with another skill's weights ahead by the margin, copy them (W_M rows
        of ``theta_M``, τ of ``theta_tau``, in place; the network runs them)
        and return the record's ``adopt`` event. A trial episode the I layer
        did not give to the skill under trial on most of its steps ends the
        trial: the condition changed."""
        s, rows = self.skill, net.structure.neurons
        if np.mean(e.selected == s) < 0.5:
            self.queue = []
            return {}
        self.scores[self.queue.pop(0)] = float(e.r.mean())
        if self.queue:
            return {}
        own = self.scores[s]
        best = max(self.scores, key=self.scores.__getitem__)
        if best == s or self.scores[best] <= own + self.margin * abs(own):
            return {}
        theta_M[rows(s)] = theta_M[rows(best)]
        theta_tau[s] = theta_tau[best]
        net.params.W_M[:] = theta_M
        net.set_taus(theta_tau[:, 0])
        return {"growth/event": "adopt", "growth/source": best}

    def state_arrays(self) -> dict[str, Any]:
        """The trial in progress and each skill's last, for the checkpoint."""
        state = [self.skill, self.queue, sorted(self.scores.items()), sorted(self.last.items())]
        return {"trials": np.array(json.dumps([*state, self.previous]))}

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays`."""
        if "trials" not in a:  # a checkpoint of a run without trials
            return
        skill, queue, scores, last, previous = json.loads(str(a["trials"]))
        self.skill, self.queue, self.previous = skill, queue, previous
        self.scores = {int(k): float(v) for k, v in scores}
        self.last = {int(k): int(v) for k, v in last}
