"""Subnetwork neurogenesis (paper §Subnetwork Neurogenesis), and the growth
rule this project uses by default.

The paper's rule (``growth.rule="paper"``): a new condition is detected when BOTH
  - the value falls below its lower bound: mean_t(R − V) < −max(mean_t V_δ, floor), and
  - some sensor leaves its band: mean_t |FB_i − O_i| > max(mean_t O_δi, floor),
on the newest episode's settled steps (those on which the ring runs in the
skill the I layer selects: the steps a ring needs to reach a newly selected
skill are predicted by the skill it is leaving, and would count as a
mismatch of a skill that fits). Then the network first reuses an existing skill: if
I' (the classifier on the observation templates) prefers another existing
subnetwork for the current feedback and that subnetwork's template holds the
feedback inside its band, the I'/I/C transition switches to it by itself
(every ring is linked with every other, and the I layer selects the winner
of I': :mod:`gollum.network.structure`) and nothing grows. Only if the
active skill still mismatches is a new subnetwork grown, copied from the
previously active one (direct transfer) or from the first (naive
initialisation, an ablation: the structure is the same either way).

The default rule (``growth.rule="novelty"``, measured in docs/learning.md): the
observation mismatch as above, and then the episode's median feedback is
held by some subnetwork's template (reuse the nearest holder, or nothing if
it is the active one and the I layer selects it) or by none — then a
subnetwork grows, whatever the value says. A reuse is made real: the learner
retrains I' with the feedback as a sample of the reused skill, so the I
layer selects the skill that was named (before, a reused skill the I layer
did not select left the winner to run, and be retrained, on the condition).
The paper's value test cannot see a conflict when the I layer sends a new
condition to a weak skill (its V − V_δ is near zero, so no reward is "too
low"), and that skill is then retrained on the conflicting condition. With
``growth.transfer="helpful"`` the new subnetwork copies the previously active one
only if it still earned a positive reward on the episode; otherwise it
starts blank (:data:`BLANK`), standing, since a gait walking the wrong way
is a worse start than none. The learner grows only after ``growth.patience``
requests for the same novel feedback
(:class:`gollum.learning.learner.GollumLearner`). At ``growth.max_subnetworks``
nothing grows: the decision is ``cap`` and the active skill learns the
condition (the learner warns once).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.contributions import primary_contribution
from gollum.learning.replay import Episode
from gollum.network.control import GollumNetwork, winner
from gollum.network.layers import sigmoid

Kind = Literal["none", "reuse", "grow", "cap", "skipped", "trial"]
BLANK = -1
"""The source of a skill grown blank (no transfer)."""


@dataclass(frozen=True)
class Mismatch:
    """The two halves of the detection test on one episode."""

    value: bool
    observation: bool
    value_gap: float
    observation_gap: float

    @property
    def both(self) -> bool:
        """A new condition (value AND observation mismatch)."""
        return self.value and self.observation


@dataclass(frozen=True)
class Decision:
    """What neurogenesis did: nothing, reuse subnetwork k, grow from k
    (:data:`BLANK`: a blank skill), or ``cap``: growth was asked for at
    ``growth.max_subnetworks`` and refused (k is the active skill), or ``skipped``:
    the episode was not learned from (its feedback was implausible), or
    ``trial``: it walked another skill's weights (:mod:`gollum.learning.trials`)."""

    kind: Kind
    subnetwork: int
    mismatch: Mismatch


def settled(episode: Episode) -> np.ndarray:
    """Steps on which the ring runs in the subnetwork the I layer selects
    (not on its way from one skill to another, nor stale over a robot link:
    :data:`gollum.learning.replay.NO_SKILL`), shape (T,)."""
    return primary_contribution(episode.B).argmax(axis=1) == episode.selected


def mismatch(net: GollumNetwork, episode: Episode, r: np.ndarray, cfg: LearnerConfig) -> Mismatch:
    """The double test on ``episode`` (returns ``r`` over its complete steps),
    on its settled steps. An episode with no settled step (the ring never
    ran in the selected skill: a stalled or deadlocked C layer, or a robot
    link that went stale) says nothing of any skill: no mismatch. Testing
    all its steps instead grew a duplicate of the running skill each time
    the ring stalled."""
    t = len(r)
    keep = settled(episode)[:t]
    if not keep.any():
        return Mismatch(False, False, 0.0, 0.0)
    b, r, fb = episode.normalised_bases()[:t][keep], r[keep], episode.FB[:t][keep]
    p, eps, floor = net.params, net.config.constants.epsilon, cfg.growth.mismatch_floor
    v = b @ p.W_V
    v_delta = np.maximum(eps, b @ p.W_Vd)
    value_gap = float(np.mean(r - v) + max(float(np.mean(v_delta)), floor))
    o = b @ p.W_O
    o_delta = np.maximum(eps, b @ p.W_Od)
    band = np.maximum(o_delta.mean(axis=0), floor)
    obs_gap = float(np.max(np.abs(fb - o).mean(axis=0) - band))
    return Mismatch(value_gap < 0, obs_gap > 0, value_gap, obs_gap)


def templates(net: GollumNetwork) -> tuple[np.ndarray, np.ndarray]:
    """Per subnetwork: mean observation template and band (K × F each)."""
    k, f = net.n_subnetworks, net.n_feedback
    o = net.params.W_O.reshape(k, -1, f).mean(axis=1)
    band = np.maximum(net.params.W_Od.reshape(k, -1, f).mean(axis=1), net.config.constants.epsilon)
    return o, band


