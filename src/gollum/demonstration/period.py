"""A demonstration's period and the τ whose ring follows it (step 1 of
:mod:`gollum.demonstration.fit`, "Timing")."""

from __future__ import annotations

import numpy as np

from gollum.network.timing import ring_period

TAU_RANGE = (0.02, 0.9)
"""The τ searched for the demonstration's period (about 14 to 110 steps)."""


def demo_period(q: np.ndarray, context: np.ndarray | None = None) -> float:
    """The demonstration's period (samples).

    A rough period P₀ is the peak of the first positive lobe of the mean
    autocorrelation of the joint angles after the lag where it turns negative. It is refined on the
    mean squared difference between q[t] and q[t + m P] (q interpolated
    linearly between samples) over the pairs that share their context (one
    part of the demonstration, not two): P within ±1 of P₀ to 0.005 samples,
    m the largest multiple that still leaves a period of such pairs, so the
    error of P is divided by m."""
    x = np.asarray(q, dtype=float) - np.mean(q, axis=0)
    n = len(x)
    spectrum = np.fft.rfft(x, 2 * n, axis=0)
    ac = np.fft.irfft(np.abs(spectrum) ** 2, axis=0)[:n].sum(axis=1)
    ac = ac / np.maximum(np.arange(n, 0, -1), 1)  # unbiased
    negative = np.flatnonzero(ac < 0)
    if ac[0] <= 1e-12 or negative.size == 0 or negative[0] >= n // 2:
        raise ValueError("the demonstration shows no periodic motion (no autocorrelation peak)")
    lobe = negative[0] + np.flatnonzero(ac[negative[0] :] > 0)  # the next positive lobe
    if lobe.size == 0 or lobe[0] >= n // 2:
        raise ValueError("the demonstration shows no periodic motion (no autocorrelation peak)")
    end = lobe[0] + (np.flatnonzero(ac[lobe[0] :] < 0)[:1].tolist() or [n // 2 - lobe[0]])[0]
    rough = lobe[0] + int(np.argmax(ac[lobe[0] : end]))
    ctx = np.zeros((n, 0)) if context is None else np.asarray(context)
    m = max(
        (k for k in range(1, n // rough) if np.sum(_same(ctx, k * rough + 1)) >= rough),
        default=1,
    )
    grid = np.arange(rough - 1.0, rough + 1.0, 0.005)
    return float(grid[np.argmin([_difference(x, ctx, m * p) for p in grid])])


def _same(ctx: np.ndarray, lag: int) -> np.ndarray:
    """t whose context equals t + lag's."""
    return np.all(ctx[lag:] == ctx[:-lag], axis=1)


def _difference(x: np.ndarray, ctx: np.ndarray, lag: float) -> float:
    """Mean ‖x(t + lag) − x(t)‖² over the t whose context is the same up to
    t + lag (x linearly interpolated between samples)."""
    i = int(lag)
    f = lag - i
    n = len(x) - i - 1
    if n < 1:
        return float("inf")
    shifted = (1 - f) * x[i : i + n] + f * x[i + 1 : i + 1 + n]
    same = _same(ctx, i + 1)[:n] & _same(ctx, max(i, 1))[:n]
    d = np.sum(np.square(shifted - x[:n]), axis=1)
    return float(d[same].mean()) if same.any() else float("inf")


def match_tau(period: float, rings: int) -> float:
    """The τ whose ring period is nearest ``period`` steps in a network of
    ``rings`` (one, or two and more: :func:`probe`).

    The ring locks to a whole number of steps per cycle over a range of τ
    (at two rings, exactly 20 steps for τ from 0.220 to 0.234); a τ at the
    edge of such a range slips a step every few cycles. So bisection (the
    period falls as τ rises; bracketed around period ≈ 9.3 + 2.16/τ, a fit
    of this ring's periods) finds the nearest period, two more bisections
    the edges of the τ range that gives it, and its middle is returned."""
    guess = 2.16 / max(period - 9.3, 1e-3)  # the inverse of cycle_steps
    lo, hi = max(TAU_RANGE[0], 0.7 * guess), min(TAU_RANGE[1], 1.4 * guess)
    while lo > TAU_RANGE[0] and ring_period(lo, rings) < period:
        lo = max(TAU_RANGE[0], 0.7 * lo)
    while hi < TAU_RANGE[1] and ring_period(hi, rings) > period:
        hi = min(TAU_RANGE[1], 1.4 * hi)
    longest, shortest = ring_period(lo, rings), ring_period(hi, rings)
    if not shortest - 0.5 <= period <= longest + 0.5:
        raise ValueError(
            f"the demonstration's period ({period:.1f} samples) is outside what the ring can "
            f"follow (about {shortest:.1f} … {longest:.1f} samples per cycle)"
        )
    for _ in range(10):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ring_period(mid, rings) > period else (lo, mid)
    near = min((lo, hi), key=lambda t: abs(ring_period(t, rings) - period))
    locked = ring_period(near, rings)

    def edge(far: float) -> float:
        inside, outside = near, far
        for _ in range(5):
            mid = (inside + outside) / 2
            same = abs(ring_period(mid, rings) - locked) < 1e-9
            inside, outside = (mid, outside) if same else (inside, mid)
        return inside

    return (edge(max(TAU_RANGE[0], 0.9 * near)) + edge(min(TAU_RANGE[1], 1.1 * near))) / 2
