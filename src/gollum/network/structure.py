"""The connection matrix κ and the subnetwork (column) bookkeeping.

Paper §Interpretable Neural Control: the network is parameterised by a Boolean
matrix κ ∈ {0,1}^{N×N}; κ[r, c] = 1 means the transition C_r → C_c. Subnetwork
k owns the neurons 4k … 4k+3, connected in a ring. A neuron with more than one
successor is a *branch*; its successors are *feedback-dependent*: the
transition from the branch into them is triggered by the selection signal I.
Every other transition is *feedback-independent*, triggered by the
predecessor's basis.

Every fixed weight of the C, B and I layers is derived from κ
(:mod:`gollum.network.layers`); nothing here stores weights.
"""

from __future__ import annotations

import numpy as np

NEURONS_PER_SUBNETWORK = 4
"""Four actions per subnetwork: two for swing, two for stance (paper)."""
SPARSE_FROM = 64
"""From this many neurons on (16 subnetworks), the learner's N × N work
(the critics' curvature, the supplementary PGPE update) is done on the
active skill's neurons only, which gives the same numbers as the whole
matrix to rounding; smaller networks, those of every committed result,
keep the whole-matrix computation (docs/network.md, growth)."""


def ring(n_subnetworks: int) -> np.ndarray:
    """κ of ``n_subnetworks`` disconnected rings (i → i+1 within each column)."""
    n = NEURONS_PER_SUBNETWORK * n_subnetworks
    kappa = np.zeros((n, n), dtype=bool)
    for first in range(0, n, NEURONS_PER_SUBNETWORK):
        for j in range(NEURONS_PER_SUBNETWORK):
            kappa[first + j, first + (j + 1) % NEURONS_PER_SUBNETWORK] = True
    return kappa


class Structure:
    """κ plus the derived notions the layers need.

    Args:
        kappa: Boolean N×N transition matrix, N a multiple of 4, each
            subnetwork's ring present.
    """

    def __init__(self, kappa: np.ndarray) -> None:
        kappa = np.asarray(kappa)
        if kappa.ndim != 2 or kappa.shape[0] != kappa.shape[1]:
            raise ValueError(f"kappa must be square, got shape {kappa.shape}")
        if kappa.shape[0] == 0 or kappa.shape[0] % NEURONS_PER_SUBNETWORK:
            raise ValueError(
                f"kappa size must be a positive multiple of {NEURONS_PER_SUBNETWORK}, "
                f"got {kappa.shape[0]}"
            )
        if not np.isin(kappa, (0, 1)).all():
            raise ValueError("kappa must be Boolean (0/1)")
        kappa = kappa.astype(bool)
        if np.diag(kappa).any():
            raise ValueError("kappa must have no self-transitions (zero diagonal)")
        if not (kappa >= ring(kappa.shape[0] // NEURONS_PER_SUBNETWORK)).all():
            raise ValueError("kappa must contain every subnetwork's ring")
        self.kappa = kappa

    @classmethod
    def single(cls) -> Structure:
        """One subnetwork: a ring of four neurons."""
        return cls(ring(1))

    @property
    def n_neurons(self) -> int:
        """N = 4K."""
        return self.kappa.shape[0]

    @property
    def n_subnetworks(self) -> int:
        """K, the number of columns."""
        return self.n_neurons // NEURONS_PER_SUBNETWORK

    def neurons(self, subnetwork: int) -> slice:
        """The neuron indices of one subnetwork."""
        self._check_subnetwork(subnetwork)
        first = NEURONS_PER_SUBNETWORK * subnetwork
        return slice(first, first + NEURONS_PER_SUBNETWORK)

    def subnetwork_of(self) -> np.ndarray:
        """Subnetwork index of each neuron, shape (N,)."""
        return np.arange(self.n_neurons) // NEURONS_PER_SUBNETWORK

    def first_neurons(self) -> np.ndarray:
        """Index of each subnetwork's first neuron, shape (K,)."""
        return np.arange(0, self.n_neurons, NEURONS_PER_SUBNETWORK)

    def branches(self) -> np.ndarray:
        """Mask of branch neurons (more than one successor), shape (N,)."""
        return self.kappa.sum(axis=1) > 1

    def feedback_dependent(self) -> np.ndarray:
        """Mask of neurons entered from a branch: entering them from that
        branch needs their selection signal I."""
        return (self.kappa & self.branches()[:, None]).any(axis=0)

    def same_subnetwork(self) -> np.ndarray:
        """N×N mask, True where row and column neuron share a subnetwork."""
        sub = self.subnetwork_of()
        return sub[:, None] == sub[None, :]

    def grow(self, parent: int | None = None) -> Structure:
        """κ with one more ring, linked with every existing ring, or (with a
        ``parent``) only with that ring, as the paper's κ shows.

        Every ring's first neuron a gets a transition into the new ring's
        second neuron n+1, and the new ring's first neuron n one into every
        a+1. So the first neuron of every ring (its stance onset) is a
        branch whose successors are the second neurons of all rings, its own
        included; with the winner-take-all selection of the I layer
        (:mod:`gollum.network.control`) exactly one of them is triggered, so
        the ring never stalls and every skill is one transition away from
        every other. (No pair of neurons is linked both ways: the backward
        inhibition −26 would then cancel the forward excitation.)

        The paper links only the previously active ring (a → n, n+2 → a+2);
        that tree strands the ring when the selected skill is not a neighbour
        of the active one (a stall at n+2, or a "reuse" the ring cannot
        reach): docs/network.md. That tree is ``parent`` = the previously
        active ring (``NetworkConfig.links = "tree"``, the ``paper`` profile):
        κ then reads as the paper's tree of which skill grew from which.
        Which skill the new one is copied from is a weight choice
        (:meth:`gollum.network.parameters.Parameters.grow`), not a
        structural one.
        """
        n_old = self.n_neurons
        kappa = np.zeros((n_old + NEURONS_PER_SUBNETWORK,) * 2, dtype=bool)
        kappa[:n_old, :n_old] = self.kappa
        kappa[n_old:, n_old:] = ring(1)
        if parent is not None:
            a = self.neurons(parent).start
            kappa[a, n_old] = kappa[n_old + 2, a + 2] = True
            return Structure(kappa)
        firsts = self.first_neurons()
        kappa[firsts, n_old + 1] = True
        kappa[n_old, firsts + 1] = True
        return Structure(kappa)

    def _check_subnetwork(self, subnetwork: int) -> None:
        if not 0 <= subnetwork < self.n_subnetworks:
            raise ValueError(f"subnetwork {subnetwork} out of range 0..{self.n_subnetworks - 1}")
