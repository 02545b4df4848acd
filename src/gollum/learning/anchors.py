"""Template anchors: a skill's observation template cannot drift without bound
(beyond the paper).

Eq. (on) fits each skill's template O toward the feedback of the steps it is
selected on, and Eq. (ocn) its band O_δ toward the largest deviation. On a
condition that changes gradually (a slope rising a degree every few
episodes) each episode is inside the band, so the template follows the ramp
and one skill ends up serving, and being retrained on, everything from flat
to 25°; the old condition is then no longer its own.

So once a skill has been selected in ``growth.template_anchor`` episodes (its
template and band have settled on its condition), its template W_O and band
W_Od are anchored: from then on W_O stays within the anchored template ± the
anchored band (at least ``growth.mismatch_floor``), and the band can narrow but not
widen past it. A condition that moves further reads as novel and grows a
skill of its own. ``template_anchor = 0``: no anchors (the paper).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.network.parameters import Parameters
from gollum.network.structure import NEURONS_PER_SUBNETWORK


class TemplateAnchors:
    """Per skill: episodes selected so far; per neuron whether it is
    anchored, its anchored template and bound."""

    def __init__(self, n_subnetworks: int, n_feedback: int, after: int, floor: float) -> None:
        self.after, self.floor = after, floor
        n = n_subnetworks * NEURONS_PER_SUBNETWORK
        self.episodes = np.zeros(n_subnetworks, dtype=int)
        self.anchored = np.zeros(n, dtype=bool)
        self.template = np.zeros((n, n_feedback))
        self.bound = np.zeros((n, n_feedback))

    def update(self, params: Parameters, skills: np.ndarray) -> None:
        """After a critic fit in which ``skills`` were selected: count them,
        anchor those that reach ``after`` episodes, hold every anchored one."""
        if not self.after:
            return
        self.episodes[skills] += 1
        for k in skills[self.episodes[skills] == self.after]:
            rows = slice(k * NEURONS_PER_SUBNETWORK, (k + 1) * NEURONS_PER_SUBNETWORK)
            self.anchored[rows] = True
            self.template[rows] = params.W_O[rows]
            self.bound[rows] = np.maximum(params.W_Od[rows], self.floor)
        held = self.anchored
        lo, hi = self.template - self.bound, self.template + self.bound
        params.W_O[held] = np.clip(params.W_O, lo, hi)[held]
        params.W_Od[held] = np.minimum(params.W_Od, self.bound)[held]

    def grow(self) -> None:
        """A new skill, not yet anchored."""
        self.episodes = np.append(self.episodes, 0)
        self.anchored = np.append(self.anchored, np.zeros(NEURONS_PER_SUBNETWORK, dtype=bool))
        pad = np.zeros((NEURONS_PER_SUBNETWORK, self.template.shape[1]))
        self.template = np.concatenate([self.template, pad])
        self.bound = np.concatenate([self.bound, pad])

    def state_arrays(self) -> dict[str, np.ndarray]:
        """For the checkpoint."""
        names = ("episodes", "anchored", "template", "bound")
        return {name: getattr(self, name) for name in names}

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays` (checkpoints without anchors keep
        these fresh: counts from 0, nothing anchored)."""
        if "episodes" in a:
            self.episodes = np.array(a["episodes"], dtype=int)
            self.anchored = np.array(a["anchored"], dtype=bool)
            self.template, self.bound = np.array(a["template"]), np.array(a["bound"])
