"""Ring health: does the C ring keep cycling, and is every grown skill used?

Three numbers per episode, recorded as ``health/stalled_steps``,
``health/never_active`` and ``health/deadlocks``:

- a *stalled step* is a control step on which the leading C neuron (argmax C)
  has led for more than one whole ring period (of the slowest subnetwork,
  :func:`gollum.network.timing.cycle_steps`), i.e. the ring did not advance
  for a full gait cycle (a healthy ring changes its leading neuron every
  quarter period);
- *never active* counts the grown subnetworks whose neurons have never led
  the ring since they were grown;
- *deadlocks* counts the C-layer deadlocks the network found and restarted
  in the episode (:attr:`gollum.network.control.GollumNetwork.deadlocks`).

The first two were non-zero before the ring linking of
:meth:`gollum.network.structure.Structure.grow`: growth from a later skill
stalled the ring at that skill's third neuron, and grown skills were never
entered.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.network.control import GollumNetwork
from gollum.network.structure import NEURONS_PER_SUBNETWORK
from gollum.network.timing import cycle_steps


class RingHealth:
    """Dwell of the leading neuron, and which skills ever led, across episodes."""

    def __init__(self, network: GollumNetwork) -> None:
        self.net = network
        self.lead = -1
        self.dwell = 0
        self.ever_active = np.zeros(network.n_subnetworks, dtype=bool)
        self.deadlocks = network.deadlocks

    def update(self, leads: list[int]) -> dict[str, Any]:
        """Account one episode's leading neurons; return its record fields."""
        period = cycle_steps(float(self.net.taus.min()))
        stalled = 0
        for lead in leads:
            self.dwell = self.dwell + 1 if lead == self.lead else 1
            self.lead = lead
            stalled += self.dwell > period
        self.ever_active[np.unique(np.array(leads) // NEURONS_PER_SUBNETWORK)] = True
        deadlocks, self.deadlocks = self.net.deadlocks - self.deadlocks, self.net.deadlocks
        return {
            "health/stalled_steps": int(stalled),
            "health/never_active": int((~self.ever_active).sum()),
            "health/deadlocks": int(deadlocks),
        }

    def grow(self) -> None:
        """A new subnetwork, not yet active."""
        self.ever_active = np.append(self.ever_active, False)

    def state_arrays(self) -> dict[str, np.ndarray]:
        """For the checkpoint."""
        return {
            "lead": np.array(self.lead),
            "dwell": np.array(self.dwell),
            "ever_active": self.ever_active.copy(),
        }

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays` (checkpoints without it start fresh)."""
        if "ever_active" in a:
            self.lead, self.dwell = int(a["lead"]), int(a["dwell"])
            self.ever_active = np.array(a["ever_active"], dtype=bool)
