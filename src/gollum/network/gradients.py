"""Analytic gradient magnitudes of the motor output (for paper Eqs. rpg, rpg_sigma).

With raw = W_PM B, S = Σ raw, u = W_Mᵀ raw / S and M = tanh(g ⊙ u) (the ΣB of
PM = raw/ΣB cancels between numerator and ΣPM):

- ∂M_j/∂W_M[k, j] = g_j (1 − M_j²) raw_k / S  (0 for the other joints), so
  |∇_{W_M}| = rows[k] · cols[j] with rows = |raw| / S, cols = |g (1 − M²)|;
- ∂M_j/∂W_PM[i, k] = g_j (1 − M_j²)(W_M[i, j] − u_j) B_k / S, so the
  magnitude summed over joints is rows[i] · cols[k] with
  rows_i = Σ_j |g_j (1 − M_j²)(W_M[i, j] − u_j)| / S and cols = B.

Both functions take a whole episode at once (T × … arrays), so the learner
pays one vectorised call per episode instead of a call per control step.
"""

from __future__ import annotations

import numpy as np

_TINY = 1e-9


def _sums(raw: np.ndarray) -> np.ndarray:
    s = raw.sum(axis=-1, keepdims=True)
    return np.where(np.abs(s) > _TINY, s, _TINY)


def motor_gradient(
    raw: np.ndarray, m: np.ndarray, gains: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Factors of |∂M/∂W_M| for raw (T × N) and M (T × N_a)."""
    return np.abs(raw) / _sums(raw), np.abs(gains * (1.0 - m**2))


def premotor_gradient(
    raw: np.ndarray, m: np.ndarray, b: np.ndarray, w_m: np.ndarray, gains: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Factors of Σ_j |∂M_j/∂W_PM| for raw, B (T × N) and M (T × N_a)."""
    s = _sums(raw)
    u = raw @ w_m / s  # T × N_a
    dm = gains * (1.0 - m**2)  # T × N_a
    rows = np.abs(w_m[None, :, :] - u[:, None, :]) * np.abs(dm)[:, None, :]
    return rows.sum(axis=-1) / s, np.abs(b)
