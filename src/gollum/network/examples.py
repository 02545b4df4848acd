"""A hand-made two-skill network, for the demo figure, docs and tests.

Feedback is one signal, a body pitch θ (rad). Subnetwork 0's template is
θ = 0 (level floor), subnetwork 1's is θ = 0.2 (slope); I' is fitted on these
templates, so a pitch step switches the active skill at the next branch.
The motor weights draw a different 4-key-point pattern per skill on two
joints, and subnetwork 1 borrows a little of subnetwork 0's patterns through
supplementary W_PM weights, as in the paper's Figure "method".
"""

from __future__ import annotations

import numpy as np

from gollum.network.classifier import fit_selection
from gollum.network.control import GollumNetwork, NetworkConfig
from gollum.network.output import OutputSpec

LEVEL, SLOPE = 0.0, 0.2


def two_skill_network(config: NetworkConfig | None = None) -> GollumNetwork:
    """The two-subnetwork example (see the module docstring)."""
    net = GollumNetwork(1, OutputSpec.uniform(2, limit=1.0), config)
    net.params.W_M[:4] = [[0.8, 0.0], [0.0, 0.8], [-0.8, 0.0], [0.0, -0.8]]
    net.params.W_O[:4] = LEVEL
    net.grow(0)
    net.params.W_M[4:] = [[0.4, 0.6], [-0.6, 0.4], [-0.4, -0.6], [0.6, -0.4]]
    net.params.W_O[4:] = SLOPE
    net.params.W_PM[0:4, 4:8] = 0.15 * np.eye(4)
    fit_selection(net.params, net.structure)
    return net


def pitch_schedule(n_steps: int, switch_on: int, switch_off: int) -> np.ndarray:
    """Feedback sequence: level, then slope from ``switch_on`` to ``switch_off``."""
    theta = np.full(n_steps, LEVEL)
    theta[switch_on:switch_off] = SLOPE
    return theta[:, None]
