"""Elastic weight consolidation on W_M and τ (Kirkpatrick et al., PNAS 2017).

EWC keeps the weights an old task relied on near their values at its end,
by the quadratic penalty (λ/2) Σ_i F_i (θ_i − θ*_i)², F the diagonal Fisher
information of the policy on that task. Here the policy is the motor output
M with Gaussian exploration around it, so F_ij = E_t[(∂M/∂W_M[i, j])²] (the
Fisher information of a Gaussian's mean, up to its variance), estimated from
the analytic gradient factors |∂M/∂W_M| ⊙ 𝓜 of the episodes the learner
replays at the end of each task's segment, and scaled to mean 1 over its
nonzero entries so that λ has the same meaning on every robot. Several tasks
add up: Σ_k F_k (θ − θ*_k)² = F̄ (θ − θ̄)² + const with F̄ = Σ_k F_k and
θ̄ = Σ_k F_k θ*_k / F̄ (the exact sum; Schwarz et al., ICML 2018, keep the
same running form). The penalty acts through the PGPE update as its
proximal step after each update, θ ← (θ + λ F̄ θ̄) / (1 + λ F̄): stable for
any λ, and the exact minimiser of the penalty plus the squared distance to
the PGPE step's θ.

Where τ is learned (the default), one ring's τ serves every task, and a task
that wants another walking frequency changes every old task's gait. τ is
held by the same penalty: its Fisher E_t[Σ_j (∂M_j/∂τ)²] is measured on the
same episodes (central differences of the frozen network's output), scaled
by the same factor as W_M's so both are in the same units, and the proximal
step follows each update of τ.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gollum.learning.strategies.base import (
    Rehearsed,
    Replayed,
    Strategy,
    fisher_scale,
    proximal,
    raw_fisher,
)


class EWC(Strategy):
    """EWC with strength ``lam`` (λ) on W_M and τ (see module)."""

    constants = ("ewc_lambda",)

    def __init__(self, shape: tuple[int, int], seed: int = 0, lam: float = 1.0) -> None:
        super().__init__(shape, seed)
        self.lam = lam
        self.importance = np.zeros(shape)  # F̄
        self.anchor = np.zeros(shape)  # θ̄
        self.tau_importance = np.zeros((1, 1))  # F̄ of τ (one ring)
        self.tau_anchor = np.zeros((1, 1))

    def consolidate(self, theta: np.ndarray, tasks: int, replay: Replayed) -> np.ndarray:
        """Add the finished task's Fisher and θ (and τ's) to F̄ and θ̄."""
        if not replay.motor:
            return theta
        f = raw_fisher(replay.motor)
        scale = fisher_scale(f)
        self.importance, self.anchor = _added(self.importance, self.anchor, f / scale, theta)
        f_tau = replay.tau_sensitivity()[:, None] / scale
        self.tau_importance, self.tau_anchor = _added(
            self.tau_importance, self.tau_anchor, f_tau, replay.tau[:, None]
        )
        return theta

    def after_update(self, theta: np.ndarray, rehearsed: list[Rehearsed]) -> np.ndarray:
        """The penalty's proximal step: θ ← (θ + λF̄θ̄) / (1 + λF̄)."""
        return proximal(theta, self.lam * self.importance, self.anchor)

    def after_tau_update(self, tau: np.ndarray) -> np.ndarray:
        """The same proximal step on τ."""
        return proximal(tau, self.lam * self.tau_importance, self.tau_anchor)

    def state_arrays(self) -> dict[str, Any]:
        return super().state_arrays() | {
            "importance": self.importance,
            "anchor": self.anchor,
            "tau_importance": self.tau_importance,
            "tau_anchor": self.tau_anchor,
        }

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        super().load_state_arrays(a)
        self.importance = np.array(a["importance"], dtype=float)
        self.anchor = np.array(a["anchor"], dtype=float)
        if "tau_importance" in a:  # checkpoints from before τ was held hold none
            self.tau_importance = np.array(a["tau_importance"], dtype=float)
            self.tau_anchor = np.array(a["tau_anchor"], dtype=float)


def _added(
    importance: np.ndarray, anchor: np.ndarray, f: np.ndarray, theta: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """F̄ + F and the F-weighted anchor (Σ_k F_k θ*_k / Σ_k F_k) with θ added."""
    total = importance + f
    mean = np.where(total > 0, (importance * anchor + f * theta) / np.maximum(total, 1e-300), 0.0)
    return total, mean
