"""Learning rules: PGPE, returns/advantages, critics, masks (paper §Dual Layer Learning)."""

import re

import numpy as np
import pytest

from gollum.learning.config import LearnerConfig, leaves
from gollum.learning.critics import descend
from gollum.learning.learner import GollumLearner
from gollum.learning.pgpe import PGPE, Sample
from gollum.network import GollumNetwork, OutputSpec
from gollum.network.examples import LEVEL, two_skill_network
from gollum.rewards import complete_steps, returns, reward, reward_terms


def rule(**kw) -> PGPE:
    base = dict(
        lr=1.0, step_scale=1.0, sigma_step_scale=1.0, step_clip=10.0, sigma_min=1e-3, sigma_max=1.0
    )
    base.update(kw)
    return PGPE(**base)


def test_pgpe_update_matches_hand_computation():
    theta, sigma = np.zeros((2, 1)), np.full((2, 1), 0.5)
    rows = np.array([[1.0, 0.0], [0.5, 0.5]])  # T=2, P=2
    cols = np.array([[2.0], [2.0]])
    adv = np.array([1.0, -1.0])
    noise = np.array([[0.1], [-0.2]])
    new_theta, new_sigma = rule().update(
        theta, sigma, [Sample(rows, cols, adv, noise)], np.ones((2, 1), bool)
    )
    # Σ_t |∇|[t] A[t]: param 0: 1·2·1 + 0.5·2·(−1) = 1; param 1: 0 + 0.5·2·(−1) = −1
    weight = np.array([[1.0], [-1.0]])
    np.testing.assert_allclose(new_theta, weight * noise / 0.25)  # [0.4, 0.8]
    expected_sigma = np.clip(0.5 + weight * (noise**2 - 0.25) / 0.125, 1e-3, 1.0)
    np.testing.assert_allclose(new_sigma, expected_sigma)


def test_pgpe_mask_clip_and_bounds():
    theta, sigma = np.zeros((2, 1)), np.full((2, 1), 0.5)
    s = Sample(np.ones((1, 2)), np.ones((1, 1)), np.array([100.0]), np.full((2, 1), 1.0))
    new_theta, new_sigma = rule(step_clip=0.1, sigma_max=0.6).update(
        theta, sigma, [s], np.array([[True], [False]])
    )
    assert new_theta[0, 0] == pytest.approx(0.1) and new_theta[1, 0] == 0.0
    assert new_sigma[0, 0] == pytest.approx(0.6) and new_sigma[1, 0] == 0.5


def test_update_moves_toward_better_explorations():
    """Fig. learningplot: on a quadratic reward, Δθ points to the optimum."""
    rng = np.random.default_rng(0)
    theta, sigma, optimum = np.zeros((2, 1)), np.full((2, 1), 0.1), np.array([[0.3], [-0.2]])
    samples = []
    for _ in range(64):
        eps = rng.normal(size=(2, 1)) * sigma
        r = -np.sum((theta + eps - optimum) ** 2)
        samples.append((eps, r))
    rs = np.array([r for _, r in samples])
    adv = (rs - rs.mean()) / rs.std()
    batch = [
        Sample(np.ones((1, 2)), np.ones((1, 1)), np.array([a]), e)
        for (e, _), a in zip(samples, adv, strict=True)
    ]
    new_theta, _ = rule(step_scale=1e-3).update(theta, sigma, batch, np.ones((2, 1), bool))
    step = (new_theta - theta).ravel()
    cosine = step @ (optimum - theta).ravel() / np.linalg.norm(step) / np.linalg.norm(optimum)
    assert cosine > 0.9


