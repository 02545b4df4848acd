"""Kin sharing (beyond the paper; ``LearnerConfig.kin_sharing``): skills grown
for conditions that do not conflict keep learning one motor pattern together.

GOLLUM's skills each learn only from their own episodes, so where conditions
do not conflict (a slope, a frozen joint, a softer ground) a skill learns
from fewer episodes than one network that learns from all of them, and the
fine-tuned network walks every condition of such a sequence faster
(docs/results.md). Kin sharing keeps GOLLUM's growth, templates and critics
but lets a skill grown for a compatible condition share its motor weights
with the skill it was copied from: after every update, each skill that ran
hands its W_M rows, σ_M rows and τ (and τ's σ) to every skill of its family,
so a family walks one motor pattern that learns from all its episodes.

A new skill joins its source's family when the episode that grew it still
earned, with the source's weights, at least ``kin_share`` of the mean reward
of the replay's earlier episodes (the source on its own condition): the
source's gait still works there, so learning on one improves the other. A
condition where the source's gait walks the wrong way or stands (a reversed
command, a turn) earns far less, and its skill learns alone as before.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from gollum.learning.replay import NO_SKILL, Episode
from gollum.learning.tau import Timing


class Kinship:
    """Each skill's family (the skills that share its motor weights)."""

    def __init__(self, share: float, skills: int = 1) -> None:
        self.share = share
        self.family: list[int] = list(range(skills))  # skill → its family's first skill

    def grow(self, source: int, episodes: list[Episode]) -> bool:
        """Record a new skill copied from ``source`` (-1: blank) after
        ``episodes`` (the replay, the growing episode last); True if it joined
        the source's family."""
        earlier = [float(np.mean(e.r)) for e in episodes[:-1]]
        reference = float(np.mean(earlier)) if earlier else 0.0
        now = float(np.mean(episodes[-1].r)) if episodes else 0.0
        kin = source >= 0 and reference > 0 and now >= self.share * reference
        self.family.append(self.family[source] if kin else len(self.family))
        return kin

    def kin(self, skill: int) -> list[int]:
        """The other skills of ``skill``'s family."""
        f = self.family[skill]
        return [k for k, g in enumerate(self.family) if g == f and k != skill]

    def together(self) -> np.ndarray:
        """K × K: True where two skills are of one family (itself included)."""
        f = np.array(self.family)
        return f[:, None] == f[None, :]

    def hand_on(
        self,
        selected: np.ndarray,
        motor: tuple[np.ndarray, np.ndarray],
        timing: Timing,
        rows: Callable[[int], slice],
    ) -> tuple[np.ndarray, np.ndarray]:
        """After an update of the skills ``selected`` on an episode's steps
        (:attr:`gollum.learning.replay.Episode.selected`): in each family
        that ran, the skill selected on the most steps (a tie: the later
        skill) gives its W_M rows and σ_M rows (``motor``: θ_M and σ_M) and
        its τ and σ_τ to the rest of its family; returns the new θ_M and σ_M
        (``timing``'s arrays are replaced)."""
        theta_m, sigma_m = (x.copy() for x in motor)
        tau, sigma_tau = timing.theta.copy(), timing.sigma.copy()
        steps = np.bincount(selected[selected != NO_SKILL], minlength=len(self.family))
        giver: dict[int, int] = {}  # family → its skill selected on the most steps
        for ran in sorted(map(int, np.flatnonzero(steps)), key=lambda s: (steps[s], s)):
            giver[self.family[ran]] = ran
        for skill in giver.values():
            for k in self.kin(skill):
                theta_m[rows(k)], sigma_m[rows(k)] = theta_m[rows(skill)], sigma_m[rows(skill)]
                tau[k], sigma_tau[k] = tau[skill], sigma_tau[skill]
        timing.theta, timing.sigma = tau, sigma_tau
        return theta_m, sigma_m

    def state_arrays(self) -> dict[str, Any]:
        """The families as one array (skill → its family's first skill)."""
        return {"family": np.array(self.family, dtype=int)}

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays` (absent: every skill alone, as
        the learner was built)."""
        self.family = [int(x) for x in a.get("family", self.family)]
