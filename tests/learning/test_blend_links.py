"""Blend links (``LearnerConfig.supplementary.links="blend"``): W_PM's cross
blocks stay α I through exploration, updates and growth, only between kin
(the blocks of skills that are not kin stay 0), own blocks are never
touched, and the default learns every cross weight as before."""

from types import SimpleNamespace

import numpy as np
import pytest

from gollum.experiments.presets import default_config
from gollum.learning.config import LearnerConfig
from gollum.learning.kinship import Kinship
from gollum.learning.links import BlendLinks, tied
from gollum.learning.loop import advance, start
from gollum.learning.pgpe import PGPE, Sample
from gollum.learning.run_config import settings

P = 4


def blocks(x: np.ndarray) -> list[tuple[int, int, np.ndarray]]:
    k = len(x) // P
    return [(i, j, x[P * i : P * i + P, P * j : P * j + P]) for i in range(k) for j in range(k)]


def is_scaled_identity(b: np.ndarray) -> bool:
    return np.array_equal(b, b[0, 0] * np.eye(P))


def test_tied_keeps_own_blocks_and_makes_each_cross_block_its_diagonal_mean():
    x = np.random.default_rng(0).normal(size=(3 * P, 3 * P))
    t = tied(x)
    for i, j, b in blocks(t):
        original = x[P * i : P * i + P, P * j : P * j + P]
        if i == j:
            np.testing.assert_array_equal(b, original)
        else:
            assert is_scaled_identity(b)
            assert b[0, 0] == pytest.approx(np.trace(original) / P)
    np.testing.assert_array_equal(tied(t), t)


def kin_of_three() -> Kinship:
    """Skill 1 kin of 0; skill 2 alone."""
    kin = Kinship(share=0.5)
    kin.grow(0, [SimpleNamespace(r=np.full(5, r)) for r in (0.4, 0.4)])
    kin.grow(-1, [SimpleNamespace(r=np.full(5, r)) for r in (0.4, -0.4)])
    return kin


def test_exploration_draws_one_value_per_block_of_kin_and_none_elsewhere():
    links = BlendLinks(PGPE(1.0, 1.0, 1.0, 1.0, 0.01, 1.0), kin_of_three())
    eps = links.explore(np.full((3 * P, 3 * P), 0.1), np.random.default_rng(1))
    kin = {(0, 1), (1, 0)}
    for i, j, b in blocks(eps):
        if i != j:
            assert is_scaled_identity(b)
            assert (b[0, 0] != 0) == ((i, j) in kin)
    assert eps[0, P] != eps[P, 0]  # independent across blocks


def test_an_update_moves_the_blocks_of_kin_only():
    kin = kin_of_three()
    links = BlendLinks(PGPE(1.0, 1.0, 1.0, 1.0, 0.01, 1.0), kin)
    n = 3 * P
    rng = np.random.default_rng(2)
    noise = [tied(rng.normal(0, 0.1, (n, n))) for _ in range(3)]  # every block drawn
    samples = [
        Sample(np.ones((5, n)), np.ones((5, n)), np.full(5, a), e)
        for a, e in zip((1.0, -1.0, 0.5), noise, strict=True)
    ]
    theta = np.eye(n)
    new, _ = links.update(theta, np.full((n, n), 0.1), samples, ~np.eye(n, dtype=bool))
    for i, j, b in blocks(new):
        if i != j:
            assert is_scaled_identity(b)
            assert (b[0, 0] != 0) == ({i, j} == {0, 1})


def test_a_run_keeps_every_cross_block_a_blend_and_learns_it(tmp_path):
    blend = LearnerConfig.from_dict(
        {
            "supplementary.links": "blend",
            "supplementary.sigma": 0.1,
            "supplementary.sigma_max": 0.2,
            "supplementary.lr": 0.1,
        }
    )
    config = default_config("slopes-dysfunction", seed=1, scale=0.2, learner=blend)
    run = start(config, tmp_path)
    advance(run, progress=False)
    theta = run.learner.theta_PM
    assert run.learner.net.n_subnetworks >= 2
    together = run.learner.kinship.together()
    cross = [(together[i, j], b) for i, j, b in blocks(theta) if i != j]
    assert all(is_scaled_identity(b) for _, b in cross)
    assert any(b[0, 0] != 0 for kin, b in cross if kin)  # learned between kin
    assert all(b[0, 0] == 0 for kin, b in cross if not kin)
    assert not all(kin for kin, _ in cross)  # some skills are not kin
    assert all(np.array_equal(b, np.eye(P)) for i, j, b in blocks(theta) if i == j)
    run.close()


def test_the_papers_links_stay_the_default_and_out_of_the_settings():
    assert LearnerConfig().supplementary.links == "weights"
    assert "links" not in settings(default_config("slopes", seed=0))["learner"]["supplementary"]
    with pytest.raises(ValueError, match=r"supplementary\.links"):
        LearnerConfig.from_dict({"supplementary.links": "mixed"})
