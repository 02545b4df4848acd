"""One episode's trace and the replay of the last N episodes."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np

from gollum.learning.contributions import primary_contribution
from gollum.network.structure import NEURONS_PER_SUBNETWORK


@dataclass
class Episode:
    """What the learner keeps of one episode (T steps, N neurons).

    Attributes:
        B: bases, T × N.
        raw: W_PM B (un-normalised premotor), T × N.
        M: motor layer, T × N_a.
        FB: feedback, T × F.
        r: rewards, T.
        eps_M: exploration noise of W_M (θ' − θ), N × N_a.
        W_M: the explored W_M (θ'), N × N_a.
        eps_PM: exploration noise of W_PM, N × N (0 within subnetworks).
        selected: the subnetwork S selected by the I layer at each step, T.
        eps_tau: exploration noise of each subnetwork's τ (τ' − τ), K
            (0 with τ fixed).
    """

    B: np.ndarray
    raw: np.ndarray
    M: np.ndarray
    FB: np.ndarray
    r: np.ndarray
    eps_M: np.ndarray
    W_M: np.ndarray
    eps_PM: np.ndarray
    selected: np.ndarray
    eps_tau: np.ndarray

    @property
    def n_neurons(self) -> int:
        """N of the network the episode ran on."""
        return self.B.shape[1]

    def normalised_bases(self) -> np.ndarray:
        """B[t] / ΣB[t] (what V and O are read from; computed once)."""
        return self._normalised

    @cached_property
    def _normalised(self) -> np.ndarray:
        return self.B / np.maximum(self.B.sum(axis=1, keepdims=True), 1e-9)

    def own(self) -> np.ndarray:
        """T × N mask: neuron i belongs to the subnetwork selected at step t.

        A subnetwork learns (motor weights, critics, templates) only from the
        steps on which the I layer selected it, so the steps a ring needs to
        reach a newly selected skill never train the skill it is leaving.
        """
        return self._own

    @cached_property
    def _own(self) -> np.ndarray:
        sub = np.arange(self.n_neurons) // NEURONS_PER_SUBNETWORK
        return sub[None, :] == self.selected[:, None]

    def arrays(self, prefix: str) -> dict[str, np.ndarray]:
        """Named arrays for a checkpoint."""
        return {f"{prefix}{f.name}": getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], prefix: str) -> Episode:
        """Inverse of :meth:`arrays`. Checkpoints written before ``selected``
        existed get the subnetwork whose bases led each step instead; before
        ``eps_tau``, no τ noise."""
        values = {
            f.name: np.array(arrays[f"{prefix}{f.name}"])
            for f in fields(cls)
            if f"{prefix}{f.name}" in arrays or f.name not in ("selected", "eps_tau")
        }
        if "selected" not in values:
            values["selected"] = primary_contribution(values["B"]).argmax(axis=1)
        if "eps_tau" not in values:
            values["eps_tau"] = np.zeros(values["B"].shape[1] // NEURONS_PER_SUBNETWORK)
        return cls(**values)


class Replay:
    """The last ``size`` episodes, newest last."""

    def __init__(self, size: int) -> None:
        self.episodes: deque[Episode] = deque(maxlen=size)

    def add(self, episode: Episode) -> None:
        """Keep ``episode``; the oldest falls out when full."""
        self.episodes.append(episode)

    def drop_newest(self) -> None:
        """Forget the newest episode (one that asked for growth and waits:
        it trains nothing)."""
        self.episodes.pop()

    def clear(self) -> None:
        """Forget every episode (after a growth, as the authors' code does:
        the episodes before it belong to the condition the old skill met)."""
        self.episodes.clear()

    def __len__(self) -> int:
        return len(self.episodes)

    def __iter__(self):  # noqa: ANN204
        return iter(self.episodes)
