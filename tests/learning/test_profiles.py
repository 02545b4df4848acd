"""Named profiles: the paper's mechanism as written, one option away."""

import json
from dataclasses import replace

import numpy as np
import pytest

from gollum.cli import main
from gollum.experiments.presets import default_config
from gollum.learning.learner import GollumLearner
from gollum.learning.loop import RunConfig
from gollum.learning.profiles import PROFILES, profile
from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, fit_selection


def linked(kappa: np.ndarray, a: int, b: int) -> bool:
    """Whether rings a and b have a transition between them (either way)."""
    ra, rb = slice(4 * a, 4 * a + 4), slice(4 * b, 4 * b + 4)
    return bool(kappa[ra, rb].any() or kappa[rb, ra].any())


@pytest.mark.parametrize("links", ["all", "tree"])
def test_a_tree_links_a_new_ring_only_with_its_parent(links):
    net = GollumNetwork(2, OutputSpec.uniform(3), NetworkConfig(links=links))
    net.grow(0)  # ring 1 from ring 0
    net.grow(1, parent=1)  # ring 2 from ring 1, ring 1 active
    kappa = net.structure.kappa
    assert linked(kappa, 0, 1) and linked(kappa, 1, 2)
    assert linked(kappa, 0, 2) == (links == "all")


@pytest.mark.parametrize("transfer", ["previous", "first"])
def test_under_the_paper_profile_the_learner_grows_a_tree_from_the_active_skill(transfer):
    """The new ring hangs from the previously active skill, whichever skill
    its weights were copied from (naive initialisation copies skill 0)."""
    cfg = default_config("slopes", profile="paper")
    cfg = replace(cfg, learner=cfg.learner.updated({"growth.transfer": transfer}))
    net = GollumNetwork(2, OutputSpec.uniform(3), cfg.network)
    templates = np.array([[0.3, 0.0], [0.0, 0.3]])
    net.params.W_O[:4] = templates[0]
    net.grow(0)
    net.params.W_O[4:8] = templates[1]
    net.params.W_Od[:] = 0.02
    fit_selection(net.params, net.structure)
    net.reset(templates[0])
    for _ in range(100):
        net.step(templates[1])  # the ring is in skill 1
    learner = GollumLearner(net, cfg.learner, seed=0)
    novel = np.array([-0.3, 0.3])
    learner.begin_episode(novel)
    for _ in range(30):
        learner.act(novel)
        learner.reward(-1.0)  # below every value: the paper's double mismatch
    record = learner.end_episode()
    assert record["growth/event"] == "grow" and record["growth/active"] == 1
    kappa = net.structure.kappa
    assert linked(kappa, 1, 2) and not linked(kappa, 0, 2), "κ is the tree of skills"


def test_every_profile_builds_and_round_trips_through_config_json():
    for name in PROFILES:
        config = default_config("flat", profile=name)
        again = RunConfig.from_json(json.loads(json.dumps(config.to_json())))
        assert again == config and again.profile == name
    paper = default_config("flat", profile="paper")
    assert (paper.learner.growth.rule, paper.learner.growth.patience, paper.network.links) == (
        "paper",
        1,
        "tree",
    )
    with pytest.raises(ValueError, match="unknown profile"):
        profile("nope")


def test_learn_takes_a_profile_and_set_applies_on_top(tmp_path):
    out = tmp_path / "run"
    assert main(["learn", "--profile", "paper", "--episodes", "2", "--set", "tau=0.2",
                 "--set", "growth.memory=3", "--out", str(out)]) == 0  # fmt: skip
    config = json.loads((out / "config.json").read_text())
    assert config["profile"] == "paper" and config["network"]["links"] == "tree"
    assert config["network"]["tau"] == 0.2 and config["learner"]["growth"]["rule"] == "paper"
    assert config["learner"]["growth"]["memory"] == 3  # a learner group's field, dotted
