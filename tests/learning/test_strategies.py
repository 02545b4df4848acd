"""The continual-learning field's strategies on GOLLUM's one network:
EWC holds what an old task relied on, PackNet freezes and masks it per
task, rehearsal keeps learning on old episodes; all resume exactly."""

import csv
from dataclasses import replace

import numpy as np
import pytest

from gollum.envs.conditions import Condition, Schedule
from gollum.learning.config import PAPER_MOTOR, LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.learning.loop import RunConfig, advance, learn, resume, start
from gollum.learning.strategies import STRATEGIES
from gollum.learning.strategies.base import fisher
from gollum.learning.strategies.rehearsal import Rehearsal
from gollum.network import GollumNetwork, OutputSpec

FB = np.array([0.2, 0.1])


def learner(strategy="none", seed=0, **kw):
    """A one-ring learner on a 4-joint network (neurogenesis off; τ held,
    the tasks are W_M's; PackNet on the paper's motor layer, whose weights
    it packs one by one)."""
    net = GollumNetwork(2, OutputSpec.uniform(4))
    kw = {"tau.sigma": 0.0, **(PAPER_MOTOR if strategy == "packnet" else {}), **kw}
    config = LearnerConfig.from_dict(
        {"neurogenesis": False, "strategy": strategy, "primary.lr": 4.0, **kw}
    )
    return GollumLearner(net, config, seed=seed)


def play(l, sign, episodes=40, task=None, tasks=2):
    """Episodes of the task 'drive joint 0 to sign × 1' (two signs conflict),
    told to the learner as ``task`` (with the episodes left) when given."""
    for k in range(episodes):
        if task is not None:
            l.set_task(task, tasks, episodes - k)
        l.begin_episode(FB)
        for _ in range(30):
            l.act(FB)
            l.reward(-float((l.net.signals_M[0] - sign) ** 2))
        l.end_episode()


def task_reward(net, sign, steps=60):
    """Mean reward of ``net`` (frozen) on the task of ``sign``."""
    net.reset(FB)
    return float(
        np.mean([-(((net.step(FB), net.signals_M[0])[1] - sign) ** 2) for _ in range(steps)])
    )


def two_tasks(strategy, **kw):
    l = learner(strategy, **kw)
    play(l, +1.0, task=0)
    after_a = l.theta_M.copy()
    play(l, -1.0, episodes=1, task=1)
    consolidated = l.theta_M.copy()
    play(l, -1.0, episodes=39, task=1)
    return l, after_a, consolidated


def test_every_strategy_is_a_config_name_and_clear_errors_guard_them():
    assert set(STRATEGIES) == {"none", "ewc", "packnet", "rehearsal"}
    with pytest.raises(ValueError, match="strategy must be one of"):
        LearnerConfig(neurogenesis=False, strategy="si")
    with pytest.raises(ValueError, match="neurogenesis=False"):
        LearnerConfig(strategy="ewc")
    with pytest.raises(ValueError, match="encoding='joint'"):
        LearnerConfig(neurogenesis=False, strategy="packnet", encoding="gait")


def test_the_fisher_estimate_is_zero_where_the_output_does_not_depend_on_a_weight():
    rows = np.array([[1.0, 0.0, 2.0], [3.0, 0.0, 1.0]])
    cols = np.array([[1.0, 0.5], [1.0, 0.5]])
    f = fisher([(rows, cols)])
    assert np.all(f[1] == 0) and np.all(f[[0, 2]] > 0)
    assert f[f > 0].mean() == pytest.approx(1.0)
    assert f[0, 0] / f[0, 1] == pytest.approx(4.0)  # squared gradients: (1 / 0.5)²


