"""The ring's timing: how many control steps a gait cycle takes at τ.

The C/B/I ring (Eqs. zpg, tb, ip2) advances at a speed set by τ; its period
is measured here on a probe network (:func:`ring_period`), or read from a
fit of those measurements where that costs too much (:func:`cycle_steps`).
At 20 Hz: τ 0.08 ≈ 35 steps (0.56 Hz), 0.18 ≈ 22 (0.91 Hz), 0.5 ≈ 13 (1.5 Hz).
"""

from __future__ import annotations

import numpy as np

from gollum.network.control import GollumNetwork, NetworkConfig
from gollum.network.output import OutputSpec
from gollum.network.structure import NEURONS_PER_SUBNETWORK


def probe(tau: float, rings: int) -> GollumNetwork:
    """A network of ``rings`` subnetworks whose I' prefers none, so ring 0
    runs. Its timing is the timing of a network of that many rings: once
    there are two, every first neuron is a branch, and a transition out of a
    branch is triggered by the selection signal I instead of the basis,
    which changes the period (about 21 instead of 20 steps at τ = 0.21)."""
    net = GollumNetwork(1, OutputSpec.uniform(1), NetworkConfig(tau=tau))
    for _ in range(rings - 1):
        net.grow(0)
    return net


def ring_run(tau: float, rings: int, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Ring 0 of a :func:`probe` run from its reset (itself at a cycle
    start): its four normalised bases at each step, and the steps at which
    its first neuron becomes the strongest basis (the cycle starts)."""
    net = probe(tau, rings)
    net.reset()
    bases, lead = [], []
    for _ in range(steps):
        net.step(np.zeros(1))
        b = net.B[:NEURONS_PER_SUBNETWORK]
        bases.append(b / max(b.sum(), 1e-9))
        lead.append(int(np.argmax(net.B)))
    first = np.array(lead) == 0
    return np.array(bases), np.flatnonzero(first[1:] & ~first[:-1]) + 1


def cycle_steps(tau: float) -> float:
    """Steps per gait cycle ≈ 9.3 + 2.16/τ, a fit of the measured
    :func:`ring_period` over τ 0.04–0.5 (within a step: 21.3 vs 21.9 at
    0.18, 13.6 vs 13.3 at 0.5); for hot paths, where measuring costs too much."""
    return 9.3 + 2.16 / tau


def tau_for_cycle(steps: float) -> float:
    """The τ whose cycle takes ``steps`` control steps, the inverse of
    :func:`cycle_steps` (inf where no τ < 1 is that fast: the ring's own
    cycle is then the shorter)."""
    return 2.16 / (steps - 9.3) if steps > 9.3 + 2.16 else float("inf")


def ring_period(tau: float, rings: int, cycles: int = 8) -> float:
    """Mean steps per ring cycle at ``tau`` (after two settling cycles)."""
    starts = ring_run(tau, rings, int((cycles + 3) * 1.3 * cycle_steps(tau)))[1]
    return float((starts[-1] - starts[2]) / (len(starts) - 3))
