"""The gait encoding of W_M: one motor trajectory per joint type and ring.

Beyond the paper. GOLLUM's motor layer has one column of W_M per joint
(N × 18 on MORF: 72 free weights per four-neuron ring), which primary
learning explores and updates entry by entry. The CPG-RBF baseline encodes
its gait indirectly instead (Thor & Manoonpong, :mod:`gollum.baselines.cpg_rbf_pibb`):
one trajectory per joint type, shared by the legs of a tripod, the other
tripod half a cycle late. With ``LearnerConfig.encoding = "gait"`` GOLLUM's
learner keeps θ_M in the same form, per ring:

    W_M[:, j] = w_{type(j)}            for a joint of the first leg group,
    W_M[:, j] = roll(w_{type(j)}, 2)   for one of the second group,

where roll by two neurons of the four-neuron ring is half a gait cycle
(neuron i's basis peaks a quarter cycle after neuron i − 1). So each ring
learns 4 × 3 weights on MORF instead of 72. The network is unchanged (it
still reads a full W_M, readable column by column); the learner draws one
noise sample per shared weight (:meth:`GaitEncoding.draw`) and, after each
update of Eqs. (rpg) and (rpg_sigma), sets every copy of a shared weight to
the mean of its copies (:meth:`GaitEncoding.tie`, the mean of the per-copy
updates, so the step per weight keeps its size). A body without a ``gait``
keeps one column per joint.

Measured (published settings otherwise, 200 episodes, seeds 0–4): on the
paper-sim servos 22.6 cm/s instead of 9.5 with one column per joint; on the
datasheet servos 24.6 instead of 17.5 (docs/learning.md). MORF's tripods
each hold legs of both sides, so the tied trajectories move the two sides
alike: turning on the spot (``command="left"``) is out of its reach (0.02
cm/s-equivalent after 150 episodes, against 13.9 per joint, 5 seeds).
``encoding = "sided"`` ties the joints of a type on each side apart (the
env contract's optional ``sides``: MORF's L and R legs), 4 × 6 weights per
ring on MORF, so the two sides can move differently: it turns at 19.3.
"""

from __future__ import annotations

import numpy as np

from gollum.network.output import Gait, OutputSpec, Sides, gait_encoding
from gollum.network.structure import NEURONS_PER_SUBNETWORK

HALF_CYCLE = NEURONS_PER_SUBNETWORK // 2
"""Neurons of a ring between a joint of the first leg group and its twin."""


class GaitEncoding:
    """The tie of W_M's columns (and of σ_M's) under the body's ``gait``
    (with its ``sides`` given, per joint type and side); a body without a
    gait (``None``) keeps one column per joint, as the CPG-RBF's direct
    encoding does."""

    def __init__(self, spec: OutputSpec, gait: Gait | None, sides: Sides | None = None) -> None:
        self.types, self.delayed = gait_encoding(spec, gait, sides)
        self.n_types = int(self.types.max()) + 1
        self._members = [self.types == g for g in range(self.n_types)]
        self._first = [int(np.flatnonzero(m)[0]) for m in self._members]

    def _align(self, w: np.ndarray) -> np.ndarray:
        """Each second-group column rolled by half a cycle within its ring
        (its own inverse: rolling twice by half a cycle is a full cycle)."""
        rings = w.reshape(-1, NEURONS_PER_SUBNETWORK, w.shape[1])
        rolled = np.roll(rings, HALF_CYCLE, axis=1).reshape(w.shape)
        return np.where(self.delayed[None, :], rolled, w)

    def _expand(self, shared: np.ndarray) -> np.ndarray:
        return self._align(shared[:, self.types])

    def tie(self, w: np.ndarray) -> np.ndarray:
        """Every copy of a shared weight set to the mean of its copies
        (N × joints). Computed as the first copy plus the mean deviation
        from it, so rows already tied (inactive skills) come back bit for bit."""
        aligned = self._align(w)
        first = aligned[:, self._first]
        deviation = aligned - first[:, self.types]
        mean = np.stack([deviation[:, m].mean(axis=1) for m in self._members], axis=1)
        return self._expand(first + mean)

    def draw(self, noise: np.ndarray) -> np.ndarray:
        """One noise sample per shared weight: each type's first joint's
        draw, given to every copy (consistent exploration of the shared θ)."""
        return self._expand(self._align(noise)[:, self._first])
