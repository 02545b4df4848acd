"""How the supplementary pathway's cross links are learned
(``LearnerConfig.supplementary.links``).

- ``weights`` (the paper): every cross-subnetwork entry of W_PM is a
  parameter of its own, explored and learned by the supplementary PGPE.
- ``blend`` (beyond the paper): one parameter α per ordered pair of kin
  (skills of one family, :mod:`gollum.learning.kinship`: grown for a
  condition the source's gait still walked), the block
  W_PM[rows(k), rows(s)] = α I; links between skills that are not kin stay
  0. Basis neuron j of every ring fires at the same phase of its cycle, so
  with α the bases of the selected skill s drive skill k's premotor neuron
  of the same phase, and Eq. (mn)'s ΣPM normalisation makes the motor
  output the blend (1 : α) of the two skills' motor patterns at s's
  rhythm. Not between conflicting skills: blending every pair cost the
  directions (0.234 → 0.168, forgetting 26 %; docs/learning.md).

Why ``blend``: on the final networks of the default's runs (seed 0,
frozen 5 s evaluations, every other cross link cleared) a blend with one
kin at α = 0.25–4 raised the frozen reward of most conditions (slopes +
dysfunction: 10° 0.365 → 0.422, 10° + RF2 0.314 → 0.388; terrains: the
sponge 0.259 → 0.392, the thin mat 0.475 → 0.544; docs/learning.md),
while the learned weights stayed at |w| ≈ 0.01 and, on 10°, did worse
than none (0.365 against 0.398 with the cross links cleared): a helpful
W_PM exists, but it is a coordinated move of a block's four diagonal
entries by 0.25 or more, which 16 independent entries per block explored
at σ 0.02 do not find.
"""

from __future__ import annotations

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.kinship import Kinship
from gollum.learning.pgpe import PGPE, Sample
from gollum.network.structure import NEURONS_PER_SUBNETWORK as P


def _blocks(x: np.ndarray) -> np.ndarray:
    k = x.shape[0] // P
    return x.reshape(k, P, k, P)


IDENTITY = np.eye(P)


def _spread(alpha: np.ndarray, block: np.ndarray) -> np.ndarray:
    """K × K values → N × N: each value times ``block`` in its block (as
    ``np.kron``, but every zero written +0.0)."""
    k = len(alpha)
    return np.einsum("ks,ij->kisj", alpha, block).reshape(k * P, k * P)


def tied(x: np.ndarray, block: np.ndarray = IDENTITY) -> np.ndarray:
    """``x`` with each cross block set to the mean of its diagonal times
    ``block`` (I for θ; all ones for σ, whose other entries stay valid
    bounds), the own blocks as they are."""
    b = _blocks(x)
    out = _spread(np.einsum("kisi->ks", b) / P, block)
    own = np.arange(b.shape[0])
    _blocks(out)[own, :, own, :] = b[own, :, own, :]
    return out


class BlendLinks:
    """The supplementary PGPE on one α per pair of kin (see the module)."""

    def __init__(self, pgpe: PGPE, kinship: Kinship) -> None:
        self.pgpe, self.kinship = pgpe, kinship

    def explore(self, sigma: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One draw per block of kin (its first diagonal entry's), on its
        diagonal."""
        eps = self.pgpe.explore(sigma, rng)
        first = _blocks(eps)[:, 0, :, 0] * self.kinship.together()
        return _spread(first, IDENTITY)

    def update(
        self, theta: np.ndarray, sigma: np.ndarray, samples: list[Sample], mask: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The PGPE step on the diagonals of the kin's blocks, each block
        then tied to the mean of its diagonal's steps."""
        open_ = mask & np.kron(self.kinship.together(), np.eye(P, dtype=bool))
        theta, sigma = self.pgpe.update(theta, sigma, samples, open_)
        return tied(theta), tied(sigma, np.ones((P, P)))


def of(c: LearnerConfig, kinship: Kinship) -> PGPE | BlendLinks:
    """The supplementary learner of ``c`` (``kinship``: the learner's families)."""
    pgpe = PGPE.of(c, "supplementary")
    return BlendLinks(pgpe, kinship) if c.supplementary.links == "blend" else pgpe
