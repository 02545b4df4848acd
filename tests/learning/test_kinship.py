"""Kin sharing (``LearnerConfig.kin_sharing``): a skill grown for a condition
its source's gait still walks shares the source family's motor weights and τ
after every update; a skill grown for a conflicting condition learns alone;
the families are kept through a resume."""

from types import SimpleNamespace

import numpy as np
import pytest

from gollum.experiments.presets import default_config
from gollum.learning.config import LearnerConfig
from gollum.learning.kinship import Kinship
from gollum.learning.loop import advance, reopen, start
from gollum.learning.run_config import settings


def episodes(*rewards: float) -> list:
    return [SimpleNamespace(r=np.full(10, r)) for r in rewards]


@pytest.mark.parametrize(
    ("source", "now", "joins"),
    [(0, 0.3, True), (0, 0.21, True), (0, 0.19, False), (0, -0.5, False), (-1, 0.4, False)],
)
def test_a_new_skill_joins_its_sources_family_only_where_the_gait_still_walks(source, now, joins):
    kin = Kinship(share=0.5)
    assert kin.grow(source, episodes(0.4, 0.4, now)) == joins
    assert kin.kin(1) == ([0] if joins else [])
    assert kin.kin(0) == ([1] if joins else [])


def test_families_are_transitive_and_separate():
    kin = Kinship(share=0.5)
    kin.grow(0, episodes(0.4, 0.3))  # 1 joins 0
    kin.grow(-1, episodes(0.4, -0.3))  # 2 alone (blank)
    kin.grow(1, episodes(0.4, 0.4))  # 3 joins 1, hence 0
    kin.grow(2, episodes(0.4, 0.4))  # 4 joins 2
    assert kin.kin(3) == [0, 1]
    assert kin.kin(4) == [2]


def test_hand_on_gives_the_skills_rows_and_tau_to_its_kin_only():
    kin = Kinship(share=0.5, skills=1)
    kin.grow(0, episodes(0.4, 0.4))
    kin.grow(-1, episodes(0.4, -0.4))
    rows = lambda k: slice(4 * k, 4 * k + 4)  # noqa: E731
    theta = np.repeat(np.arange(3.0), 4)[:, None] * np.ones((1, 2))
    sigma = theta + 10
    timing = SimpleNamespace(theta=np.array([[0.1], [0.2], [0.3]]), sigma=np.full((3, 1), 0.05))
    timing.sigma[1] = 0.01
    new_theta, new_sigma = kin.hand_on(np.array([1, 1, -1]), (theta, sigma), timing, rows)
    np.testing.assert_array_equal(new_theta[rows(0)], theta[rows(1)])
    np.testing.assert_array_equal(new_sigma[rows(0)], sigma[rows(1)])
    np.testing.assert_array_equal(new_theta[rows(2)], theta[rows(2)])  # not kin
    np.testing.assert_array_equal(timing.theta[:, 0], [0.2, 0.2, 0.3])
    np.testing.assert_array_equal(timing.sigma[:, 0], [0.01, 0.01, 0.05])
    assert theta[0, 0] == 0.0  # the arrays handed in are not edited


def test_the_skill_selected_longest_sets_its_familys_pattern():
    kin = Kinship(share=0.5)
    kin.grow(0, episodes(0.4, 0.4))
    rows = lambda k: slice(4 * k, 4 * k + 4)  # noqa: E731
    theta = np.repeat(np.arange(2.0), 4)[:, None] * np.ones((1, 2))
    timing = SimpleNamespace(theta=np.array([[0.1], [0.2]]), sigma=np.full((2, 1), 0.05))
    for selected, expected in (
        ([0, 1, 1], 1.0),
        ([0, 0, 1], 0.0),
        ([1, 0], 1.0),
    ):  # a tie: the later skill
        t = SimpleNamespace(theta=timing.theta.copy(), sigma=timing.sigma.copy())
        new, _ = kin.hand_on(np.array(selected), (theta, theta), t, rows)
        np.testing.assert_array_equal(new, expected)
        assert t.theta[0, 0] == t.theta[1, 0] == (0.2 if expected else 0.1)


def test_kin_sharing_needs_neurogenesis_and_is_left_out_of_settings_while_off():
    off = settings(default_config("slopes", seed=0))
    on = settings(default_config("slopes", seed=0, ablation="kin-sharing"))
    assert not {"kin_sharing", "kin_share"} & set(off["learner"])
    assert on["learner"]["kin_sharing"] is True
    with pytest.raises(ValueError, match="kin_sharing needs neurogenesis"):
        LearnerConfig(kin_sharing=True, neurogenesis=False)
    with pytest.raises(ValueError, match="kin_share"):
        LearnerConfig(kin_sharing=True, kin_share=0.0)


def test_a_run_keeps_each_family_on_one_motor_pattern_through_a_resume(tmp_path):
    config = default_config("directions", seed=1, ablation="kin-sharing", scale=0.2)
    run = start(config, tmp_path)
    advance(run, until=3 * config.schedule.episodes // 4, progress=False)
    family = list(run.learner.kinship.family)
    run.close()
    run = reopen(tmp_path)  # the families come back with the checkpoint
    assert run.learner.kinship.family == family
    advance(run, progress=False)
    learner, rows = run.learner, run.learner.net.structure.neurons
    skills = learner.net.n_subnetworks
    families = {tuple(sorted([k, *learner.kinship.kin(k)])) for k in range(skills)}
    assert skills > len(families) > 1  # some skills share, some learn alone
    for members in families:
        first = members[0]
        for k in members[1:]:
            np.testing.assert_array_equal(learner.theta_M[rows(k)], learner.theta_M[rows(first)])
            assert learner.net.taus[k] == learner.net.taus[first]
    one, alone = max(families, key=len), min(families, key=len)
    assert not np.array_equal(learner.theta_M[rows(one[0])], learner.theta_M[rows(alone[0])])
    run.close()
