"""Neurogenesis: double mismatch, reuse before growth, the right source."""

import numpy as np
import pytest

from gollum.learning.config import LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.learning.neurogenesis import decide, mismatch
from gollum.learning.replay import Episode
from gollum.network import GollumNetwork, OutputSpec, fit_selection
from gollum.network.examples import SLOPE, two_skill_network

CFG = LearnerConfig()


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
def test_fires_only_on_the_double_mismatch(fb, ret, kind):
    net = trained_single(0.0, 1.0)
    e = episode_on(net, fb)
    r = np.full(25, ret)
    test = mismatch(net, e, r, CFG)
    assert test.value == (ret < 1.0) and test.observation == (fb != 0.0)
    assert decide(net, e, r, 0, CFG).kind == kind


def test_reuses_an_existing_skill_whose_template_fits():
    net = two_skill_network()  # templates: 0 → LEVEL, 1 → SLOPE
    net.params.W_Od[:] = 0.02
    net.params.W_Vd[:] = 0.02
    net.params.W_V[:] = 1.0
    e = episode_on(net, SLOPE)
    e.B[:] = 0.0
    e.B[:, 0:4] = 0.25  # the episode ran on skill 0 although the slope is back
    d = decide(net, e, np.full(25, 0.2), active=0, cfg=CFG)
    assert (d.kind, d.subnetwork) == ("reuse", 1)


def test_grows_when_no_template_fits_and_copies_the_right_source():
    for transfer, source in (("previous", 1), ("first", 0)):
        net = two_skill_network()
        net.params.W_Od[:] = 0.02
        net.params.W_Vd[:] = 0.02
        net.params.W_V[:] = 1.0
        e = episode_on(net, 0.6)
        cfg = LearnerConfig(transfer=transfer)
        d = decide(net, e, np.full(25, 0.2), active=1, cfg=cfg)
        assert (d.kind, d.subnetwork) == ("grow", source)
    assert decide(net, e, np.full(25, 0.2), 1, LearnerConfig(neurogenesis=False)).kind == "none"


def test_growth_in_the_learner_transfers_and_sets_the_template():
    net = trained_single(0.0, 1.0)
    net.params.W_M[:] = np.random.default_rng(0).normal(size=(4, 2))
    learner = GollumLearner(net, CFG, seed=0)
    fb = np.array([0.3])
    learner.begin_episode(fb)
    for _ in range(30):
        learner.act(fb)
        learner.reward(0.0)
    before = learner.theta_M.copy()
    record = learner.end_episode()
    assert record["growth/event"] == "grow" and net.n_subnetworks == 2
    np.testing.assert_array_equal(learner.theta_M[4:8], before[0:4])
    np.testing.assert_array_equal(learner.theta_M[0:4], before[0:4]), "no update when growing"
    np.testing.assert_allclose(net.params.W_O[4:8], 0.3)
    scores = 1 / (1 + np.exp(-(net.params.W_Ip @ fb + net.params.b_Ip)))
    assert scores[4:8].mean() > 0.8 > scores[0:4].mean(), "I' retrained to pick the new skill"
    assert len(learner.replay) == 0, "the replay is cleared by a growth (authors' code)"
