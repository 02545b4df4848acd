"""Modification without training (paper §Interpretation and Modification).

- :func:`merge`: add subnetworks of another trained network to this one —
  their κ rings, motor weights, templates, bounds, critics and the
  supplementary links among them — each ring linked with every other like a
  growth (:meth:`gollum.network.structure.Structure.grow`); I' is refitted
  on all templates so each skill is selected by its own conditions.
- :func:`retime`: change τ, hence the walking frequency, of every skill or
  of one.
"""

from __future__ import annotations

import numpy as np

from gollum.network.classifier import fit_selection
from gollum.network.control import GollumNetwork
from gollum.network.parameters import Parameters
from gollum.network.structure import NEURONS_PER_SUBNETWORK as P
from gollum.network.structure import Structure


def merge(
    base: GollumNetwork, other: GollumNetwork, skills: list[int] | None = None
) -> GollumNetwork:
    """A new network: ``base`` plus the ``skills`` of ``other`` (default: all)."""
    if (base.n_feedback, base.output) != (other.n_feedback, other.output):
        raise ValueError("merge needs networks with the same feedback and output spec")
    skills = list(range(other.n_subnetworks)) if skills is None else skills
    for s in skills:
        if not 0 <= s < other.n_subnetworks:
            raise ValueError(f"skill {s} not in the other network (0..{other.n_subnetworks - 1})")
    structure, params = base.structure, base.params.copy()
    rows_other = np.concatenate([np.arange(s * P, (s + 1) * P) for s in skills])
    for _ in skills:
        structure = structure.grow()
    n0, n = base.n_neurons, structure.n_neurons
    grown = {}
    for name, value in params.arrays().items():
        if name == "W_PM":
            continue
        extra = getattr(other.params, name)[rows_other]
        grown[name] = np.concatenate([value, extra], axis=0)
    w_pm = np.zeros((n, n))
    w_pm[:n0, :n0] = params.W_PM
    w_pm[n0:, n0:] = other.params.W_PM[np.ix_(rows_other, rows_other)]
    merged = GollumNetwork(
        base.n_feedback, base.output, base.config, structure, Parameters(W_PM=w_pm, **grown)
    )
    fit_selection(merged.params, merged.structure)
    return merged


def retime(net: GollumNetwork, tau: float, skill: int | None = None) -> GollumNetwork:
    """A copy of ``net`` whose subnetworks (or only ``skill``) walk at
    propagation speed ``tau``."""
    out = GollumNetwork(
        net.n_feedback,
        net.output,
        net.config,
        Structure(net.structure.kappa.copy()),
        net.params.copy(),
    )
    if skill is None:
        out.retime(tau)
        return out
    if not 0 <= skill < net.n_subnetworks:
        raise ValueError(f"skill {skill} not in the network (0..{net.n_subnetworks - 1})")
    taus = out.taus
    taus[skill] = tau
    out.set_taus(taus)
    return out
