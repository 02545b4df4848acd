"""One episode's trace and the replay of the last N episodes."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, fields

import numpy as np

_NEURON_AXES = {"B": (1,), "raw": (1,), "eps_M": (0,), "W_M": (0,), "eps_PM": (0, 1)}
"""Which axes of each array run over neurons (padded when the network grows)."""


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
    """

    B: np.ndarray
    raw: np.ndarray
    M: np.ndarray
    FB: np.ndarray
    r: np.ndarray
    eps_M: np.ndarray
    W_M: np.ndarray
    eps_PM: np.ndarray

    @property
    def n_neurons(self) -> int:
        """N of the network the episode ran on."""
        return self.B.shape[1]

    def padded(self, n: int) -> Episode:
        """This episode as if the network had ``n`` neurons (new ones silent)."""
        if n == self.n_neurons:
            return self
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            widths = [(0, 0)] * value.ndim
            for axis in _NEURON_AXES.get(f.name, ()):
                widths[axis] = (0, n - value.shape[axis])
            out[f.name] = np.pad(value, widths)
        return Episode(**out)

    def normalised_bases(self) -> np.ndarray:
        """B[t] / ΣB[t] (what V and O are read from)."""
        return self.B / np.maximum(self.B.sum(axis=1, keepdims=True), 1e-9)

    def arrays(self, prefix: str) -> dict[str, np.ndarray]:
        """Named arrays for a checkpoint."""
        return {f"{prefix}{f.name}": getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], prefix: str) -> Episode:
        """Inverse of :meth:`arrays`."""
        return cls(**{f.name: np.array(arrays[f"{prefix}{f.name}"]) for f in fields(cls)})


class Replay:
    """The last ``size`` episodes, newest last."""

    def __init__(self, size: int) -> None:
        self.episodes: deque[Episode] = deque(maxlen=size)

    def add(self, episode: Episode) -> None:
        """Keep ``episode``; the oldest falls out when full."""
        self.episodes.append(episode)

    def grow(self, n: int) -> None:
        """Pad every stored episode to ``n`` neurons."""
        for i, e in enumerate(self.episodes):
            self.episodes[i] = e.padded(n)

    @property
    def newest(self) -> Episode:
        """The last episode added."""
        return self.episodes[-1]

    def __len__(self) -> int:
        return len(self.episodes)

    def __iter__(self):  # noqa: ANN204
        return iter(self.episodes)
