"""Statistics as the RL field reports them (Agarwal et al., "Deep
Reinforcement Learning at the Edge of the Statistical Precipice", NeurIPS
2021, and its library rliable).

- The interquartile mean (IQM: the mean of the middle 50 % of runs) with a
  stratified-bootstrap 95 % confidence interval;
- the difference of two methods' IQMs with its bootstrap 95 % CI (resampling
  each method's runs), which decides the words: **ahead** only when the CI
  lies above 0, **behind** when below, **level** otherwise;
- the probability of improvement P(X > Y) (the Mann-Whitney statistic) with
  its CI;
- Welch's t-test p where a p-value is quoted.

Scores are arrays of runs × tasks (here: seeds × 1, one sequence at a time).
The bootstrap is seeded, so a table regenerates identically.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy import stats

REPS = 2000
"""Bootstrap resamples."""
SEED = 0


def _scores(x: Any) -> np.ndarray:  # noqa: ANN401 - a sequence of runs, or runs × tasks
    a = np.asarray(x, dtype=float)
    a = a[:, None] if a.ndim == 1 else a
    if a.ndim != 2 or len(a) < 2 or not np.isfinite(a).all():
        raise ValueError(f"need at least 2 finite runs (runs × tasks), got shape {a.shape}")
    return a


def _resamples(a: np.ndarray, seed: int) -> np.ndarray:
    """``REPS`` stratified-bootstrap resamples of the runs ``a`` (runs ×
    tasks): within each task, the runs drawn with replacement, as rliable's
    ``StratifiedBootstrap`` draws them (which, through arch, takes seconds
    per call; this is one NumPy draw). Shape REPS × runs × tasks."""
    rng = np.random.default_rng(seed)
    n, tasks = a.shape
    rows = rng.integers(0, n, size=(REPS, n, tasks))
    return np.take_along_axis(np.broadcast_to(a, (REPS, n, tasks)), rows, axis=1)


def _iqms(resamples: np.ndarray) -> np.ndarray:
    """rliable's ``aggregate_iqm`` of each resample (the 25 %-trimmed mean
    over runs and tasks), vectorised: REPS values."""
    return stats.trim_mean(resamples.reshape(len(resamples), -1), 0.25, axis=1)


def _improvements(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """rliable's ``probability_of_improvement`` (per task P(X > Y) + ½ P(X = Y),
    the Mann-Whitney U over n·m, averaged over tasks) of each pair of
    resamples, vectorised: REPS values."""
    greater = (x[:, :, None, :] > y[:, None, :, :]).mean(axis=(1, 2))
    ties = (x[:, :, None, :] == y[:, None, :, :]).mean(axis=(1, 2))
    return (greater + 0.5 * ties).mean(axis=1)


def iqm(x: Any) -> dict[str, float]:  # noqa: ANN401
    """IQM of the runs and its stratified-bootstrap 95 % CI."""
    from rliable import metrics

    a = _scores(x)
    lo, hi = np.percentile(_iqms(_resamples(a, SEED)), [2.5, 97.5])
    return {"iqm": float(metrics.aggregate_iqm(a)), "lo": float(lo), "hi": float(hi)}


def difference(x: Any, y: Any) -> dict[str, Any]:  # noqa: ANN401
    """IQM(x) − IQM(y) with its bootstrap 95 % CI (the two methods' runs
    resampled independently), P(x > y) with its CI, Welch's p, and the
    verdict (ahead / level / behind)."""
    from rliable import metrics

    a, b = _scores(x), _scores(y)
    ra, rb = _resamples(a, SEED), _resamples(b, SEED + 1)
    lo, hi = np.percentile(_iqms(ra) - _iqms(rb), [2.5, 97.5])
    better = np.percentile(_improvements(ra, rb), [2.5, 97.5])
    return {
        "difference": float(metrics.aggregate_iqm(a) - metrics.aggregate_iqm(b)),
        "lo": float(lo),
        "hi": float(hi),
        "p_improvement": float(metrics.probability_of_improvement(a, b)),
        "p_improvement_ci": [float(v) for v in better],
        "welch_p": float(stats.ttest_ind(a.ravel(), b.ravel(), equal_var=False).pvalue),
        "verdict": verdict(float(lo), float(hi)),
    }


def verdict(lo: float, hi: float) -> str:
    """``ahead`` if the CI of a difference lies above 0, ``behind`` if below, else ``level``."""
    return "ahead" if lo > 0 else "behind" if hi < 0 else "level"