def test_fine_tuning_forgets_and_ewc_holds_the_first_task_in_proportion_to_lambda():
    tuned, a_tuned, _ = two_tasks("none")
    strong, a_strong, _ = two_tasks("ewc", ewc_lambda=100.0)
    weak, a_weak, _ = two_tasks("ewc", ewc_lambda=1e-6)
    np.testing.assert_array_equal(a_tuned, a_strong)  # the first task is learned alike
    assert task_reward(tuned.net, +1) < task_reward(GollumNetworkOf(a_tuned), +1) - 0.05
    moved = {
        k: np.abs(l.theta_M - a).sum()
        for k, (l, a) in {
            "tuned": (tuned, a_tuned),
            "strong": (strong, a_strong),
            "weak": (weak, a_weak),
        }.items()
    }
    assert moved["strong"] < 0.2 * moved["tuned"]
    assert moved["weak"] == pytest.approx(moved["tuned"], rel=0.05)
    assert task_reward(strong.net, +1) > task_reward(tuned.net, +1)


def GollumNetworkOf(theta):  # noqa: N802 - a network with this W_M
    net = GollumNetwork(2, OutputSpec.uniform(4))
    net.params.W_M[:] = theta
    return net


def test_packnet_prunes_retrains_freezes_and_evaluates_each_task_with_its_own_weights():
    l = learner("packnet", packnet_retrain=0.25)
    play(l, +1.0, episodes=30, task=0)  # prunes with 0.25 × 40 = 10 episodes left
    at_prune = l.theta_M.copy()
    play(l, +1.0, episodes=1, task=0)
    owned = l.theta_M != 0
    assert owned.sum() == at_prune.size // 2  # an equal share of the free weights (2 tasks)
    kept = np.argsort(-np.abs(at_prune), axis=None, kind="stable")[: owned.sum()]
    assert set(np.flatnonzero(owned)) == set(kept)  # the largest in magnitude, the rest freed at 0
    play(l, +1.0, episodes=9, task=0)  # retraining moves only the kept weights
    after_a = l.theta_M.copy()
    np.testing.assert_array_equal(after_a[~owned], 0.0)
    assert np.abs(after_a[owned] - at_prune[owned]).sum() > 0
    play(l, -1.0, task=1)
    np.testing.assert_array_equal(l.theta_M[owned], after_a[owned])  # frozen through task 1
    assert np.abs(l.theta_M[~owned]).sum() > 0  # task 1 learned on the free ones
    np.testing.assert_array_equal(l.network_for(0).params.W_M, after_a)
    np.testing.assert_array_equal(l.network_for(1).params.W_M, l.theta_M)
    assert task_reward(l.network_for(0), +1) > task_reward(GollumNetworkOf(0 * after_a), +1) + 0.1
    # a return to a packed task runs its weights unexplored and learns nothing
    l.set_task(0, 2, 5)
    before = l.theta_M.copy()
    l.begin_episode(FB)
    np.testing.assert_array_equal(l.net.params.W_M, after_a)
    for _ in range(30):
        l.act(FB)
        l.reward(-1.0)
    l.end_episode()
    np.testing.assert_array_equal(l.theta_M, before)


def test_rehearsal_keeps_a_uniform_memory_and_clones_what_it_remembers():
    l, _, _ = two_tasks(
        "rehearsal", rehearsal_memory=16, rehearsal_samples=8, rehearsal_cloning=1.0
    )
    kept = l.strategy.state_arrays()["numbers"]
    assert len(kept) == 16 and len(set(kept.tolist())) == 16
    assert (kept < 40).any() and (kept >= 40).any()  # both tasks remembered
    old = l.strategy.rehearse(l.episode - 1, 8)
    assert 0 < len(old) <= 8
    # the two tasks conflict: the best one network can do is between them,
    # where strong cloning of both tasks' remembered behaviour holds it
    tuned, _, _ = two_tasks("none")
    both = {n: task_reward(x.net, +1) + task_reward(x.net, -1) for n, x in (("r", l), ("t", tuned))}
    assert both["r"] > both["t"] + 0.2
    # cloning: a strong β pulls θ onto a remembered W_M where it has Fisher
    w = np.full((4, 2), 0.5)
    rows, cols = np.array([[1.0, 0.0, 1.0, 1.0]] * 3), np.ones((3, 2))
    strong = Rehearsal((4, 2), cloning=1e6).after_update(np.zeros((4, 2)), [(w, (rows, cols))])
    np.testing.assert_allclose(strong[[0, 2, 3]], 0.5, atol=1e-5)
    np.testing.assert_array_equal(strong[1], 0.0)  # no Fisher: untouched
    off = Rehearsal((4, 2), cloning=0.0).after_update(np.zeros((4, 2)), [(w, (rows, cols))])
    np.testing.assert_array_equal(off, 0.0)


