"""The field's statistics (rliable): IQM, bootstrap CIs, P(improvement), and
the words they allow (ahead / level / behind)."""

import numpy as np
import pytest
from rliable import metrics

from gollum.experiments import statistics as st


def test_the_bootstrap_statistics_are_rliables():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(5, 3)), rng.normal(0.2, 1.0, size=(5, 3))
    ra, rb = st._resamples(a, 0)[:50], st._resamples(b, 1)[:50]
    np.testing.assert_allclose(st._iqms(ra), [metrics.aggregate_iqm(x) for x in ra])
    np.testing.assert_allclose(
        st._improvements(ra, rb),
        [metrics.probability_of_improvement(x, y) for x, y in zip(ra, rb, strict=True)],
    )
    for r in ra[:5]:  # every resample draws each task's runs from that task's runs
        for task in range(3):
            assert set(r[:, task]) <= set(a[:, task])


def test_the_verdict_follows_the_confidence_interval_of_the_difference():
    rng = np.random.default_rng(1)
    a = rng.normal(1.0, 0.1, 5)
    far, near = a - 1.0, a + rng.normal(0, 0.1, 5)
    ahead = st.difference(a, far)
    assert ahead["verdict"] == "ahead" and ahead["lo"] > 0 and ahead["p_improvement"] == 1.0
    assert st.difference(far, a)["verdict"] == "behind"
    level = st.difference(a, near)
    assert level["verdict"] == "level" and level["lo"] < 0 < level["hi"]
    assert st.difference(a, near) == level, "seeded: a table regenerates identically"
    interval = st.iqm(a)
    assert interval["lo"] <= interval["iqm"] <= interval["hi"]


def test_too_few_or_non_finite_runs_are_refused():
    with pytest.raises(ValueError, match="at least 2 finite runs"):
        st.iqm([1.0])
    with pytest.raises(ValueError, match="at least 2 finite runs"):
        st.difference([1.0, np.nan], [0.0, 1.0])
