"""A learned controller to act with: the network frozen (no exploration, no
learning) and deterministic, loaded from a run or a network file, with
Stable-Baselines3's ``predict`` so code written for an SB3 model drives it
unchanged. ``gollum sim``, ``gollum video`` and ``gollum ros-run`` drive the
robot through it.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from gollum.network.control import GollumNetwork
from gollum.network.io import load

NETWORK = "network.npz"


class Policy:
    """Joint targets for observations, from a trained :class:`GollumNetwork`.

    The network is copied, so acting never changes the one given. Its ring
    keeps running between calls: :meth:`reset` (or ``episode_start`` in
    :meth:`predict`) starts it again from an observation; the first
    :meth:`act` resets it by itself.
    """

    def __init__(self, network: GollumNetwork) -> None:
        self.network = copy.deepcopy(network)
        self._started = False

    @classmethod
    def load(cls, path: str | Path) -> Policy:
        """The policy of a run directory (its ``network.npz``) or of a
        network file."""
        p = Path(path)
        return cls(load(p / NETWORK if p.is_dir() else p))

    @property
    def n_feedback(self) -> int:
        """The length of the observations it takes."""
        return self.network.n_feedback

    def reset(self, observation: np.ndarray) -> None:
        """Start the ring again (its warm-up) from ``observation``."""
        self.network.reset(np.asarray(observation, dtype=float))
        self._started = True

    def act(self, observation: np.ndarray) -> np.ndarray:
        """The joint targets (rad) for ``observation``: one 20 Hz control step."""
        if not self._started:
            self.reset(observation)
        return self.network.step(np.asarray(observation, dtype=float))

    def predict(
        self,
        observation: np.ndarray,
        state: None = None,
        episode_start: np.ndarray | bool | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, None]:
        """Stable-Baselines3's ``model.predict``: ``(action, state)``; the
        state lives in the network (``None`` is returned), ``episode_start``
        resets it, and the policy is always deterministic."""
        if episode_start is not None and bool(np.any(episode_start)):
            self.reset(observation)
        return self.act(observation), None
