"""Primary and supplementary skill contributions (paper Eqs. pricontrib, supcontrib).

- primary of subnetwork j: Σ_{k∈sub_j} B_k / Σ_k B_k;
- supplementary of subnetwork j: Σ_{i∈sub_j} Σ_k |W_PM[i,k] B_k| /
  Σ_i Σ_k |W_PM[i,k] B_k| — how much of the premotor activity is drawn from
  subnetwork j's action patterns.

Both take B over time (T × N) and return the per-step shares (T × K).
"""

from __future__ import annotations

import numpy as np

from gollum.network.structure import NEURONS_PER_SUBNETWORK


def _per_subnetwork(x: np.ndarray) -> np.ndarray:
    t, n = x.shape
    return x.reshape(t, n // NEURONS_PER_SUBNETWORK, NEURONS_PER_SUBNETWORK).sum(axis=2)


def primary_contribution(b: np.ndarray) -> np.ndarray:
    """Eq. pricontrib, T × K."""
    per = _per_subnetwork(np.atleast_2d(b))
    return per / np.maximum(per.sum(axis=1, keepdims=True), 1e-12)


def supplementary_contribution(b: np.ndarray, w_pm: np.ndarray) -> np.ndarray:
    """Eq. supcontrib, T × K."""
    b = np.atleast_2d(b)
    per_row = np.abs(b) @ np.abs(w_pm).T  # T × N: Σ_k |W[i,k] B_k| = Σ_k |W[i,k]| |B_k|
    per = _per_subnetwork(per_row)
    return per / np.maximum(per.sum(axis=1, keepdims=True), 1e-12)
