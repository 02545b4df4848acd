"""One episode's trace, the replay of the last N episodes, and what the
updates read of a replayed episode (:class:`Prepared`, computed once)."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.contributions import primary_contribution
from gollum.network import gradients
from gollum.network.structure import NEURONS_PER_SUBNETWORK
from gollum.rewards import complete_steps, returns, reward_spec

NO_SKILL = -1
"""``Episode.selected`` of a step whose feedback was stale (older than the
robot link's bound when its command left): the step trains no skill (its
row of :meth:`Episode.own` is empty), while its reward still counts in the
returns of the steps before it."""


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
        selected: the subnetwork S selected by the I layer at each step, T
            (:data:`NO_SKILL` where the step's feedback was stale).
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

    def skills(self) -> np.ndarray:
        """The subnetworks the I layer selected on the episode's fresh steps."""
        return np.unique(self.selected[self.selected != NO_SKILL])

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

    def state_arrays(self) -> dict[str, np.ndarray]:
        """Every episode's arrays (``replay/<i>/…``) and their count."""
        out = {"replay_size": np.array(len(self.episodes))}
        for i, e in enumerate(self.episodes):
            out.update(e.arrays(f"replay/{i}/"))
        return out

    def load_state_arrays(self, a: dict[str, np.ndarray]) -> None:
        """Add the episodes of :meth:`state_arrays`, oldest first."""
        for i in range(int(a["replay_size"])):
            self.add(Episode.from_arrays(a, f"replay/{i}/"))


@dataclass(frozen=True)
class Prepared:
    """What the updates read of one replayed episode (T' complete steps):
    the returns R, the normalised bases b̂ (and, for the critics, the
    selected skill's own bases normalised among themselves), FB, the own
    mask, the primary mask 𝓜's active rows and the primary gradient
    factors |∇_{W_M}| ⊙ 𝓜."""

    episode: Episode
    r: np.ndarray
    nb: np.ndarray
    b_own: np.ndarray
    fb: np.ndarray
    own: np.ndarray
    mask: np.ndarray
    active: np.ndarray
    motor: tuple[np.ndarray, np.ndarray]
    gains: np.ndarray

    @classmethod
    def of(cls, e: Episode, c: LearnerConfig, gains: np.ndarray) -> Prepared:
        t = complete_steps(len(e.r), c.return_mode, c.horizon, c.cut)
        r = returns(e.r, c.return_mode, c.horizon, reward_spec(c.reward).with_min)[:t]
        own = e.own()
        mask = (e.B > c.mask_epsilon) & own  # 𝓜
        nb = e.normalised_bases()
        # the critics read the selected skill's bases normalised among
        # themselves: on the ring's way into a skill its own bases carry only
        # part of ΣB, and fitting b̂·W_O to the feedback there scaled its
        # template up (a flat template's hue 0.58 → 0.62 on MORF)
        b_own = e.B * own
        b_own /= np.maximum(b_own.sum(axis=1, keepdims=True), 1e-9)
        rows, cols = gradients.motor_gradient(e.raw[:t], e.M[:t], gains)
        return cls(
            e,
            r,
            nb[:t],
            b_own[:t],
            e.FB[:t],
            own[:t],
            mask[:t],
            np.asarray(mask.any(axis=0)),
            (rows * mask[:t], cols),
            gains,
        )

    @cached_property
    def premotor(self) -> tuple[np.ndarray, np.ndarray]:
        """Factors of Σ_j |∂M_j/∂W_PM| ⊙ 𝓜 (supplementary learning; W_M is
        the episode's explored one, so this too is computed once)."""
        e, t = self.episode, len(self.r)
        rows, cols = gradients.premotor_gradient(e.raw[:t], e.M[:t], e.B[:t], e.W_M, self.gains)
        return rows, cols * self.mask