def test_returns_match_hand_computation():
    r = np.array([1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(returns(r, "mean_to_end"), [2.5, 3.0, 3.5, 4.0])
    np.testing.assert_allclose(returns(r, "horizon", horizon=1), [3.0, 5.0, 7.0, 4.0])
    np.testing.assert_allclose(
        returns(r, "horizon", horizon=1, with_min=True), [4.0, 7.0, 10.0, 8.0]
    )
    assert complete_steps(30, "mean_to_end", 14, 5) == 25
    assert complete_steps(30, "horizon", 14, 5) == 16
    info = {"reward_terms": reward_terms(4.7, 0.1, np.full(18, 1.0))}
    assert reward("cot", info) == pytest.approx(4.7 * 9.81 * 0.1 / 18)
    assert reward("speed", info) == 0.1
    standby = reward_terms(4.7, 0.6, np.full(18, 1e-3), standby=8.64)["inverse_cot"]
    assert standby == pytest.approx(4.7 * 9.81 * 0.6 / (0.018 + 8.64))  # flight pays no fortune
    with pytest.raises(ValueError, match="no reward term 'inverse_cot'"):
        reward("cot", {"reward_terms": {"progress": 0.1}})


def test_advantages_match_hand_computation():
    net = GollumNetwork(1, OutputSpec.uniform(1))
    cfg = LearnerConfig(
        steps_per_episode=4, cut=0, negative_advantage_scale=0.5, advantage_clip=1.5
    )
    learner = GollumLearner(net, cfg, seed=0)
    learner.begin_episode()
    for r in (1.0, 0.0, 0.0, 3.0):
        learner.act(np.zeros(1))
        learner.reward(r)
    episode = learner._trace
    from gollum.learning.replay import Episode

    e = Episode(
        np.array(episode["B"]),
        np.array(episode["raw"]),
        np.array(episode["M"]),
        np.array(episode["FB"]),
        np.array(episode["r"]),
        np.zeros((4, 1)),
        np.zeros((4, 1)),
        np.zeros((4, 4)),
        np.zeros(4, dtype=int),
        np.zeros(1),
    )
    from gollum.learning import critics
    from gollum.learning.replay import Prepared

    prepared = Prepared.of(e, cfg, net.output.gains)
    (a,) = critics.advantages([prepared], net.params.W_V, cfg)  # V = 0, so R − V = R
    r = returns(e.r, "mean_to_end")  # [1, 1, 1.5, 3]
    expected = np.clip(r / np.sqrt(np.mean(r**2)), -1.5, 1.5)
    np.testing.assert_allclose(a, expected)


def test_critic_descent_converges_and_is_stable():
    rng = np.random.default_rng(0)
    b = np.eye(4)[rng.integers(0, 4, 50)]  # one basis at a time: worst curvature
    target = b @ np.array([1.0, 2.0, 3.0, 4.0])
    w = descend(np.zeros(4), b, target, lr=2.0, iterations=50)
    np.testing.assert_allclose(w, [1, 2, 3, 4], atol=1e-6)


def run_episodes(learner: GollumLearner, fb: np.ndarray, n: int, rng, fresh=True) -> list[dict]:
    records = []
    for _ in range(n):
        learner.begin_episode(fb)
        for _ in range(learner.config.steps_per_episode):
            learner.act(fb)
            learner.reward(float(rng.normal()), fresh=fresh)
        records.append(learner.end_episode())
    return records


def test_steps_answering_stale_feedback_train_no_skill():
    """Over a robot link, a step whose command answered feedback older than
    the link's bound (``reward(r, fresh=False)``) trains nothing: episodes of
    only such steps leave the motor and premotor weights, the critics and
    the templates where they were (recorded as skipped); the same episodes
    fresh move them all."""

    def learned(fresh: bool) -> dict[str, np.ndarray]:
        net = two_skill_network()
        learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=1)
        net.reset(np.array([LEVEL]))
        records = run_episodes(
            learner, np.array([LEVEL + 0.05]), 6, np.random.default_rng(0), fresh
        )
        assert all((r["growth/event"] == "skipped") == (not fresh) for r in records)
        p = net.params
        return {"M": learner.theta_M, "PM": learner.theta_PM, "V": p.W_V, "O": p.W_O}

    net = two_skill_network()
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=1)
    before = {
        "M": learner.theta_M.copy(),
        "PM": learner.theta_PM.copy(),
        "V": net.params.W_V.copy(),
        "O": net.params.W_O.copy(),
    }
    stale, fresh = learned(False), learned(True)
    for k in before:
        np.testing.assert_array_equal(stale[k], before[k], err_msg=k)
        assert not np.array_equal(fresh[k], before[k]), k


def test_no_forgetting_of_inactive_subnetworks():
    """Fig. noforget: with skill 0 active, skill 1's W_M rows and every
    within-subnetwork W_PM entry stay exactly as they were."""
    net = two_skill_network()
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=1)
    net.reset(np.array([LEVEL]))
    before_m, before_pm = learner.theta_M.copy(), learner.theta_PM.copy()
    run_episodes(learner, np.array([LEVEL]), 12, np.random.default_rng(0))
    assert not np.array_equal(learner.theta_M[0:4], before_m[0:4]), "active skill learns"
    np.testing.assert_array_equal(learner.theta_M[4:8], before_m[4:8])
    same = net.structure.same_subnetwork()
    np.testing.assert_array_equal(learner.theta_PM[same], before_pm[same])
    assert not np.array_equal(learner.theta_PM[~same], before_pm[~same]), "supplementary learns"
    np.testing.assert_array_equal(learner.theta_PM[:, 4:8], before_pm[:, 4:8])


