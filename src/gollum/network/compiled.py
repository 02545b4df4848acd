"""The network's control step in compiled code (numba), for the robot's computer.

:func:`step` computes what :meth:`gollum.network.control.GollumNetwork.step`
computes — Eqs. (ip1), (ip2), (zpg), (tb), (pmn), (mn), with the same
winner-take-all selection, restart rule and active-basis gather — in one
compiled call instead of about twenty NumPy calls. It agrees with the NumPy
step (the reference) to rounding: a sum may be taken in another order
(BLAS's dot products against a loop), so the two are not bit for bit the
same, and a learning run on one is not the same run as on the other.
Every committed result is the NumPy step's; this path is chosen at run time
(``GOLLUM_COMPILED=1``, :func:`requested`), never by a run's config.

numba (https://numba.pydata.org) is an optional dependency (the ``compiled``
extra); :func:`kernel` says clearly when it is missing.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.sparse as sp

from gollum.network.layers import ACTIVE, SPARSE_SHARE, TINY
from gollum.network.structure import NEURONS_PER_SUBNETWORK as R

VARIABLE = "GOLLUM_COMPILED"
"""The environment variable that chooses the compiled step (``1``) for every
network a process builds."""


def requested() -> bool:
    """Whether ``GOLLUM_COMPILED`` asks for the compiled step (``1``, ``true``
    or ``yes``; unset, ``0``, ``false`` or ``no``: the NumPy step)."""
    value = os.environ.get(VARIABLE, "").strip().lower()
    if value in ("", "0", "false", "no"):
        return False
    if value in ("1", "true", "yes"):
        return True
    raise ValueError(f"{VARIABLE} must be 1 or 0, got {value!r}")


_KERNEL: Callable[..., Any] | None = None
REASSOCIATE = {"reassoc", "contract"}
"""LLVM may reorder and fuse the sums (vectorised dot products); nothing
else of fast-math: NaN and infinity keep their meaning, so a non-finite
weight still stops the step with its error."""


def kernel() -> Callable[..., Any]:
    """The compiled :func:`step`: built on a process's first use (≈ 3 s),
    from numba's cache on disk in later processes (≈ 0.5 s)."""
    global _KERNEL
    if _KERNEL is None:
        try:
            import numba
        except ImportError as e:
            raise ImportError(
                f"{VARIABLE}=1 needs numba: pip install 'gollum-locomotion[compiled]'"
            ) from e
        _KERNEL = numba.njit(cache=True, nogil=True, fastmath=REASSOCIATE)(step)
    return _KERNEL


def csr(a: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # noqa: ANN401 - dense or sparse
    """A (a dense array or a SciPy sparse one) as the CSR arrays :func:`step`
    takes: row pointers, column indices (64-bit), values."""
    m = sp.csr_array(a)
    return m.indptr.astype(np.int64), m.indices.astype(np.int64), m.data


def step(  # noqa: PLR0913 - every array of one step, by name
    a_ptr: np.ndarray,
    a_idx: np.ndarray,
    a_val: np.ndarray,
    x: np.ndarray,
    tau: np.ndarray,
    fb: np.ndarray,
    fb_bar: np.ndarray,
    smoothing: float,
    w_ip: np.ndarray,
    b_ip: np.ndarray,
    w_pm: np.ndarray,
    w_m: np.ndarray,
    joints: np.ndarray,
    clip: bool,
    restart: float,
    gather: bool,
) -> tuple[int, bool, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One control step on the state ``x`` = [C, B, I, 1] (updated in place;
    so is FB̄ ``fb_bar`` when ``smoothing`` > 0).

    A = (``a_ptr``, ``a_idx``, ``a_val``) in CSR form; ``joints``: the rows
    g, q₀, q_lo, q_hi of the output (q clipped to the limits if ``clip``);
    ``gather``: take W_PM's active columns only when fewer than 1/8 of the
    bases are active (the NumPy step's rule above its dense limit). Returns
    (the selected subnetwork k, whether the C layer needs the deadlock
    test, raw = W_PM B, M, q, I'), I' empty for one subnetwork.
    """
    n = tau.size
    k_count = n // R
    if smoothing > 0.0:  # FB̄ ← FB̄ + (FB − FB̄)/T
        for f in range(fb.size):
            fb_bar[f] += (fb[f] - fb_bar[f]) * smoothing
    src = fb_bar if smoothing > 0.0 else fb
    ip = np.empty(n if k_count > 1 else 0)
    k = 0
    if k_count > 1:  # I' = σ(W_Ip FB + b_Ip) (ip1); S: the best mean over a ring
        for i in range(n):
            acc = 0.0
            for f in range(src.size):
                acc += w_ip[i, f] * src[f]
            ip[i] = 1.0 / (1.0 + np.exp(-(acc + b_ip[i])))  # σ, 0 or 1 at the ends
        best = -1.0
        for ring in range(k_count):
            mean = 0.0
            for i in range(R * ring, R * ring + R):
                mean += ip[i]
            mean /= R
            if mean > best:
                best, k = mean, ring
    pre = np.empty(3 * n)
    for r in range(3 * n):  # pre = A x
        acc = 0.0
        for j in range(a_ptr[r], a_ptr[r + 1]):
            acc += a_val[j] * x[a_idx[j]]
        pre[r] = acc
    top, total = -np.inf, 0.0
    for i in range(n):  # C (zpg), B (tb), I (ip2) with τ S for the selected ring
        c = 1.0 / (1.0 + np.exp(-pre[i]))
        x[i] = c
        top = max(top, c)
        total += c
        x[n + i] = min(max(pre[n + i], 0.0), 1.0)
        drive = tau[i] if i // R == k else 0.0
        x[2 * n + i] = max(pre[2 * n + i] + drive, 0.0)
    check = False
    if top < restart:
        x[0] = 1.0
    elif total - top > 0.5:
        check = True
    bases = x[n : 2 * n].copy()
    active = 0
    for col in range(n):
        if bases[col] > ACTIVE:
            active += 1
    if gather and active * SPARSE_SHARE < n:  # raw = W_PM B (pmn), the active columns
        raw = np.zeros(n)
        for col in range(n):
            if bases[col] > ACTIVE:
                for i in range(n):
                    raw[i] += w_pm[i, col] * bases[col]
    else:
        raw = np.dot(w_pm, bases)
    s = 0.0
    for i in range(n):
        s += raw[i]
    if abs(s) <= TINY:
        s = TINY
    m = np.empty(joints.shape[1])
    q = np.empty(joints.shape[1])
    for j in range(m.size):  # M = tanh(g ⊙ W_Mᵀ raw / Σraw), q = q₀ + M (mn)
        u = 0.0
        for i in range(n):
            u += raw[i] * w_m[i, j]
        m[j] = np.tanh(u * (joints[0, j] / s))
        q[j] = joints[1, j] + m[j]
        if clip:
            q[j] = min(max(q[j], joints[2, j]), joints[3, j])
    return k, check, raw, m, q, ip
