"""What stands between a growth decision and the network (the learner's
side of :mod:`gollum.learning.neurogenesis`): patience for the same novel
feedback, a reuse made real by routing the I layer to the reused skill
(with the feedback kept as that skill's evidence for every later refit of
I'), and one warning when growth meets ``growth.max_subnetworks``."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.neurogenesis import (
    Decision,
    Pending,
    novel_feedback,
    preferred_subnetwork,
    same_novelty,
)
from gollum.learning.replay import Episode
from gollum.network.classifier import fit_selection
from gollum.network.control import GollumNetwork


class GrowthGate:
    """The pending growth request and each skill's evidence for one network."""

    def __init__(self, network: GollumNetwork, config: LearnerConfig) -> None:
        self.net, self.config = network, config
        self.pending = Pending.none(network.n_feedback)
        self.evidence: dict[int, np.ndarray] = {}  # skill → feedback I' must select it for
        self._capped = False  # warned that growth met max_subnetworks

    def patient(self, decision: Decision, episode: Episode, index: int) -> Decision:
        """Grow only once ``growth.patience`` requests were made for the same
        novel feedback (:func:`gollum.learning.neurogenesis.same_novelty`),
        each within ``growth.memory`` episodes of the one before: a
        one-episode excursion or transient is not a new condition, and two
        novelties alternating with each other do not add up. Episodes served
        by a known skill in between do not reset the count, so a condition
        that comes back every other episode still grows its skill."""
        p, c = self.pending, self.config
        if p.count and index - p.episode > c.growth.memory:
            p = self.pending = Pending.none(self.net.n_feedback)
        if decision.kind != "grow":
            return decision
        fb = novel_feedback(episode)
        same = p.count and same_novelty(self.net, fb, p.feedback)
        self.pending = Pending(p.count + 1 if same else 1, fb, index)
        if self.pending.count < c.growth.patience:
            return Decision("none", decision.subnetwork, decision.mismatch)
        self.pending = Pending.none(self.net.n_feedback)
        return decision

    def route(self, decision: Decision, episode: Episode) -> None:
        """Make a reuse real: if the I layer would not select the reused (or
        kept) skill for this feedback, retrain I' with the feedback as a
        sample of that skill (kept as its evidence for later refits)."""
        if decision.kind != "reuse":
            return
        fb = novel_feedback(episode)
        if preferred_subnetwork(self.net, fb) != decision.subnetwork:
            self.evidence[decision.subnetwork] = fb
            self.fit_selection()

    def fit_selection(self) -> None:
        """Retrain I' on the templates and every skill's evidence."""
        fit_selection(self.net.params, self.net.structure, evidence=self.evidence)

    def warn_cap(self, decision: Decision, index: int) -> None:
        """Warn once per learner that growth was refused at ``growth.max_subnetworks``."""
        if decision.kind == "cap" and not self._capped:
            self._capped = True
            warnings.warn(
                f"episode {index}: a new condition was detected but the network is at "
                f"growth.max_subnetworks={self.config.growth.max_subnetworks}; the active "
                "skill learns it (recorded as growth/event 'cap')",
                RuntimeWarning,
                stacklevel=3,
            )

    def state_arrays(self) -> dict[str, Any]:
        """The pending request and the evidence as named arrays."""
        skills = sorted(self.evidence)
        return {
            "pending": np.array(self.pending.count),
            "pending_feedback": self.pending.feedback,
            "pending_episode": np.array(self.pending.episode),
            "evidence_skills": np.array(skills, dtype=int),
            "evidence": np.array([self.evidence[k] for k in skills]).reshape(
                len(skills), self.net.n_feedback
            ),
        }

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays` (evidence absent in older checkpoints)."""
        self.pending = Pending.of(a, self.net.n_feedback)
        skills = np.array(a.get("evidence_skills", []), dtype=int)
        self.evidence = {int(k): np.array(a["evidence"][i]) for i, k in enumerate(skills)}
