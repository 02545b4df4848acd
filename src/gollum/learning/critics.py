"""The critics V, V_δ, O, O_δ by plain gradient descent on squared error.

Paper §Output Layer (Eqs. vn, vcn, on, ocn) with the authors' rates:

- V = W_V·b̂ toward the return R (lr 2, 5 iterations per episode);
- V_δ = W_Vd·b̂ toward max_t |R − V| of each episode (lr 1, 1 iteration);
- O = W_Oᵀ b̂ toward the feedback FB (lr 1, 1 iteration);
- O_δ = W_Odᵀ b̂ toward max_t |FB − O| per sensor of each episode (lr 1).

b̂ = B / ΣB. Each step is W ← W − lr ∂/∂W mean_t (W·b̂[t] − y[t])², so only
the weights of bases that were active move (no forgetting of other skills).
Gradient descent on this loss diverges when lr > 1/λ_max(mean_t b̂ b̂ᵀ) (λ_max
approaches 1 when one basis dominates, as it does right after a switch), so
the step is capped at that bound: as fast as stable. Measured: with the raw
lr 2 the value weights grew to 1e14 within 50 episodes of a MORF run.
"""

from __future__ import annotations

import numpy as np


def curvature(b: np.ndarray) -> float:
    """λ_max(mean_t b b ᵀ): gradient descent is stable for lr < 1/λ_max."""
    return float(np.linalg.eigvalsh(b.T @ b / len(b))[-1])


def descend(
    w: np.ndarray,
    b: np.ndarray,
    target: np.ndarray,
    lr: float,
    iterations: int = 1,
    lam: float | None = None,
) -> np.ndarray:
    """Gradient descent on mean_t ‖b[t] @ w − target[t]‖² (w is N or N × F);
    ``lam`` is :func:`curvature` of ``b`` when already known."""
    lam = curvature(b) if lam is None else lam
    lr = min(lr, 1.0 / max(lam, 1e-12))
    for _ in range(iterations):
        error = b @ w - target
        w = w - lr * 2.0 * (b.T @ error) / len(b)
    return w


def deviation_targets(errors: list[np.ndarray]) -> np.ndarray:
    """Per episode, max_t |error| broadcast over its steps (stacked)."""
    return np.concatenate([np.broadcast_to(np.abs(e).max(axis=0), e.shape) for e in errors])
