"""Each skill's walking frequency τ, explored and learned (beyond the paper).

With ``LearnerConfig.tau.sigma`` > 0 every subnetwork's τ is explored with
one draw per episode, τ' = clip(τ + ε_τ, τ_min, τ_max), and learned by the
PGPE rule of W_M (Eqs. rpg, rpg_sigma) with |∇| replaced by each skill's
share of the steps it owns, θ = τ, ε = τ' − τ: a skill whose faster
(slower) episodes beat its value walks faster (slower). With τ fixed
(σ_τ = 0) nothing here draws or moves.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.pgpe import PGPE, Sample
from gollum.learning.replay import Episode, Prepared
from gollum.network.control import GollumNetwork
from gollum.network.structure import NEURONS_PER_SUBNETWORK
from gollum.network.timing import tau_for_cycle


class Timing:
    """θ_τ (K × 1), σ_τ (K × 1) and the PGPE rule that learns them, within
    [τ_lo, τ_hi]: ``LearnerConfig.tau.min`` and ``tau.max``, the latter
    lowered to the τ of the shortest gait cycle the robot's joints follow
    (``shortest_cycle`` control steps, the env contract's optional bound).
    A robot slower than ``tau.min``'s cycle (an arm whose PD law follows
    nothing faster than 2.7 s) walks at its bound's τ, held there."""

    def __init__(
        self, taus: np.ndarray, config: LearnerConfig, shortest_cycle: float | None = None
    ) -> None:
        c = self.config = config
        bound = tau_for_cycle(shortest_cycle) if shortest_cycle else float("inf")
        self.tau_hi = min(c.tau.max, bound)
        self.tau_lo = min(c.tau.min, self.tau_hi)
        self.theta = np.asarray(taus, dtype=float)[:, None]
        if c.tau.sigma:
            self.theta = np.clip(self.theta, self.tau_lo, self.tau_hi)
        self.sigma = np.full_like(self.theta, c.tau.sigma)
        t = c.tau
        self.rule = PGPE(t.lr, t.sigma**2, t.sigma**2, t.sigma / 2, t.sigma_min, t.sigma)

    def explore(self, rng: np.random.Generator) -> np.ndarray:
        """τ' of every skill for one episode (K), within [τ_lo, τ_hi]."""
        tau = self.theta + self.rule.explore(self.sigma, rng)
        return np.clip(tau, self.tau_lo, self.tau_hi)[:, 0]

    def update(
        self,
        samples: list[Episode],
        prepared: list[Prepared],
        advantages: list[np.ndarray],
        active_rows: np.ndarray,
        after: Callable[[np.ndarray], np.ndarray],
    ) -> None:
        """One PGPE step on ``samples``; only the skills with neurons in
        ``active_rows`` (the newest episode's) change; ``after`` (a
        strategy's) sees τ clipped to its bounds before it is kept."""
        timing = []
        for e, x, a in zip(samples, prepared, advantages, strict=True):
            t = len(a)
            share = x.own[:, ::NEURONS_PER_SUBNETWORK] / t  # T' × K
            timing.append(Sample(share, np.ones((t, 1)), a, e.eps_tau[:, None]))
        mask = np.asarray(active_rows.reshape(-1, NEURONS_PER_SUBNETWORK).any(axis=1))[:, None]
        tau, self.sigma = self.rule.update(self.theta, self.sigma, timing, mask)
        tau = after(np.clip(tau, self.tau_lo, self.tau_hi))
        self.theta = np.where(mask, tau, self.theta)

    def state_arrays(self) -> dict[str, np.ndarray]:
        """θ_τ and σ_τ as named arrays."""
        return {"theta_tau": self.theta, "sigma_tau": self.sigma}

    def load_state_arrays(self, a: dict[str, Any], taus: np.ndarray) -> None:
        """Inverse of :meth:`state_arrays`; a checkpoint from before τ was
        learned gives the network's ``taus`` and the starting σ_τ."""
        self.theta = np.array(a.get("theta_tau", np.asarray(taus, dtype=float)[:, None]))
        self.sigma = np.array(a.get("sigma_tau", np.full_like(self.theta, self.config.tau.sigma)))

    def grow(self, taus: np.ndarray) -> None:
        """One skill more, walking at its source's τ (``taus``: the network's)."""
        self.theta = np.asarray(taus, dtype=float)[:, None]
        self.sigma = np.append(self.sigma, [[self.config.tau.sigma]], axis=0)


def motor_sensitivity(
    network: GollumNetwork,
    weights: tuple[np.ndarray, np.ndarray],
    taus: np.ndarray,
    episodes: list[Episode],
    delta: float = 1e-3,
) -> np.ndarray:
    """E_t[Σ_j (∂M_j/∂τ_k)²] per subnetwork k over ``episodes``' steps (K):
    a copy of ``network`` with ``weights`` (W_M, W_PM; no noise) walked from
    a reset on each episode's feedback at τ_k ± ``delta``, central
    differences of its motor output M. A τ change shifts the whole gait's
    phase, so it is measured over the trajectory, not one step."""
    k = network.n_subnetworks
    out = np.zeros(k)
    if not episodes:
        return out
    frozen = copy.deepcopy(network)
    frozen.params.W_M[:], frozen.params.W_PM[:] = weights
    steps = 0
    for e in episodes:
        paths = []
        for sign in (1.0, -1.0):
            for i in range(k):
                shifted = taus.copy()
                shifted[i] += sign * delta
                frozen.set_taus(shifted)
                frozen.reset(e.FB[0])
                paths.append(np.array([(frozen.step(fb), frozen.signals_M)[1] for fb in e.FB]))
        for i in range(k):
            d = (paths[i] - paths[k + i]) / (2 * delta)
            out[i] += float((d**2).sum())
        steps += len(e.FB)
    return out / steps
