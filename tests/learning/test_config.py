"""The learner's config: nested groups, one loader for every spelling and
version, and a clear error for a key it does not know."""

import json
from dataclasses import asdict

import pytest

from gollum.envs.conditions import Condition, Schedule
from gollum.learning.config import LearnerConfig, Search, leaves
from gollum.learning.run_config import RunConfig, settings
from gollum.learning.versions import BEFORE, RENAMED


def test_one_setting_has_one_value_however_it_is_spelled():
    spellings = [
        {"growth": {"patience": 3}, "tau": {"sigma": 0.02}, "primary": {"step_clip": 0.2}},
        {"growth.patience": 3, "tau.sigma": 0.02, "primary.step_clip": 0.2},
        {"growth_patience": 3, "tau_sigma": 0.02, "step_clip": 0.2},  # version 1's names
    ]
    configs = [LearnerConfig.from_dict(s) for s in spellings]
    assert configs[0] == configs[1] == configs[2]
    c = configs[0]
    assert (c.growth.patience, c.tau.sigma, c.primary.step_clip) == (3, 0.02, 0.2)
    assert c.growth.memory == LearnerConfig().growth.memory  # the rest of a group stays
    assert c.updated({"growth.memory": 4}).growth == c.growth.__class__(patience=3, memory=4)


def test_every_flat_name_of_version_1_has_a_place_and_every_place_a_name():
    places = {name for name, _ in leaves(LearnerConfig())}
    assert set(RENAMED.values()) <= places
    grouped = {p for p in places if "." in p}
    assert grouped == set(RENAMED.values())  # no group field without its old name
    for old, new in RENAMED.items():
        value = dict(leaves(LearnerConfig()))[new]
        assert LearnerConfig.from_dict({old: value}) == LearnerConfig()


def test_a_file_of_version_1_reads_as_it_meant_and_writes_as_version_2():
    flat = {old: dict(leaves(LearnerConfig()))[new] for old, new in RENAMED.items()}
    for name in BEFORE:  # a field such a file lacks means what it meant then
        flat.pop(name, None)
    config = RunConfig(Schedule.constant(Condition(), 2))
    d = config.to_json() | {"learner": {**flat, "reward": "cot"}}
    again = RunConfig.from_json(d)
    assert again.learner.growth.patience == BEFORE["growth_patience"]
    assert again.learner.growth.rule == BEFORE["growth"] and again.learner.reward == "cot"
    written = json.loads(json.dumps(again.to_json()))["learner"]
    assert written["growth"]["patience"] == 1 and "growth_patience" not in written
    assert settings(d)["learner"] == settings(again)["learner"]  # one meaning, either file


def test_groups_are_typed_and_unknown_keys_are_named():
    assert isinstance(LearnerConfig().primary, Search)
    assert asdict(LearnerConfig())["supplementary"]["links"] == "weights"
    with pytest.raises(ValueError, match=r"growth\.patiense"):
        LearnerConfig.from_dict({"growth.patiense": 1})
    with pytest.raises(ValueError, match=r"LearnerConfig\.growth\.rule is a value"):
        LearnerConfig.from_dict({"growth": {"rule": "paper"}, "growth.rule.x": 1})
    with pytest.raises(ValueError, match=r"LearnerConfig\.primary is a group"):
        LearnerConfig.from_dict({"primary": 0.3})
    with pytest.raises(ValueError, match=r"LearnerConfig\.tau\.sigma must be float"):
        LearnerConfig.from_dict({"tau": {"sigma": "fast"}})