def test_no_supplementary_ablation_keeps_w_pm():
    net = two_skill_network()
    learner = GollumLearner(
        net, LearnerConfig.from_dict({"neurogenesis": False, "supplementary.on": False}), seed=1
    )
    before = learner.theta_PM.copy()
    run_episodes(learner, np.array([LEVEL]), 5, np.random.default_rng(0))
    np.testing.assert_array_equal(learner.theta_PM, before)


def test_learns_a_synthetic_target():
    """End to end through the network: reward −‖M − target‖² per step."""
    net = GollumNetwork(2, OutputSpec.uniform(2, limit=1.5))
    learner = GollumLearner(net, LearnerConfig(), seed=0)
    net.reset()
    target, fb, curve = np.array([0.5, -0.3]), np.zeros(2), []
    for _ in range(200):
        learner.begin_episode()
        for _ in range(30):
            learner.act(fb)
            learner.reward(-np.sum((net.signals_M - target) ** 2))
        curve.append(learner.end_episode()["learn/reward"])
    assert np.mean(curve[-20:]) > 0.25 * np.mean(curve[:20])  # error at least 4× smaller


def faster_is_better(cfg, shortest_cycle=None, episodes=150):
    """A two-skill learner paid for a faster rhythm (each step's reward is
    the active skill's explored τ): the learner, each episode's explored
    τ' and the τ after each update."""
    net = two_skill_network()
    learner = GollumLearner(net, cfg, seed=0, shortest_cycle=shortest_cycle)
    net.reset(np.array([LEVEL]))
    fb, explored, learned = np.array([LEVEL]), [], []
    for _ in range(episodes):
        learner.begin_episode(fb)
        explored.append(net.taus)  # τ' of this episode
        for _ in range(cfg.steps_per_episode):
            learner.act(fb)
            learner.reward(float(explored[-1][0]))  # faster is better
        learner.end_episode()
        learned.append(net.taus)  # τ after the update
    return learner, explored, learned


def test_tau_is_learned_toward_better_rhythms_within_bounds_and_only_where_active():
    """Learned frequency: with a reward that pays for a faster rhythm, the
    active skill's τ climbs to tau_max and stops there, σ_τ stays within its
    bounds, and the inactive skill keeps its τ exactly."""
    cfg = LearnerConfig.from_dict(
        {"neurogenesis": False, "tau.sigma": 0.05, "tau.lr": 1.0, "tau.max": 0.4}
    )
    learner, explored, learned = faster_is_better(cfg)
    assert learned[-1][0] == pytest.approx(0.4), "climbs to tau_max"
    assert all(0.18 <= t[0] <= 0.4 for t in learned[50:]) and max(t[0] for t in explored) <= 0.4
    assert all(t[1] == 0.18 for t in learned), "the inactive skill keeps its τ"
    assert cfg.tau.sigma_min <= learner.timing.sigma.min() <= learner.timing.sigma.max() <= 0.05


def test_tau_fixed_draws_nothing_and_changes_nothing():
    net = two_skill_network()
    learner = GollumLearner(
        net, LearnerConfig.from_dict({"neurogenesis": False, "tau.sigma": 0.0}), seed=1
    )
    run_episodes(learner, np.array([LEVEL]), 5, np.random.default_rng(0))
    np.testing.assert_array_equal(net.taus, [0.18, 0.18])


QUADRUPED = OutputSpec(
    names=tuple(f"{leg}_{joint}" for leg in ("LF", "LH", "RF", "RH") for joint in ("hip", "knee")),
    gains=np.ones(8),
    offsets=np.linspace(-0.2, 0.2, 8),  # a posture that differs per leg
    lower=np.full(8, -1.5),
    upper=np.full(8, 1.5),
)
TROT = (("LF", "RH"), ("LH", "RF"))


