"""The fixed weights of the I, C and B layers, derived from κ.

Paper §Interpretable Neural Control, Eqs. (ip2), (zpg), (tb). Every function
here is a pure function of the structure κ and the propagation speed τ; the
network never stores these weights, it rebuilds them after growth or retiming.

Legend: N neurons; κ[k, i] = 1 for the transition C_k → C_i; τ propagation
speed (walking frequency); "predecessor of i" = any k with κ[k, i]; "successor
of i" = any j with κ[i, j].

The three recurrent layers are stacked into one state x = [C, B, I] (3N) so
that one sparse mat-vec advances them all (:func:`transition_matrix`). τ is
per neuron (one value per subnetwork, each skill its own frequency); the
matrix is affine in it row by row, A = F + diag(τ_rows) T
(:func:`transition_parts`), so a new τ costs one scaled add, not a rebuild.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.special import expit

from gollum.network.structure import Structure

BasisInhibition = Literal["paper", "code"]

DENSE_LIMIT = 48
"""Up to this many neurons the stacked transition matrix is dense (faster for
tiny N); above it, CSR sparse, so the cost grows linearly with K."""
ACTIVE = 1e-5
"""Bases below this are treated as silent when N > DENSE_LIMIT (the sigmoid
tails of silent C neurons leave B ≈ σ(−13) ≈ 1e-6, never exactly 0)."""
SPARSE_SHARE = 8
"""Gather W_PM's active columns only while fewer than 1/8 of the bases are
active: at a first neuron every ring's second neuron is primed (B ≈ 0.002,
the forward excitation of the branch), and a gather of that many strided
columns costs more than the dense product."""
TINY = 1e-9
"""The floor of |ΣB| and |Σraw| in the normalisations of Eqs. (pmn), (mn)."""


@dataclass(frozen=True)
class NeuronConstants:
    """Constants of the C layer and the output bounds (paper, Eq. zpg).

    Attributes:
        recurrent: w_{C_i,C_i}, self-excitation that holds a state on.
        bias: b_{C_i}.
        forward: w_{C_i,C_k} for a predecessor C_k (κ[k, i] = 1).
        backward: w_{C_i,C_k} for a successor C_k (κ[i, k] = 1), inhibition.
        trigger: w_{C_i,B_k} (feedback-independent) or w_{C_i,I_i}
            (feedback-dependent), the input that fires the next state.
        epsilon: ε_v = ε_o, the floor of the bounds V_δ and O_δ.
        restart: if every C_i is below this, the first neuron is set to 1.
    """

    recurrent: float = 20.0
    bias: float = -13.0
    forward: float = 7.0
    backward: float = -26.0
    trigger: float = 7.0
    epsilon: float = 0.02
    restart: float = 0.05


def w_cc(s: Structure, k: NeuronConstants) -> np.ndarray:
    """w_{C_i,C_k}: recurrent on the diagonal, forward from predecessors,
    backward inhibition from successors (Eq. zpg)."""
    kappa = s.kappa.astype(float)
    w = k.forward * kappa.T + k.backward * kappa
    np.fill_diagonal(w, k.recurrent)
    return w


def w_cb(s: Structure, k: NeuronConstants) -> np.ndarray:
    """w_{C_i,B_k} = trigger if κ[k, i] and C_k is not a branch.

    The trigger is chosen per transition: leaving a feedback-independent
    neuron (one successor) is triggered by its basis, leaving a branch by the
    selection signal of the chosen successor (paper Fig. cpgtwotypes).
    """
    return k.trigger * (s.kappa.T & ~s.branches()[None, :])


def w_ci(s: Structure, k: NeuronConstants) -> np.ndarray:
    """w_{C_i,I_i} = trigger if C_i is feedback-dependent (a successor of a
    branch), shape (N,)."""
    return k.trigger * s.feedback_dependent().astype(float)


def w_ic(s: Structure) -> np.ndarray:
    """w_{I_i,C_k} = 1 if C_k is a branch and κ[k, i] (Eq. ip2)."""
    return (s.kappa.T & s.branches()[None, :]).astype(float)


def w_bc(s: Structure, tau: float, inhibition: BasisInhibition) -> np.ndarray:
    """w_{B_i,C_k}: τ on the diagonal, negative off-diagonal shaping (Eq. tb).

    ``"paper"``: −0.5τ from each predecessor of i, −0.25τ from each successor.
    ``"code"`` (authors' public code): −0.5τ from each successor of i and
    −0.25τ from each successor's successor. (Row i scales with B_i's own τ;
    :func:`transition_parts` takes the shape at τ = 1.)
    """
    kappa = s.kappa.astype(float)
    if inhibition == "paper":
        w = -0.5 * tau * kappa.T - 0.25 * tau * kappa
    elif inhibition == "code":
        second = (kappa @ kappa > 0).astype(float)
        np.fill_diagonal(second, 0.0)
        w = -0.5 * tau * kappa - 0.25 * tau * second
    else:
        raise ValueError(f"basis inhibition must be 'paper' or 'code', got {inhibition!r}")
    np.fill_diagonal(w, tau)
    return w


def transition_parts(
    s: Structure, k: NeuronConstants, inhibition: BasisInhibition
) -> tuple[np.ndarray | sp.csr_array, np.ndarray | sp.csr_array]:
    """(F, T) with A = F + diag(τ_rows) T the stacked affine part of the
    recurrent layers, pre = A x, for per-neuron τ (τ_rows = [0, τ, τ], the
    C rows not depending on it).

    The state is x = [C, B, I, 1] (3N + 1, the last entry a constant 1 that
    carries the biases). Rows are ordered [C, B, I]:

    - C_pre = w_CC C + w_CB B + w_CI ⊙ I + b       (then σ)
    - B_pre = w_BC C + (1 − τ) B                    (then ReLU, capped at 1)
    - I_pre = w_IC C + (1 − τ) I − 1                (then + τ I', ReLU)
    """
    n = s.n_neurons
    eye, zero = sp.eye_array(n, format="csr"), sp.csr_array((n, n))
    bias = np.concatenate([np.full(n, k.bias), np.zeros(n), np.full(n, -1.0)])[:, None]
    fixed = sp.block_array(
        [
            [sp.csr_array(w_cc(s, k)), sp.csr_array(w_cb(s, k)), sp.diags_array(w_ci(s, k))],
            [None, eye, None],
            [sp.csr_array(w_ic(s)), None, eye],
        ]
    )
    per_tau = sp.block_array(
        [
            [zero, None, None],
            [sp.csr_array(w_bc(s, 1.0, inhibition)), -eye, None],
            [None, None, -eye],
        ]
    )
    f = sp.hstack([fixed, sp.csr_array(bias)], format="csr")
    t = sp.hstack([per_tau, sp.csr_array((3 * n, 1))], format="csr")
    return (f.toarray(), t.toarray()) if n <= DENSE_LIMIT else _on_one_pattern(f, t)


def _on_one_pattern(f: sp.csr_array, t: sp.csr_array) -> tuple[sp.csr_array, sp.csr_array]:
    """F and T on the entries of F + diag(τ_rows) T, in the order scipy's sum
    stores them (set by the structure alone, at any τ in (0, 1)), T's absent
    ones as 0: a retime is then one scaled add on their data, and A's
    mat-vec sums in the same order as the sum's."""
    n = f.shape[0] // 3
    half = np.concatenate([np.zeros(n), np.full(2 * n, 0.5)])
    pattern = sp.csr_array(f + sp.diags_array(half) @ t)
    rows = np.repeat(np.arange(pattern.shape[0]), np.diff(pattern.indptr))
    at = (pattern.indices, pattern.indptr)

    def on_pattern(m: sp.csr_array) -> sp.csr_array:
        values = np.asarray(m[rows, pattern.indices], dtype=float).ravel()
        return sp.csr_array((values, *at), shape=pattern.shape)

    return on_pattern(f), on_pattern(t)


def retimed(
    parts: tuple[np.ndarray | sp.csr_array, np.ndarray | sp.csr_array], tau: np.ndarray
) -> np.ndarray | sp.csr_array:
    """A = F + diag(τ_rows) T for per-neuron ``tau`` (N). Sparse parts share
    one pattern (:func:`transition_parts`), so A's entries are F's plus τ_row
    times T's; none of them is 0 (a B or I row's own entry is 1 − τ, the
    others τ w or fixed), so A holds exactly the entries of F + diag(τ_rows) T."""
    f, t = parts
    rows = np.concatenate([np.zeros(tau.size), tau, tau])
    if isinstance(f, np.ndarray):
        return f + rows[:, None] * t
    data = f.data + np.repeat(rows, np.diff(f.indptr)) * t.data
    return sp.csr_array((data, f.indices, f.indptr), shape=f.shape)


def transition_matrix(
    s: Structure, tau: float | np.ndarray, k: NeuronConstants, inhibition: BasisInhibition
) -> np.ndarray | sp.csr_array:
    """The stacked affine part A of the recurrent layers at ``tau`` (one
    value, or one per neuron): see :func:`transition_parts`."""
    return retimed(transition_parts(s, k, inhibition), np.broadcast_to(tau, (s.n_neurons,)))


sigmoid = expit
"""σ(x) = 1 / (1 + e^{−x}) (scipy's overflow-safe ufunc)."""
