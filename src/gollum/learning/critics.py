"""The critics V, V_δ, O, O_δ by plain gradient descent on squared error.

Paper §Output Layer (Eqs. vn, vcn, on, ocn) with the authors' rates:

- V = W_V·b̂ toward the return R (lr 2, 5 iterations per episode);
- V_δ = W_Vd·b̂ toward max_t |R − V| of each episode (lr 1, 1 iteration);
- O = W_Oᵀ b̂ toward the feedback FB (lr 1, 1 iteration);
- O_δ = W_Odᵀ b̂ toward max_t |FB − O| per sensor of each episode (lr 1).

b̂ = B / ΣB, restricted to the bases of the subnetwork selected at each step
(:meth:`gollum.learning.replay.Episode.own`). Each step is
W ← W − lr ∂/∂W mean_t (W·b̂[t] − y[t])², so only the weights of bases that
were active move (no forgetting of other skills).

The loss has Hessian 2·mean_t b̂ b̂ᵀ, so along its top eigenvector (λ_max of
mean_t b̂ b̂ᵀ, near 1 when one basis dominates, as right after a switch) each
iteration multiplies the error by 1 − 2·lr·λ_max. The step is capped at
lr ≤ 1/(2 λ_max): that factor is then ≥ 0 and every mode of the error
shrinks monotonically (the top one is solved in one iteration). The raw lr 2
made the value weights grow to 1e14 within 50 episodes of a MORF run; a cap
at 1/λ_max (factor −1) made a one-basis fit return 2, 0, 2, 0 on a target
of 1.
"""

from __future__ import annotations

import numpy as np

from gollum.learning.config import LearnerConfig
from gollum.learning.replay import Episode, Prepared
from gollum.network.parameters import Parameters
from gollum.network.structure import SPARSE_FROM


def curvature(b: np.ndarray) -> float:
    """λ_max(mean_t b bᵀ): gradient descent shrinks every error mode
    monotonically for lr ≤ 1/(2 λ_max). From :data:`SPARSE_FROM` bases on,
    the eigenproblem is solved on the active bases only: the others' rows
    and columns of bᵀb are 0, so λ_max is the same (the full N × N problem
    took 0.34 s at N = 1 024)."""
    if b.shape[1] >= SPARSE_FROM:
        b = b[:, np.flatnonzero(b.any(axis=0))]
    if not b.size:
        return 0.0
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
    lr = min(lr, 0.5 / max(lam, 1e-12))
    for _ in range(iterations):
        error = b @ w - target
        w = w - lr * 2.0 * (b.T @ error) / len(b)
    return w


def deviation_targets(errors: list[np.ndarray]) -> np.ndarray:
    """Per episode, max_t |error| broadcast over its steps (stacked)."""
    if len({len(e) for e in errors}) == 1:  # equal lengths (the learner's): one batched max
        stacked = np.abs(np.stack(errors))
        return np.broadcast_to(stacked.max(axis=1, keepdims=True), stacked.shape).reshape(
            -1, *stacked.shape[2:]
        )
    return np.concatenate([np.broadcast_to(np.abs(e).max(axis=0), e.shape) for e in errors])


def fit(params: Parameters, prepared: list[Prepared], rows: np.ndarray, c: LearnerConfig) -> None:
    """V, V_δ, O, O_δ fitted on each step's own bases (Eqs. vn, vcn, on,
    ocn); only ``rows`` (the neurons of the skills selected in the newest
    episode) change."""
    p = params
    bs, rs, fbs = [x.b_own for x in prepared], [x.r for x in prepared], [x.fb for x in prepared]
    b, r = np.concatenate(bs), np.concatenate(rs)
    lam = curvature(b)

    def fit_one(w: np.ndarray, target: np.ndarray, lr: float, iterations: int = 1) -> None:
        new = descend(w, b, target, lr, iterations, lam)
        w[rows] = new[rows]

    fit_one(p.W_V, r, c.value_lr, c.value_iterations)
    dev = deviation_targets([ri - bi @ p.W_V for ri, bi in zip(rs, bs, strict=True)])
    fit_one(p.W_Vd, dev, c.bound_lr)
    fit_one(p.W_O, np.concatenate(fbs), c.observation_lr)
    dev_o = deviation_targets([f - bi @ p.W_O for f, bi in zip(fbs, bs, strict=True)])
    fit_one(p.W_Od, dev_o, c.bound_lr)


def advantages(
    prepared: list[Prepared], w_v: np.ndarray, c: LearnerConfig, scale: int | None = None
) -> list[np.ndarray]:
    """A = (R − V) / rms(R − V), clipped, negatives scaled (the authors'
    code); the rms over the first ``scale`` episodes (the replay's; all
    by default)."""
    gaps = [p.r - p.nb @ w_v for p in prepared]
    rms = np.sqrt(np.mean(np.concatenate(gaps[:scale]) ** 2)) + 1e-12
    out = []
    for g in gaps:
        a = np.clip(g / rms, -c.advantage_clip, c.advantage_clip)
        out.append(np.where(a < 0, c.negative_advantage_scale * a, a))
    return out


def record(
    params: Parameters, e: Episode, r: np.ndarray, epsilon: float, keys: list[str]
) -> tuple[dict[str, float], dict[str, float]]:
    """What the critics say of episode ``e`` (returns ``r``), for its record:
    the value, its lowest and its bound; and per feedback (``keys``, four
    each) the actual mean, its template and the band's upper and lower edges."""
    b = e.normalised_bases()
    v, v_delta = b @ params.W_V, np.maximum(epsilon, b @ params.W_Vd)
    o, o_delta = b @ params.W_O, np.maximum(epsilon, b @ params.W_Od)
    out = {
        "learn/value": float(v[: len(r)].mean()),
        "learn/value_min": float(v[: len(r)].min()),
        "learn/value_bound": float(v_delta[: len(r)].mean()),
    }
    actual, predicted, band = e.FB.mean(axis=0), o.mean(axis=0), o_delta.mean(axis=0)
    values = np.stack([actual, predicted, predicted + band, predicted - band], axis=1)
    return out, dict(zip(keys, values.ravel().tolist(), strict=True))
