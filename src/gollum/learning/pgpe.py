"""Gradient-weighted PGPE with consistent parameter-based exploration.

Paper §Dual Layer Learning, Eqs. (rpg) and (rpg_sigma):

    Δθ_i = η 𝓜_i Σ_samples Σ_t |∇_{θ'_i} a'[t]| ((θ'_i − θ_i) / σ_i²) A[t]
    Δσ_i = η_σ 𝓜_i Σ_samples Σ_t |∇_{θ'_i} a'[t]| (((θ'_i − θ_i)² − σ_i²) / σ_i³) A[t]

Legend: θ the parameters (W_M for the primary, the cross-subnetwork W_PM for
the supplementary learning), θ' = θ + ε the explored parameters of a sample
(one noise draw ε ~ N(0, σ²) per episode), |∇| the analytic gradient
magnitude of the motor output, factorised per step as rows[t] ⊗ cols[t]
(:mod:`gollum.network.gradients`), A[t] the standardised advantage, 𝓜 the
mask. η = lr · step_scale and η_σ = lr · sigma_step_scale (authors' code);
each Δθ is clipped to ±step_clip and σ kept within its bounds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gollum.network.structure import SPARSE_FROM

if TYPE_CHECKING:
    from gollum.learning.config import LearnerConfig


@dataclass(frozen=True)
class Sample:
    """One replayed episode, as the rule sees it.

    Attributes:
        rows: T' × P gradient factor over the parameter's first axis.
        cols: T' × Q gradient factor over its second axis.
        advantage: A[t], T'.
        noise: ε = θ' − θ of that episode, P × Q.
    """

    rows: np.ndarray
    cols: np.ndarray
    advantage: np.ndarray
    noise: np.ndarray


@dataclass(frozen=True)
class PGPE:
    """The frozen description of one PGPE learner (primary or supplementary)."""

    lr: float
    step_scale: float
    sigma_step_scale: float
    step_clip: float
    sigma_min: float
    sigma_max: float

    @classmethod
    def of(cls, c: LearnerConfig, family: str) -> PGPE:
        """The ``family`` (``primary``: W_M, ``supplementary``: W_PM) learner
        of ``c``: its lr, σ bounds and step clip, with the shared step scales."""
        s = getattr(c, family)
        return cls(s.lr, c.step_scale, c.sigma_step_scale, s.step_clip, s.sigma_min, s.sigma_max)

    def explore(self, sigma: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One consistent noise draw ε ~ N(0, σ²) for a whole episode."""
        return rng.standard_normal(sigma.shape) * sigma

    def update(
        self, theta: np.ndarray, sigma: np.ndarray, samples: list[Sample], mask: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """New (θ, σ) after Eqs. (rpg) and (rpg_sigma); untouched where 𝓜 = 0.
        A parameter of :data:`SPARSE_FROM` columns or more (W_PM from 16
        subnetworks on) is updated on the columns 𝓜 opens only (the active
        skill's bases), not as an N × N computation per sample."""
        cols = np.flatnonzero(mask.any(axis=0)) if theta.shape[1] >= SPARSE_FROM else slice(None)
        th, sg, open_ = theta[:, cols], sigma[:, cols], mask[:, cols]
        d_theta = np.zeros_like(th)
        d_sigma = np.zeros_like(sg)
        for s in samples:
            weight = s.rows.T @ (s.advantage[:, None] * s.cols[:, cols])  # Σ_t |∇|[t] A[t]
            noise = s.noise[:, cols]
            d_theta += weight * noise / sg**2
            d_sigma += weight * (noise**2 - sg**2) / sg**3
        d_theta = np.clip(self.lr * self.step_scale * d_theta, -self.step_clip, self.step_clip)
        d_sigma = self.lr * self.sigma_step_scale * d_sigma
        theta, sigma = theta.copy(), sigma.copy()
        theta[:, cols] = np.where(open_, th + d_theta, th)
        sigma[:, cols] = np.where(open_, np.clip(sg + d_sigma, self.sigma_min, self.sigma_max), sg)
        return theta, sigma


def truncated_ratio(offset: np.ndarray, behaviour_offset: np.ndarray, sigma: np.ndarray) -> float:
    """V-trace's truncated importance weight ρ = min(1, p(θ') / q(θ')) of a
    sample θ' drawn by an older search distribution (Espeholt et al., ICML
    2018; CLEAR uses it on replayed experience): p = N(θ, σ²) now, q = N(θ_old, σ²)
    then (σ as now: an episode keeps its noise, not its σ); ``offset`` is
    θ' − θ, ``behaviour_offset`` θ' − θ_old (the episode's ε)."""
    log = -float(np.sum((offset**2 - behaviour_offset**2) / (2.0 * sigma**2)))
    return float(np.exp(min(log, 0.0)))
