"""Neurogenesis: double mismatch, reuse before growth, the right source."""

import numpy as np
import pytest

from gollum.learning.config import LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.learning.neurogenesis import BLANK, decide, mismatch
from gollum.learning.replay import Episode
from gollum.network import GollumNetwork, OutputSpec, fit_selection
from gollum.network.examples import SLOPE, two_skill_network

CFG = LearnerConfig()
PAPER = LearnerConfig.from_dict(
    {"growth.rule": "paper", "growth.patience": 1, "growth.transfer": "previous"}
)
"""The paper's rule: grow on the value AND the observation mismatch, at once."""


def trained_single(fb_value: float, value: float) -> GollumNetwork:
    """One skill whose template is ``fb_value`` and whose value is ``value``,
    with tight bounds (as after training)."""
    net = GollumNetwork(1, OutputSpec.uniform(2))
    net.params.W_O[:] = fb_value
    net.params.W_Od[:] = 0.02
    net.params.W_V[:] = value
    net.params.W_Vd[:] = 0.02
    fit_selection(net.params, net.structure)
    return net


def episode_on(net: GollumNetwork, fb_value: float, steps: int = 30) -> Episode:
    net.reset(np.array([fb_value]))
    b, raw, m, sel = [], [], [], []
    for _ in range(steps):
        net.step(np.array([fb_value]))
        b.append(net.B.copy())
        raw.append(net.premotor_raw)
        m.append(net.signals_M)
        sel.append(net.selected)
    n, na = net.n_neurons, net.output.n_joints
    return Episode(
        np.array(b),
        np.array(raw),
        np.array(m),
        np.full((steps, 1), fb_value),
        np.zeros(steps),
        np.zeros((n, na)),
        np.zeros((n, na)),
        np.zeros((n, n)),
        np.array(sel),
        np.zeros(net.n_subnetworks),
    )


@pytest.mark.parametrize(
    ("fb", "ret", "kind"),
    [
        (0.0, 1.0, "none"),  # everything as predicted
        (0.0, 0.5, "none"),  # value drops, observation as predicted
        (0.3, 1.0, "none"),  # observation leaves its band, value as predicted
        (0.3, 0.5, "grow"),  # both: a new condition
    ],
)
def test_the_paper_rule_fires_only_on_the_double_mismatch(fb, ret, kind):
    net = trained_single(0.0, 1.0)
    e = episode_on(net, fb)
    r = np.full(25, ret)
    test = mismatch(net, e, r, PAPER)
    assert test.value == (ret < 1.0) and test.observation == (fb != 0.0)
    assert decide(net, e, r, 0, PAPER).kind == kind


@pytest.mark.parametrize(
    ("fb", "ret", "kind"),
    [
        (0.0, 1.0, "none"),
        (0.0, 0.5, "none"),  # value drops on a known feedback: the skill's own learning
        (0.3, 1.0, "grow"),  # feedback no skill has met: a new skill, whatever the value
        (0.3, 0.5, "grow"),
    ],
)
def test_the_novelty_rule_grows_on_feedback_no_skill_has_met(fb, ret, kind):
    """A weak skill's value never mismatches (its V − Vδ is near zero), so
    under the paper's rule it would be retrained on any conflicting
    condition the I layer sends to it."""
    net = trained_single(0.0, 1.0)
    e = episode_on(net, fb)
    assert decide(net, e, np.full(25, ret), 0, CFG).kind == kind


def test_reuses_an_existing_skill_whose_template_fits():
    net = two_skill_network()  # templates: 0 → LEVEL, 1 → SLOPE
    net.params.W_Od[:] = 0.02
    net.params.W_Vd[:] = 0.02
    net.params.W_V[:] = 1.0
    e = episode_on(net, SLOPE)
    e.B[:] = 0.0
    e.B[:, 0:4] = 0.25  # the episode ran on skill 0 although the slope is back
    e.selected[:] = 0  # (its feedback, low-passed, still selected skill 0)
    for cfg in (PAPER, CFG):
        d = decide(net, e, np.full(25, 0.2), active=0, cfg=cfg)
        assert (d.kind, d.subnetwork) == ("reuse", 1)


def test_grows_when_no_template_fits_and_copies_the_right_source():
    for transfer, source in (("previous", 1), ("first", 0)):
        net = two_skill_network()
        net.params.W_Od[:] = 0.02
        net.params.W_Vd[:] = 0.02
        net.params.W_V[:] = 1.0
        e = episode_on(net, 0.6)
        cfg = LearnerConfig.from_dict({"growth.transfer": transfer})
        d = decide(net, e, np.full(25, 0.2), active=1, cfg=cfg)
        assert (d.kind, d.subnetwork) == ("grow", source)
    e.r[:] = 0.1  # the active skill still earns something here: transferred
    assert decide(net, e, np.full(25, 0.2), 1, CFG).subnetwork == 1
    e.r[:] = -0.1  # it walks the wrong way: a blank skill is a better start
    assert decide(net, e, np.full(25, 0.2), 1, CFG).subnetwork == BLANK
    assert decide(net, e, np.full(25, 0.2), 1, LearnerConfig(neurogenesis=False)).kind == "none"


