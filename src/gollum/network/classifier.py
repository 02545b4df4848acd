"""Supervised training of the first input preprocessing layer I' (paper Eq. ip1).

I'_i = σ(Σ_k W_Ip[i, k] FB_k + b_Ip[i]) is trained so that, fed the
observation template of neuron j (row j of W_O), it answers 1 for the neurons
of j's subnetwork and 0 for all others. The loss is the mean binary
cross-entropy over all (template, neuron) pairs plus a small L2 penalty that
keeps the weights finite when the classes are separable; it is minimised by
L-BFGS (scipy). ``evidence`` adds samples: a feedback vector that a
subnetwork's template held when it was reused, labelled as that subnetwork,
so that the I layer selects the reused skill for it.
"""

from __future__ import annotations

import numpy as np

from gollum.network.layers import sigmoid
from gollum.network.parameters import Parameters
from gollum.network.structure import Structure


def selection_targets(structure: Structure) -> np.ndarray:
    """Y[j, i] = 1 iff neurons j and i belong to the same subnetwork."""
    return structure.same_subnetwork().astype(float)


def _loss_and_grad(
    theta: np.ndarray, x: np.ndarray, y: np.ndarray, l2: float
) -> tuple[float, np.ndarray]:
    n, f = y.shape[1], x.shape[1]
    w, b = theta[: n * f].reshape(n, f), theta[n * f :]
    p = sigmoid(x @ w.T + b)
    p_safe = np.clip(p, 1e-12, 1 - 1e-12)
    ce = -(y * np.log(p_safe) + (1 - y) * np.log(1 - p_safe)).mean()
    g = (p - y) / y.size
    grad_w = g.T @ x + 2 * l2 * w
    grad_b = g.sum(axis=0) + 2 * l2 * b
    return ce + l2 * float((w**2).sum() + (b**2).sum()), np.concatenate([grad_w.ravel(), grad_b])


def fit_selection(
    params: Parameters,
    structure: Structure,
    l2: float = 1e-5,
    max_iter: int = 200,
    evidence: dict[int, np.ndarray] | None = None,
) -> float:
    """Retrain W_Ip, b_Ip in place on the templates W_O (and on ``evidence``:
    subnetwork → a feedback vector it must be selected for); return the
    final loss."""
    from scipy.optimize import minimize  # on use: scipy.optimize costs ≈ 1 s to import

    x, y = params.W_O, selection_targets(structure)
    for k, fb in (evidence or {}).items():
        rows = structure.neurons(k)
        x = np.vstack([x, np.broadcast_to(fb, (rows.stop - rows.start, len(fb)))])
        y = np.vstack([y, y[rows]])
    theta0 = np.concatenate([params.W_Ip.ravel(), params.b_Ip])
    res = minimize(
        _loss_and_grad,
        theta0,
        args=(x, y, l2),
        jac=True,
        method="L-BFGS-B",
        options={"maxiter": max_iter},
    )
    n, f = params.W_Ip.shape
    params.W_Ip[:] = res.x[: n * f].reshape(n, f)
    params.b_Ip[:] = res.x[n * f :]
    return float(res.fun)