def preferred_subnetwork(net: GollumNetwork, fb: np.ndarray) -> int:
    """The subnetwork the I layer selects for feedback ``fb``."""
    return winner(sigmoid(net.params.W_Ip @ fb + net.params.b_Ip), net.n_subnetworks)


def novel_feedback(episode: Episode) -> np.ndarray:
    """The episode's median feedback, (F,): robust to the step the env changed on."""
    return np.median(episode.FB, axis=0)


def band_of(net: GollumNetwork, episode: Episode, floor: float) -> np.ndarray:
    """A new skill's band W_Od from the episode it grew on, (F,): per sensor
    the largest deviation from the episode's mean (what Eq. ocn fits the
    band toward), widened to half the distance to the nearest existing
    template, at least ``floor``. So it holds the new condition's variation
    from episode to episode but never the template it is nearest to; a band
    of 1 held almost any later condition for tens of episodes, and the
    episode's own deviation alone grew duplicates on a 25° slope whose pitch
    varies more between episodes than within one."""
    mean = episode.FB.mean(axis=0)
    o, _ = templates(net)
    nearest = o[np.linalg.norm(o - mean, axis=1).argmin()]
    spread = np.abs(episode.FB - mean).max(axis=0)
    return np.maximum(np.maximum(spread, np.abs(mean - nearest) / 2), floor)


def same_novelty(net: GollumNetwork, fb: np.ndarray, pending: np.ndarray) -> bool:
    """Whether feedback ``fb`` is the novelty ``pending`` asked about: it is
    nearer to ``pending`` than to every subnetwork's template."""
    o, _ = templates(net)
    return bool(np.linalg.norm(fb - pending) < np.linalg.norm(fb - o, axis=1).min())


def nearest_holder(net: GollumNetwork, fb: np.ndarray, held: np.ndarray, winner: int) -> int:
    """Of the subnetworks whose template holds ``fb`` (``held``), the one it
    is nearest to, in units of each template's band (a tie goes to the I
    layer's ``winner``)."""
    o, band = templates(net)
    distance = np.where(held, (np.abs(fb - o) / band).max(axis=1), np.inf)
    return winner if distance[winner] <= distance.min() else int(distance.argmin())


def holders(net: GollumNetwork, fb: np.ndarray, floor: float) -> np.ndarray:
    """Per subnetwork, whether its template holds ``fb`` inside its band, (K,)."""
    o, band = templates(net)
    return np.all(np.abs(fb - o) <= np.maximum(band, floor), axis=1)


def decide(
    net: GollumNetwork, episode: Episode, r: np.ndarray, active: int, cfg: LearnerConfig
) -> Decision:
    """Nothing, reuse, or grow (see the module docstring)."""
    test = mismatch(net, episode, r, cfg)
    if cfg.growth.rule == "novelty":
        if not (cfg.neurogenesis and test.observation):
            return Decision("none", active, test)
        fb = novel_feedback(episode)
        held = holders(net, fb, cfg.growth.mismatch_floor)
        if held.any():
            winner = preferred_subnetwork(net, fb)
            best = nearest_holder(net, fb, held, winner)
            kept = best == active == winner  # the active skill holds it and the I layer agrees
            return Decision("none" if kept else "reuse", best, test)
        return _grow(net, active, test, cfg, episode)
    if not (cfg.neurogenesis and test.both):
        return Decision("none", active, test)
    fb = episode.FB.mean(axis=0)
    best = preferred_subnetwork(net, fb)
    if best != active and holders(net, fb, cfg.growth.mismatch_floor)[best]:
        return Decision("reuse", best, test)
    return _grow(net, active, test, cfg, episode)


def _grow(
    net: GollumNetwork, active: int, test: Mismatch, cfg: LearnerConfig, episode: Episode
) -> Decision:
    """Grow, room permitting, from the previously active subnetwork
    (``previous``), the first (``first``), or (``helpful``) the previously
    active one if it still earned a positive reward on this episode, else
    from a blank skill (:data:`BLANK`: zero motor weights, standing)."""
    if net.n_subnetworks >= cfg.growth.max_subnetworks:
        return Decision("cap", active, test)
    if cfg.growth.transfer == "first":
        return Decision("grow", 0, test)
    if cfg.growth.transfer == "helpful" and float(np.mean(episode.r)) <= 0:
        return Decision("grow", BLANK, test)
    return Decision("grow", active, test)


@dataclass(frozen=True)
class Pending:
    """A request for growth not yet granted: how many requests for the same
    novel feedback so far, that feedback (F,), and the episode of the last."""

    count: int
    feedback: np.ndarray
    episode: int

    @classmethod
    def none(cls, n_feedback: int) -> Pending:
        """No request pending."""
        return cls(0, np.zeros(n_feedback), -1)

    @classmethod
    def of(cls, a: dict[str, Any], n_feedback: int) -> Pending:
        """From checkpoint arrays; checkpoints from before the novelty was
        kept (``pending`` only) or before patience start with none pending."""
        if "pending_feedback" not in a:
            return cls.none(n_feedback)
        return cls(int(a["pending"]), np.array(a["pending_feedback"]), int(a["pending_episode"]))