def _episode(learner, fb, reward):
    learner.begin_episode(fb)
    for _ in range(30):
        learner.act(fb)
        learner.reward(reward)
    return learner.end_episode()


def test_growth_in_the_learner_transfers_and_sets_the_template():
    net = trained_single(0.0, 1.0)
    net.params.W_M[:] = np.random.default_rng(0).normal(size=(4, 2))
    learner = GollumLearner(net, PAPER, seed=0)
    fb = np.array([0.3])
    before = learner.theta_M.copy()
    record = _episode(learner, fb, 0.0)
    assert record["growth/event"] == "grow" and net.n_subnetworks == 2
    np.testing.assert_array_equal(learner.theta_M[4:8], before[0:4])
    np.testing.assert_array_equal(learner.theta_M[0:4], before[0:4]), "no update when growing"
    np.testing.assert_allclose(net.params.W_O[4:8], 0.3)
    scores = 1 / (1 + np.exp(-(net.params.W_Ip @ fb + net.params.b_Ip)))
    assert scores[4:8].mean() > 0.8 > scores[0:4].mean(), "I' retrained to pick the new skill"
    assert len(learner.replay) == 0, "the replay is cleared by a growth (authors' code)"


def test_growth_waits_for_two_episodes_and_learns_nothing_meanwhile():
    net = trained_single(0.0, 1.0)
    net.params.W_M[:] = np.random.default_rng(0).normal(size=(4, 2))
    learner = GollumLearner(net, CFG, seed=0)
    fb = np.array([0.3])
    before = {k: v.copy() for k, v in net.params.arrays().items()}
    first = _episode(learner, fb, 0.1)
    assert first["growth/event"] == "none" and net.n_subnetworks == 1
    for k, v in net.params.arrays().items():
        np.testing.assert_array_equal(v, before[k], err_msg=f"{k} learned a foreign episode")
    second = _episode(learner, fb, 0.1)
    assert second["growth/event"] == "grow" and net.n_subnetworks == 2
    np.testing.assert_array_equal(learner.theta_M[4:8], before["W_M"][0:4])  # it helped: copied


def test_a_transient_of_one_episode_grows_nothing_and_trains_nothing():
    net = trained_single(0.0, 1.0)
    learner = GollumLearner(net, CFG, seed=0)
    _episode(learner, np.array([0.0]), 0.1)
    template = net.params.W_O.copy()
    _episode(learner, np.array([0.3]), 0.1)  # one excursion
    for _ in range(CFG.growth.memory + 12):
        _episode(learner, np.array([0.0]), 0.1)
    assert net.n_subnetworks == 1
    # what the skill learned after the excursion is what it learns of 0.0 alone
    np.testing.assert_allclose(net.params.W_O, template, atol=1e-12)


def test_two_different_novelties_do_not_add_up_to_a_growth():
    net = trained_single(0.0, 1.0)
    learner = GollumLearner(net, CFG, seed=0)
    for fb in (0.3, 0.0, -0.3, 0.0, 0.3, 0.0, -0.3):
        _episode(learner, np.array([fb]), 0.1)
    assert net.n_subnetworks == 1


def test_a_novelty_that_comes_back_every_other_episode_grows_its_skill():
    net = trained_single(0.0, 1.0)
    learner = GollumLearner(net, CFG, seed=0)
    events = [_episode(learner, np.array([fb]), 0.1)["growth/event"] for fb in (0.3, 0.0, 0.3)]
    assert events == ["none", "none", "grow"] and net.n_subnetworks == 2


def test_a_request_is_forgotten_after_growth_memory_episodes():
    net = trained_single(0.0, 1.0)
    learner = GollumLearner(net, CFG, seed=0)
    _episode(learner, np.array([0.3]), 0.1)
    for _ in range(CFG.growth.memory + 1):
        _episode(learner, np.array([0.0]), 0.1)
    assert _episode(learner, np.array([0.3]), 0.1)["growth/event"] == "none"
    assert net.n_subnetworks == 1


def test_a_skill_grown_blank_starts_from_standing():
    net = trained_single(0.0, 1.0)
    net.params.W_M[:] = np.random.default_rng(0).normal(size=(4, 2))
    learner = GollumLearner(net, CFG, seed=0)
    for _ in range(2):
        record = _episode(learner, np.array([0.3]), -0.1)
    assert record["growth/source"] == BLANK and net.n_subnetworks == 2
    np.testing.assert_array_equal(learner.theta_M[4:8], 0.0)
    np.testing.assert_array_equal(net.params.W_V[4:8], 0.0)


@pytest.mark.parametrize("rule", [CFG, PAPER])
def test_an_episode_with_no_settled_step_is_no_mismatch(rule):
    """Feedback far from the template and a value drop, but the ring never
    ran in the selected skill (every step stale): no evidence, no growth."""
    net = trained_single(0.0, 1.0)
    e = episode_on(net, 0.3)
    e.selected[:] = -1
    r = np.full(25, 0.5)
    test = mismatch(net, e, r, rule)
    assert not (test.value or test.observation)
    assert decide(net, e, r, 0, rule).kind == "none"