def test_gait_encoding_learns_one_trajectory_per_joint_type_half_a_cycle_apart():
    """encoding="gait": explored and learned W_M keep one column per joint
    type and ring, the other leg group's rolled by half the ring; the legs
    of a group then move their joints of a type identically, step by step;
    the weights still learn, and a second, inactive skill keeps its own."""
    net = GollumNetwork(1, QUADRUPED)
    net.grow(0)
    cfg = LearnerConfig(neurogenesis=False, encoding="gait")
    learner = GollumLearner(net, cfg, seed=0, gait=TROT)
    net.reset(np.array([0.0]))
    col = {name: i for i, name in enumerate(QUADRUPED.names)}
    rng, skill_1 = np.random.default_rng(0), learner.theta_M[4:].copy()

    def tied(w):  # both rings: LF = RH, LH = RF = LF rolled by two neurons
        rings = w.reshape(2, 4, 8)
        for joint in ("hip", "knee"):
            lf, rh = rings[:, :, col[f"LF_{joint}"]], rings[:, :, col[f"RH_{joint}"]]
            late = rings[:, :, [col[f"LH_{joint}"], col[f"RF_{joint}"]]]
            np.testing.assert_array_equal(lf, rh)
            np.testing.assert_array_equal(late, np.roll(lf, 2, axis=1)[:, :, None].repeat(2, 2))

    for _ in range(6):
        learner.begin_episode(np.array([0.0]))
        tied(net.params.W_M)  # the explored θ'
        for _ in range(cfg.steps_per_episode):
            learner.act(np.array([0.0]))
            m = net.signals["M"]
            assert m[col["LF_hip"]] == m[col["RH_hip"]] and m[col["LH_knee"]] == m[col["RF_knee"]]
            learner.reward(float(rng.normal()))
        learner.end_episode()
        tied(learner.theta_M)
    assert np.abs(learner.theta_M[:4]).max() > 0, "the active skill learns"
    np.testing.assert_array_equal(learner.theta_M[4:], skill_1)


def test_sided_encoding_ties_each_side_apart_so_the_sides_can_differ():
    """encoding="sided": the gait encoding per side (the env's ``sides``):
    on each side a leg of the late group is its twin rolled by half the
    ring, and the left and right trajectories are learned apart; a body
    with a gait but no sides is refused with what to use instead."""
    net = GollumNetwork(1, QUADRUPED)
    learner = GollumLearner(
        net, LearnerConfig(encoding="sided"), 0, gait=TROT, sides=(("LF", "LH"), ("RF", "RH"))
    )
    net.reset(np.array([0.0]))
    run_episodes(learner, np.array([0.0]), 4, np.random.default_rng(0))
    w, col = learner.theta_M, {name: i for i, name in enumerate(QUADRUPED.names)}
    for joint in ("hip", "knee"):
        for early, late in (("LF", "LH"), ("RH", "RF")):  # the trot's groups, per side
            np.testing.assert_array_equal(
                w[:, col[f"{late}_{joint}"]], np.roll(w[:, col[f"{early}_{joint}"]], 2)
            )
        assert not np.allclose(w[:, col[f"LF_{joint}"]], w[:, col[f"RH_{joint}"]]), "sides tied"
    with pytest.raises(ValueError, match="no sides: use encoding='gait'"):
        GollumLearner(GollumNetwork(1, QUADRUPED), LearnerConfig(encoding="sided"), gait=TROT)


def test_gait_encoding_without_a_gait_is_the_joint_encoding_and_names_are_checked():
    """A body without leg groups keeps one column per joint (as the
    CPG-RBF's direct encoding): the same run as encoding="joint"."""
    runs = []
    for encoding in ("joint", "gait"):
        net = GollumNetwork(1, QUADRUPED)
        learner = GollumLearner(net, LearnerConfig(encoding=encoding), seed=0)
        net.reset(np.array([0.0]))
        run_episodes(learner, np.array([0.0]), 3, np.random.default_rng(0))
        runs.append(learner.theta_M)
    np.testing.assert_array_equal(*runs)
    assert np.abs(runs[0]).max() > 0
    with pytest.raises(ValueError, match="encoding must be 'joint', 'gait' or 'sided'"):
        LearnerConfig(encoding="tripod")


@pytest.mark.parametrize(
    "field, value",
    [("primary.lr", float("inf")), ("primary.step_clip", 1e400), ("mask_epsilon", float("nan")),
     ("mask_epsilon", -0.1), ("growth.mismatch_floor", float("nan")), ("tau.max", float("inf")),
     ("supplementary.sigma", float("nan")), ("primary.lr", 1e300), ("steps_per_episode", 10**9),
     ("advantage_clip", -1e300)],
)  # fmt: skip
def test_every_setting_out_of_its_range_is_refused_by_name(field, value):
    with pytest.raises(ValueError, match=f"LearnerConfig.{re.escape(field)}"):
        LearnerConfig.from_dict({field: value})


