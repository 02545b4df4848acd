"""Replay of earlier conditions, CLEAR-style (Rolnick et al., NeurIPS 2019).

CLEAR keeps a memory of past experience, sampled uniformly over everything
seen (reservoir sampling, Vitter's algorithm R: task-agnostic, no task
boundaries needed), and learns on it beside the new experience, half and
half, in two ways: off-policy reinforcement learning on the old experience
(V-trace there) and behaviour cloning, a penalty on the policy's distance
from the behaviour that produced it. Here the memory holds ``memory``
episodes and every update rehearses ``samples`` of them (not among the
replay's recent ones) beside the learner's replay of the last N:

- PGPE learns from them off-policy, an old episode's noise taken as its
  explored W_M − θ now (where that sample lies from the current search
  distribution's mean) and its advantage weighted by V-trace's truncated
  importance weight min(1, p/q) (:func:`gollum.learning.pgpe.truncated_ratio`):
  an episode explored around a θ far from today's weighs almost nothing
  (without it, the far samples' large offsets dominated every update and
  the rehearsal's average performance fell below zero on slopes);
  their advantages are read from the critic and its scale fitted on the
  replay's recent episodes alone: the critic reads the bases only, which
  one ring shares across conditions, so it cannot tell the conditions'
  rewards apart (CLEAR's critic sees the state), and fitting it on old
  conditions' rewards too halved the rehearsal's average performance on
  slopes (0.069 against 0.195, seed 100, half-length sequence);
- behaviour cloning: with Gaussian exploration around the motor output,
  the policy's KL divergence from an old episode's behaviour is, to second
  order, Σ F_e (θ − W_e)² (F_e that episode's diagonal Fisher,
  :func:`gollum.learning.strategies.base.fisher`, W_e its explored W_M), so
  each update ends with the proximal step of β Σ_e F_e (θ − W_e)² / n over
  the n rehearsed episodes (β = ``cloning``).

β is small (default 0.001): the pull acts at every update, and 0.01
already held θ near the memory's average (average performance 0.079
against 0.186 at 0.001 on half-length slopes, seed 100).
``benchmarks/tune_continual.py`` scores 0, 0.0003, 0.001 and 0.003 at
0.375, 0.341, 0.598 and 0.630 (``benchmarks/results/tune_continual.json``);
the league ran at 0.001, before that search ended.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from gollum.learning.strategies.base import Rehearsed, Strategy, fisher, proximal


class Rehearsal(Strategy):
    """A reservoir of ``memory`` episodes, ``samples`` of them rehearsed per update."""

    constants = ("rehearsal_memory", "rehearsal_samples", "rehearsal_cloning")

    def __init__(
        self,
        shape: tuple[int, int],
        seed: int = 0,
        memory: int = 64,
        samples: int = 8,
        cloning: float = 1.0,
    ) -> None:
        super().__init__(shape, seed)
        self.memory, self.samples, self.cloning = memory, samples, cloning
        self.rng = np.random.default_rng([seed, 0x5EED])
        self.kept: list[tuple[int, Any]] = []  # (episode number, Episode)
        self.seen = 0

    def remember(self, episode: Any, number: int) -> None:  # noqa: ANN401 - a replay Episode
        """Algorithm R: the n-th episode replaces a random one with probability M/n."""
        self.seen += 1
        if len(self.kept) < self.memory:
            self.kept.append((number, episode))
            return
        j = int(self.rng.integers(self.seen))
        if j < self.memory:
            self.kept[j] = (number, episode)

    def rehearse(self, newest: int, recent: int) -> list[Any]:
        """Up to ``samples`` remembered episodes older than the replay's."""
        pool = [e for n, e in self.kept if n <= newest - recent]
        if len(pool) <= self.samples:
            return pool
        return [pool[i] for i in sorted(self.rng.choice(len(pool), self.samples, replace=False))]

    def after_update(self, theta: np.ndarray, rehearsed: list[Rehearsed]) -> np.ndarray:
        """Behaviour cloning: the proximal step of β Σ_e F_e (θ − W_e)² / n
        over the n rehearsed episodes (see module)."""
        if not rehearsed or not self.cloning:
            return theta
        f = np.array([fisher([factors]) for _, factors in rehearsed])
        w = np.array([w for w, _ in rehearsed])
        total = f.sum(axis=0)
        anchor = np.where(total > 0, (f * w).sum(axis=0) / np.maximum(total, 1e-300), 0.0)
        return proximal(theta, self.cloning * total / len(rehearsed), anchor)

    def state_arrays(self) -> dict[str, Any]:
        out = super().state_arrays() | {
            "seen": np.array(self.seen),
            "numbers": np.array([n for n, _ in self.kept], dtype=int),
            "rng": np.array(json.dumps(self.rng.bit_generator.state)),
        }
        for i, (_, e) in enumerate(self.kept):
            out |= e.arrays(f"kept/{i}/")
        return out

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        from gollum.learning.replay import Episode

        super().load_state_arrays(a)
        self.seen = int(a["seen"])
        numbers = np.atleast_1d(np.array(a["numbers"], dtype=int))
        self.kept = [(int(n), Episode.from_arrays(a, f"kept/{i}/")) for i, n in enumerate(numbers)]
        self.rng.bit_generator.state = json.loads(str(a["rng"]))
