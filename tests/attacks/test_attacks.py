"""What others send, turned against gollum (:mod:`gollum.attacks`): each
attack class gets nothing through. The classes with tests of their own
elsewhere: controllers (test_baselines_deep), links (test_links), ids
(test_untrusted_ids), ROS messages (test_ros)."""

import pytest

from gollum.attacks import ATTACKS, misread_runs
from gollum.envs.conditions import Condition, Schedule
from gollum.learning.loop import RunConfig, learn

CHEAP = {
    "results lost to a second budget": 0,
    "non-finite numbers in written JSON": 0,
    "fuzz: damaged demonstrations": 100,
    "fuzz: damaged results files": 100,
    "fuzz: settings": 500,
}


@pytest.mark.parametrize("name", sorted(CHEAP))
def test_an_attack_class_gets_nothing_through(name, tmp_path):
    tally = ATTACKS[name](tmp_path, CHEAP[name])
    assert tally.tried >= max(CHEAP[name], 4)
    assert tally.through == 0, tally.examples


def test_an_edited_config_or_a_crafted_checkpoint_is_never_resumed(tmp_path):
    run = tmp_path / "run"
    learn(RunConfig(Schedule.constant(Condition(), 4), seed=5), run, progress=False)
    tally = misread_runs(run, tmp_path / "edited")
    assert tally.tried == 15 and tally.through == 0, tally.examples