NUMBERS = [name for name, v in leaves(LearnerConfig()) if type(v) in (int, float)]


@pytest.mark.parametrize("value", [float("nan"), float("inf"), 1e300, -1e300])
def test_every_number_of_the_learner_is_checked_by_name(value):
    assert len(NUMBERS) > 30 and "growth.patience" in NUMBERS and "tau.sigma" in NUMBERS
    for name in NUMBERS:
        with pytest.raises(ValueError, match=re.escape(name)):
            LearnerConfig.from_dict({name: value})


def test_json_the_project_writes_holds_no_nan(tmp_path):
    import json

    from gollum.atomic import write_json

    path = write_json(tmp_path / "x.json", {"a": float("nan"), "b": [1.0, float("inf")], "c": 2})
    assert json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(c)) == {
        "a": None,
        "b": [1.0, None],
        "c": 2,
    }


def test_a_grown_network_learns_on_its_active_skill_as_on_the_whole_matrix(monkeypatch):
    """From ``SPARSE_FROM`` neurons on, the critics' curvature and the
    supplementary PGPE update are computed on the active skill's neurons
    only; the learner then reaches the numbers of the whole-matrix
    computation (to rounding) on a network of 20 subnetworks."""
    import gollum.learning.critics as critics_module
    import gollum.learning.pgpe as pgpe_module
    from gollum.network.classifier import fit_selection
    from gollum.network.structure import SPARSE_FROM

    def learned() -> dict[str, np.ndarray]:
        rng = np.random.default_rng(0)
        net = GollumNetwork(3, OutputSpec.uniform(4))
        for k in range(1, 20):
            net.grow(k - 1)
        assert net.n_neurons >= SPARSE_FROM
        net.params.W_O[:] = np.repeat(rng.normal(0, 1, (20, 3)), 4, axis=0)
        fit_selection(net.params, net.structure, max_iter=50)
        fb = net.params.W_O[4 * 7]
        net.reset(fb)
        learner = GollumLearner(
            net,
            LearnerConfig.from_dict({"neurogenesis": False, "growth.max_subnetworks": 64}),
            seed=0,
        )
        run_episodes(learner, fb, 4, rng)
        p = net.params
        return {
            "M": learner.theta_M,
            "PM": learner.theta_PM,
            "sPM": learner.sigma_PM,
            "V": p.W_V,
            "O": p.W_O,
        }

    sparse = learned()
    for module in (critics_module, pgpe_module):
        monkeypatch.setattr(module, "SPARSE_FROM", 10**9)
    whole = learned()
    for k in sparse:
        np.testing.assert_allclose(sparse[k], whole[k], rtol=1e-9, atol=1e-12, err_msg=k)


def test_a_learned_tau_stays_within_the_robots_shortest_cycle():
    """A robot that declares its shortest gait cycle (the env's
    ``shortest_cycle``, in control steps) bounds each skill's τ below
    tau_max: with a reward that pays for a faster rhythm τ climbs to the
    cycle's τ and stops there, and the ring at that τ takes the cycle's
    steps; a robot slower than tau_min's cycle walks at its own bound."""
    from gollum.network.timing import cycle_steps, ring_period, tau_for_cycle

    bound = tau_for_cycle(16.0)
    assert cycle_steps(bound) == pytest.approx(16.0)
    assert ring_period(bound, 2) == pytest.approx(16.0, abs=1.0)
    cfg = LearnerConfig.from_dict({"neurogenesis": False, "tau.sigma": 0.05, "tau.lr": 1.0})
    _, explored, learned = faster_is_better(cfg, 16.0)
    fastest = max(t[0] for t in explored)
    assert learned[-1][0] == pytest.approx(bound) and fastest <= bound < cfg.tau.max
    assert learned[-1][1] == 0.18, "the inactive skill keeps its τ"
    slow = tau_for_cycle(40.0)
    assert slow < cfg.tau.min
    assert faster_is_better(cfg, 40.0)[2][-1].tolist() == [slow, slow]
    explored = faster_is_better(cfg, 11.0)[1]
    assert max(t[0] for t in explored) == cfg.tau.max, "a faster robot: tau_max binds"
