"""Kin trials (``LearnerConfig.kin_trials``): a skill handed the robot walks
its kin's motor weights, keeps the best only when it beats its own by the
margin, trains nothing meanwhile, and a run with trials resumes exactly."""

from types import SimpleNamespace

import numpy as np
import pytest

from gollum.experiments.presets import default_config
from gollum.learning.config import LearnerConfig
from gollum.learning.loop import advance, reopen, start
from gollum.learning.run_config import settings
from gollum.learning.trials import KinTrials
from gollum.network import GollumNetwork, OutputSpec
from gollum.runs import Records

SPEC = OutputSpec(
    names=("a", "b"),
    gains=np.ones(2),
    offsets=np.zeros(2),
    lower=np.full(2, -1.0),
    upper=np.full(2, 1.0),
)


def two_skills() -> GollumNetwork:
    net = GollumNetwork(3, SPEC)
    net.grow(0)
    rows = net.structure.neurons
    net.params.W_M[rows(0)] = 0.1
    net.params.W_M[rows(1)] = 0.7
    net.set_taus(np.array([0.2, 0.3]))
    return net


def walked(skill: int, reward: float, share: float = 1.0):
    """A trial episode: its mean reward, the skill selected on ``share`` of it."""
    selected = np.where(np.arange(10) < 10 * share, skill, 1 - skill)
    return SimpleNamespace(selected=selected, r=np.full(10, reward))


def trial_of(net: GollumNetwork, trials: KinTrials, skill: int, episode: int) -> None:
    theta, taus = net.params.W_M.copy(), net.taus
    trials.consider(1 - skill, episode - 1, theta, taus, net.structure.neurons)
    trials.consider(skill, episode, theta, taus, net.structure.neurons)


@pytest.mark.parametrize(("theirs", "adopted"), [(0.5, True), (0.41, False), (0.3, False)])
def test_a_skill_adopts_its_kins_weights_only_when_they_beat_its_own(theirs, adopted):
    net, trials = two_skills(), KinTrials(every=30, margin=0.05)
    trial_of(net, trials, 0, episode=40)
    assert trials.candidate == 0  # its own weights first, unexplored
    theta, theta_tau = net.params.W_M.copy(), net.taus[:, None].copy()
    trials.begin(net, theta, np.zeros_like(net.params.W_PM), theta_tau[:, 0])
    rows = net.structure.neurons
    np.testing.assert_array_equal(net.params.W_M[rows(0)], theta[rows(0)])
    assert trials.end(walked(0, 0.4), theta, theta_tau, net) == {}
    assert trials.candidate == 1
    trials.begin(net, theta, np.zeros_like(net.params.W_PM), theta_tau[:, 0])
    np.testing.assert_array_equal(net.params.W_M[rows(0)], theta[rows(1)])  # walks skill 1's
    assert net.taus[0] == pytest.approx(0.3)
    record = trials.end(walked(0, theirs), theta, theta_tau, net)
    assert trials.candidate is None
    assert (record == {"growth/event": "adopt", "growth/source": 1}) == adopted
    expected = 0.7 if adopted else 0.1
    np.testing.assert_allclose(theta[rows(0)], expected)
    assert theta_tau[0, 0] == pytest.approx(0.3 if adopted else 0.2)
    np.testing.assert_allclose(theta[rows(1)], 0.7)  # the kin keeps its own


def test_a_trial_ends_when_the_condition_changes_under_it():
    net, trials = two_skills(), KinTrials(every=30, margin=0.05)
    trial_of(net, trials, 0, episode=40)
    theta, theta_tau = net.params.W_M.copy(), net.taus[:, None].copy()
    trials.end(walked(0, 0.4), theta, theta_tau, net)
    assert trials.end(walked(0, 9.0, share=0.3), theta, theta_tau, net) == {}
    assert trials.candidate is None
    np.testing.assert_allclose(theta[net.structure.neurons(0)], 0.1)


def test_a_skill_is_tried_when_handed_the_robot_and_not_again_too_soon():
    net, trials = two_skills(), KinTrials(every=30, margin=0.05)
    theta, taus, rows = net.params.W_M.copy(), net.taus, net.structure.neurons
    trials.consider(0, 0, theta, taus, rows)
    assert trials.candidate == 0  # handed the robot at the start
    trials.queue = []
    trials.consider(0, 1, theta, taus, rows)
    assert trials.candidate is None  # the same skill again: not handed
    trials.consider(1, 2, theta, taus, rows)
    trials.queue = []
    trials.consider(0, 10, theta, taus, rows)
    assert trials.candidate is None  # handed back, but tried 10 episodes ago
    trials.consider(1, 39, theta, taus, rows)
    trials.queue = []
    trials.consider(0, 40, theta, taus, rows)
    assert trials.candidate == 0
    same = theta.copy()
    same[rows(1)] = same[rows(0)]
    lone = KinTrials(every=30, margin=0.05)
    lone.consider(0, 0, same, np.array([0.2, 0.2]), rows)
    assert lone.candidate is None  # no kin with other weights: nothing to try


def test_kin_trials_left_out_of_the_settings_while_off():
    off = settings(default_config("slopes", seed=0))
    on = settings(default_config("slopes", seed=0, ablation="kin-trials"))
    assert not {"kin_trials", "trial_margin", "trial_every"} & set(off["learner"])
    assert on["learner"]["kin_trials"] is True
    with pytest.raises(ValueError, match="kin_trials needs neurogenesis"):
        LearnerConfig(kin_trials=True, neurogenesis=False)


def test_a_run_with_trials_trains_nothing_on_them_and_resumes_exactly(tmp_path):
    config = default_config("directions", seed=1, ablation="kin-trials", scale=0.1)
    whole = tmp_path / "whole"
    advance(start(config, whole), progress=False)
    records = Records.load(whole)
    events = records.text("growth/event")
    trial = events.index("trial")
    assert events.count("trial") >= 2
    cut = tmp_path / "cut"
    run = start(config, cut)
    advance(run, until=trial, progress=False)
    before = run.learner.theta_M.copy(), run.learner.sigma_M.copy()
    advance(run, until=trial + 1, progress=False)  # one trial episode: it trains nothing
    np.testing.assert_array_equal(run.learner.theta_M, before[0])
    np.testing.assert_array_equal(run.learner.sigma_M, before[1])
    run.close()
    advance(reopen(cut), progress=False)
    a, b = Records.load(whole), Records.load(cut)
    for name in ("learn/reward", "growth/event", "growth/source", "timing/tau"):
        assert list(a.column(name) if name != "growth/event" else a.text(name)) == list(
            b.column(name) if name != "growth/event" else b.text(name)
        ), name