@pytest.mark.parametrize("strategy", ["ewc", "packnet", "rehearsal"])
def test_each_strategy_resumes_bit_for_bit_across_a_change_of_task(tmp_path, strategy):
    schedule = Schedule(((0, Condition()), (4, Condition(slope_deg=10)), (8, Condition())), 11)
    extra = {
        "rehearsal": {"rehearsal_memory": 4, "rehearsal_samples": 2},
        "packnet": PAPER_MOTOR,
    }.get(strategy, {})
    config = RunConfig(
        schedule,
        LearnerConfig.from_dict({"neurogenesis": False, "strategy": strategy, **extra}),
        seed=2,
        evaluation_steps=20,
    )
    learn(config, tmp_path / "whole", progress=False)
    run = start(config, tmp_path / "split")
    advance(run, until=6, progress=False)
    run.close()
    resume(tmp_path / "split", progress=False)
    for name in ("records.csv", "evaluation.json"):
        a, b = (tmp_path / d / name for d in ("whole", "split"))
        if name == "records.csv":
            strip = (
                [
                    [v for k, v in r.items() if not k.startswith("time/")]
                    for r in csv.DictReader(a.open())
                ],
                [
                    [v for k, v in r.items() if not k.startswith("time/")]
                    for r in csv.DictReader(b.open())
                ],
            )
            assert strip[0] == strip[1]
        else:
            assert a.read_text() == b.read_text()


def test_the_truncated_importance_weight_is_one_near_and_vanishes_far():
    from gollum.learning.pgpe import truncated_ratio

    sigma = np.full((2, 2), 0.1)
    eps = np.full((2, 2), 0.1)  # θ' − θ_old
    assert truncated_ratio(eps * 0.5, eps, sigma) == 1.0  # closer to θ now: capped at 1
    far = truncated_ratio(eps + 0.3, eps, sigma)
    assert 0 < far < 1e-6
    np.testing.assert_allclose(truncated_ratio(eps * 2, eps, sigma), np.exp(-4 * 3 * 0.01 / 0.02))


def test_ewc_holds_a_learned_tau_in_proportion_to_lambda():
    """With τ learned, one ring's τ serves every task: EWC measures how much
    the output depends on it (zero with τ fixed) and holds it as it holds W_M."""
    fixed = learner("ewc")
    play(fixed, +1.0, episodes=5, task=0)
    np.testing.assert_array_equal(fixed.tau_sensitivity(list(fixed.replay)), 0.0)
    moved = {}
    for name, lam in (("tuned", None), ("strong", 100.0), ("weak", 1e-6)):
        l = learner(
            "none" if lam is None else "ewc",
            **{"tau.sigma": 0.06},
            **({"ewc_lambda": lam} if lam else {}),
        )
        play(l, +1.0, task=0)
        after_a = l.timing.theta.copy()
        assert l.tau_sensitivity(list(l.replay))[0] > 0
        play(l, -1.0, task=1)
        moved[name] = float(np.abs(l.timing.theta - after_a).sum())
    assert moved["tuned"] > 1e-3
    assert moved["strong"] < 1e-3 * moved["tuned"]
    assert moved["weak"] == pytest.approx(moved["tuned"], rel=0.05)


def test_a_strategy_s_constants_belong_only_to_the_runs_that_use_it():
    """A GOLLUM run does not depend on EWC's λ (a new default of it must not
    block resuming a run or mark a league row stale); an EWC run does."""
    from gollum.learning.run_config import differences

    schedule = Schedule.constant(Condition(), 3)

    def runs(**kw):
        return [
            RunConfig(schedule, LearnerConfig.from_dict({"ewc_lambda": lam, **kw}))
            for lam in (0.001, 5.0)
        ]

    assert differences(*runs()) == []
    assert differences(*runs(neurogenesis=False, strategy="ewc")) == ["learner.ewc_lambda"]
    a, b = runs()
    assert differences(a, replace(b, learner=replace(b.learner, rehearsal_cloning=0.5))) == []
