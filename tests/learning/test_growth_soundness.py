"""Neurogenesis and dual learning are sound: critics converge, the ring never
stalls, reuse reaches its skill, ablations change what they name, and
supplementary learning helps where only W_PM can help."""

import copy
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gollum.learning import critics
from gollum.learning.config import LearnerConfig
from gollum.learning.health import RingHealth
from gollum.learning.learner import GollumLearner
from gollum.learning.neurogenesis import holders, preferred_subnetwork, templates
from gollum.learning.synthetic import FROZEN_PRIMARY, supplementary_task_reward
from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, fit_selection
from gollum.network.timing import ring_period

F = 6
TEMPLATES = 0.3 * np.eye(F)
PERIOD = ring_period(NetworkConfig().tau, 1)


def chain(sources: list[int], joints: int = 3, seed: int = 0) -> GollumNetwork:
    """A network grown from the given sources, skill k's template e_k."""
    net = GollumNetwork(F, OutputSpec.uniform(joints, limit=1.5))
    net.params.W_O[:4] = TEMPLATES[0]
    for k, source in enumerate(sources, start=1):
        net.grow(source)
        net.params.W_O[4 * k : 4 * k + 4] = TEMPLATES[k]
    net.params.W_M[:] = np.random.default_rng(seed).normal(0, 0.5, net.params.W_M.shape)
    net.params.W_V[:] = 1.0
    net.params.W_Vd[:] = 0.05
    net.params.W_Od[:] = 0.02
    fit_selection(net.params, net.structure)
    return net


def leads(net: GollumNetwork, fb: np.ndarray, steps: int) -> np.ndarray:
    out = []
    for _ in range(steps):
        net.step(fb)
        out.append(int(np.argmax(net.C)))
    return np.array(out)


def longest_dwell(lead: np.ndarray) -> int:
    change = np.flatnonzero(np.diff(lead) != 0)
    edges = np.concatenate([[-1], change, [len(lead) - 1]])
    return int(np.diff(edges).max())


# ------------------------------------------------------------------ critics
def test_one_basis_critic_fit_reaches_its_target_and_stays():
    w, b, y = np.zeros(1), np.ones((25, 1)), np.ones(25)
    for _ in range(4):
        w = critics.descend(w, b, y, lr=2.0, iterations=5)
        assert abs(w[0] - 1.0) < 1e-9


@given(st.integers(0, 10_000))
@settings(max_examples=25, deadline=None)
def test_critic_error_shrinks_monotonically_on_a_fixed_batch(seed):
    rng = np.random.default_rng(seed)
    b = rng.random((60, 8)) ** 4
    b /= b.sum(axis=1, keepdims=True)
    y = rng.normal(size=60)
    best = np.linalg.lstsq(b, y, rcond=None)[0]
    floor = np.mean((b @ best - y) ** 2)
    w, losses = np.zeros(8), []
    for _ in range(30):
        w = critics.descend(w, b, y, lr=2.0)
        losses.append(np.mean((b @ w - y) ** 2) - floor)
    assert np.all(np.diff(losses) <= 1e-12)


# ------------------------------------------------------------------ growth
def test_growth_from_a_later_skill_enters_and_cycles_the_new_ring():
    new = TEMPLATES[1] + TEMPLATES[2]  # nearer skill 1 than skill 0, outside its band
    for transfer, source in (("previous", 1), ("first", 0)):
        net = chain([0], seed=1)
        net.reset(TEMPLATES[0])
        leads(net, TEMPLATES[1], 100)
        learner = GollumLearner(
            net,
            LearnerConfig.from_dict({"growth.transfer": transfer, "growth.patience": 1}),
            seed=0,
        )
        learner.begin_episode(new)
        for _ in range(30):
            learner.act(new)
            learner.reward(0.0)
        record = learner.end_episode()
        assert (record["growth/event"], record["growth/source"]) == ("grow", source)
        assert record["growth/active"] == 1, "grown while skill 1, not the first, was active"
        lead = leads(net, new, int(4 * PERIOD))
        assert set(lead[int(2 * PERIOD) :]) == {8, 9, 10, 11}, "enters and cycles the new ring"


def test_naive_init_changes_the_weights_only():
    nets = {}
    for transfer in ("previous", "first"):
        net = chain([0], seed=2)
        source = 1 if transfer == "previous" else 0
        net.grow(source)
        nets[transfer] = net
    a, b = nets["previous"], nets["first"]
    np.testing.assert_array_equal(a.structure.kappa, b.structure.kappa)
    np.testing.assert_array_equal(a.params.W_M[8:], a.params.W_M[4:8])
    np.testing.assert_array_equal(b.params.W_M[8:], b.params.W_M[0:4])


def test_reuse_reaches_the_reused_skill_and_leaves_the_others_alone():
    net = chain([0, 1, 2], seed=0)  # 0 → 1 → 2 → 3, as on the slope sequence
    net.reset(TEMPLATES[0])
    for k in range(4):
        leads(net, TEMPLATES[k], 100)
    assert int(np.argmax(net.C)) // 4 == 3
    learner = GollumLearner(net, LearnerConfig(), seed=0)
    before = net.params.copy()
    theta = learner.theta_M.copy()
    events = []
    for _ in range(6):  # the condition of skill 0 is back
        learner.begin_episode(TEMPLATES[0])
        for _ in range(30):
            learner.act(TEMPLATES[0])
            learner.reward(0.0)
        events.append(learner.end_episode()["growth/event"])
    assert int(np.argmax(net.C)) // 4 == 0, "the ring is in the reused skill"
    assert "grow" not in events and net.n_subnetworks == 4
    others = slice(4, 16)
    np.testing.assert_array_equal(learner.theta_M[others], theta[others])
    for name in ("W_O", "W_Od", "W_V", "W_Vd"):
        np.testing.assert_array_equal(
            getattr(net.params, name)[others], getattr(before, name)[others]
        )
    assert np.abs(learner.theta_M[0:4] - theta[0:4]).sum() > 0, "skill 0 is the one learning"


@given(
    sources=st.lists(st.integers(0, 4), min_size=1, max_size=5),
    selections=st.lists(
        st.tuples(st.integers(0, 5), st.integers(1, 40), st.booleans()), min_size=1, max_size=12
    ),
    seed=st.integers(0, 1000),
)
@settings(max_examples=40, deadline=None)
def test_every_skill_reachable_and_the_ring_never_stalls(sources, selections, seed):
    sources = [min(s, k) for k, s in enumerate(sources)]  # grow from any existing skill
    net = chain(sources, seed=seed)
    k = net.n_subnetworks
    rng = np.random.default_rng(seed)
    net.reset(TEMPLATES[0])
    lead = []
    for skill, steps, random_fb in selections:
        fb = rng.uniform(-1, 1, F) if random_fb else TEMPLATES[skill % k]
        part = leads(net, fb, steps + int(3 * PERIOD))
        lead.append(part)
        if not random_fb:
            assert set(part[-int(PERIOD) :] // 4) == {skill % k}, "reached within two periods"
    assert longest_dwell(np.concatenate(lead)) <= 2 * PERIOD, "no stall beyond two periods"


@given(
    sources=st.lists(st.integers(0, 3), min_size=1, max_size=4),
    skill=st.integers(0, 4),
    seed=st.integers(0, 1000),
)
@settings(max_examples=25, deadline=None)
def test_a_learning_episode_leaves_unselected_skills_unchanged(sources, skill, seed):
    sources = [min(s, k) for k, s in enumerate(sources)]
    net = chain(sources, seed=seed)
    skill %= net.n_subnetworks
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=seed)
    rng = np.random.default_rng(seed)
    before = net.params.copy()
    theta_m, sigma_m = learner.theta_M.copy(), learner.sigma_M.copy()
    theta_pm = learner.theta_PM.copy()
    selected = set()
    for _ in range(3):
        learner.begin_episode(TEMPLATES[skill])
        for _ in range(30):
            learner.act(TEMPLATES[skill])
            selected.add(net.selected)
            learner.reward(float(rng.normal()))
        learner.end_episode()
    for s in set(range(net.n_subnetworks)) - selected:
        rows = net.structure.neurons(s)
        np.testing.assert_array_equal(learner.theta_M[rows], theta_m[rows])
        np.testing.assert_array_equal(learner.sigma_M[rows], sigma_m[rows])
        np.testing.assert_array_equal(learner.theta_PM[:, rows], theta_pm[:, rows])
        for name in ("W_O", "W_Od"):
            np.testing.assert_array_equal(
                getattr(net.params, name)[rows], getattr(before, name)[rows]
            )


# ------------------------------------------------------------ supplementary
def test_supplementary_learning_beats_off_where_only_w_pm_helps():
    """The task of :mod:`gollum.learning.synthetic`, shortened, primary frozen."""
    on = [supplementary_task_reward(FROZEN_PRIMARY, s, episodes=150) for s in range(3)]
    off = [
        supplementary_task_reward({**FROZEN_PRIMARY, "supplementary": False}, s, episodes=150)
        for s in range(3)
    ]
    assert all(a > b for a, b in zip(on, off, strict=True))


# ------------------------------------------------------ growth decisions
def _episode(learner: GollumLearner, fb: np.ndarray, rewards: np.ndarray) -> tuple[dict, set]:
    """One learning episode on feedback ``fb``; its record and the skills selected."""
    learner.begin_episode(fb)
    selected = set()
    for r in rewards:
        learner.act(fb)
        selected.add(learner.net.selected)
        learner.reward(float(r))
    return learner.end_episode(), selected


def _skill(net: GollumNetwork, learner: GollumLearner, k: int) -> dict[str, np.ndarray]:
    """Everything skill ``k`` has learned: its motor rows, σ, the W_PM columns
    it supplies, its critics and its template."""
    rows = net.structure.neurons(k)
    out = {"theta_M": learner.theta_M[rows], "sigma_M": learner.sigma_M[rows]}
    out.update(theta_PM=learner.theta_PM[:, rows], sigma_PM=learner.sigma_PM[:, rows])
    out.update({n: getattr(net.params, n)[rows] for n in ("W_O", "W_Od", "W_V", "W_Vd")})
    return {k: v.copy() for k, v in out.items()}


def test_a_skill_not_selected_in_an_episode_keeps_everything_exactly():
    """Its older episodes in the replay do not move it (critics included)."""
    net = chain([0], seed=3)
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=3)
    rng = np.random.default_rng(3)
    for _ in range(4):
        _episode(learner, TEMPLATES[0], rng.normal(size=30))
    checked = 0
    for _ in range(6):
        before = _skill(net, learner, 0)
        _, selected = _episode(learner, TEMPLATES[1], rng.normal(size=30))
        if 0 not in selected:
            checked += 1
            for name, value in _skill(net, learner, 0).items():
                np.testing.assert_array_equal(value, before[name], err_msg=f"{name} moved")
    assert checked >= 4


def test_a_skill_entered_during_an_episode_is_explored_and_learns_from_it():
    net = chain([0], seed=4)
    net.reset(TEMPLATES[0])
    leads(net, TEMPLATES[0], 50)
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=4)
    theta = learner.theta_M.copy()
    _, selected = _episode(learner, TEMPLATES[1], np.random.default_rng(4).normal(size=30))
    assert 1 in selected
    assert np.abs(learner.theta_M[4:8] - theta[4:8]).sum() > 0


def test_a_reuse_routes_the_i_layer_to_the_reused_skill():
    """Skill 1's template moved (it learned) since I' was fitted: its band
    holds the feedback, but the stale I' sends it to skill 0. The reuse
    retrains I' so that skill 1 is the one that runs, and keeps running."""
    net = chain([0], seed=5)
    moved = 0.25 * np.eye(F)[0] + 0.1 * np.eye(F)[1]
    net.params.W_O[4:8] = moved
    assert preferred_subnetwork(net, moved) == 0
    assert holders(net, moved, 0.01).tolist() == [False, True]
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(), seed=5)
    record, _ = _episode(learner, moved, np.full(30, 0.1))
    assert (record["growth/event"], record["growth/source"]) == ("reuse", 1)
    assert preferred_subnetwork(net, moved) == 1 and net.n_subnetworks == 2
    _, selected = _episode(learner, moved, np.full(30, 0.1))
    assert selected == {1}


def test_reuse_picks_the_nearest_of_the_skills_that_hold_the_feedback():
    net = chain([0, 1], seed=5)
    net.params.W_Od[:] = 0.5  # every band holds the feedback
    fb = 0.9 * TEMPLATES[2] + 0.1 * TEMPLATES[0]
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(), seed=5)
    record, _ = _episode(learner, fb, np.full(30, 0.1))
    assert record["growth/source"] == 2 and preferred_subnetwork(net, fb) == 2


def test_a_new_skill_band_holds_its_condition_and_no_other():
    net = chain([], seed=6)
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig.from_dict({"growth.patience": 1}), seed=6)
    rng = np.random.default_rng(6)
    learner.begin_episode(TEMPLATES[1])
    for _ in range(30):
        learner.act(TEMPLATES[1] + 0.01 * rng.standard_normal(F))
        learner.reward(0.1)
    assert learner.end_episode()["growth/event"] == "grow"
    for k in range(F):
        assert holders(net, TEMPLATES[k], 0.01)[1] == (k == 1), f"skill 1 on template {k}"


def test_growth_at_max_subnetworks_is_recorded_and_warned_once():
    net = chain([0], seed=7)
    net.reset(TEMPLATES[0])
    learner = GollumLearner(
        net, LearnerConfig.from_dict({"growth.patience": 1, "growth.max_subnetworks": 2}), seed=7
    )
    with pytest.warns(RuntimeWarning, match="max_subnetworks=2"):
        record, _ = _episode(learner, TEMPLATES[2], np.full(30, 0.1))
    assert record["growth/event"] == "cap" and net.n_subnetworks == 2
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        record, _ = _episode(learner, TEMPLATES[2], np.full(30, 0.1))
    assert record["growth/event"] == "cap"


def test_the_steps_into_a_known_skill_are_no_observation_mismatch():
    """The ring's way from skill 0 to skill 1 is predicted by skill 0's
    template: those steps do not count against skill 1 (the mismatch stays
    well below the 0.3 between the two templates; 0.26 if they counted)."""
    net = chain([0], seed=8)
    net.reset(TEMPLATES[0])
    leads(net, TEMPLATES[0], 50)
    learner = GollumLearner(net, LearnerConfig(), seed=8)
    record, selected = _episode(learner, TEMPLATES[1], np.full(30, 0.1))
    assert selected == {1}
    assert record["growth/observation_gap"] < 0.15 and record["growth/event"] != "grow"


def test_ring_health_counts_a_stall_and_not_a_cycling_ring():
    net = chain([], seed=9)
    period = int(PERIOD) + 2
    assert RingHealth(net).update([0] * (3 * period))["health/stalled_steps"] > 0
    cycling = [i % 4 for i in range(3 * period)]
    assert RingHealth(net).update(cycling)["health/stalled_steps"] == 0


def test_a_template_learns_only_from_the_steps_its_skill_was_selected_on():
    """Skill 0's bases still lead while the ring moves to skill 1 (selected):
    skill 0's template must not learn skill 1's feedback from those steps,
    though the replay keeps them when skill 0 is selected again."""
    net = chain([0], seed=10)
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=10)
    for fb in (0, 0, 0, 1, 0, 0):
        _episode(learner, TEMPLATES[fb], np.full(30, 0.1))
    np.testing.assert_array_equal(net.params.W_O[0:4, 1], 0.0)


def test_a_gradual_change_grows_skills_and_leaves_the_old_condition_its_own():
    """A ramp away from skill 0's condition: skill 0's template stays within
    its anchored band, new skills grow along the ramp, and the old condition
    is still served by skill 0."""
    net = chain([], seed=11)
    net.reset(TEMPLATES[0])
    cfg = LearnerConfig(neurogenesis=True)
    learner = GollumLearner(net, cfg, seed=11)
    rng = np.random.default_rng(11)
    ramp = [0.0] * (cfg.growth.template_anchor + 10) + list(np.linspace(0.0, 0.3, 150)) + [0.3] * 20
    for i, x in enumerate(ramp):  # noise wider than a ramp's step: each episode is in the band
        if i == cfg.growth.template_anchor + 10:
            home = templates(net)[0][0, 1]
        learner.begin_episode(TEMPLATES[0])
        for _ in range(30):
            learner.act(TEMPLATES[0] + x * np.eye(F)[1] + 0.03 * rng.standard_normal(F))
            learner.reward(0.1)
        learner.end_episode()
    o, _ = templates(net)
    assert net.n_subnetworks >= 2
    assert abs(o[0, 1] - home) < 0.1, "skill 0 stayed within a third of the ramp of home"
    assert preferred_subnetwork(net, TEMPLATES[0]) == 0
    assert preferred_subnetwork(net, TEMPLATES[0] + 0.3 * np.eye(F)[1]) != 0


def test_supplementary_noise_on_a_skill_not_selected_in_an_episode_teaches_nothing():
    """An episode's W_PM noise on the columns of a skill that the I layer did
    not select in it (skill 0, while the ring still ran in it on its way to
    skill 1) enters no update: changing it leaves θ_PM and σ_PM bit-identical."""
    net = chain([0], seed=12)
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=12)
    rng = np.random.default_rng(12)
    for fb in (0, 0, 0, 1):
        _, selected = _episode(learner, TEMPLATES[fb], rng.normal(size=30))
    assert selected == {1}
    twin = copy.deepcopy(learner)
    switch = list(twin.replay)[-1]
    switch.eps_PM[4:8, 0:4] = rng.normal(0, 0.05, (4, 4))  # skill 1's rows, skill 0's bases
    rewards = rng.normal(size=30)
    for a in (learner, twin):
        _, selected = _episode(a, TEMPLATES[0], rewards)
        assert 0 in selected
    np.testing.assert_array_equal(twin.theta_PM, learner.theta_PM)
    np.testing.assert_array_equal(twin.sigma_PM, learner.sigma_PM)


def test_the_steps_into_a_skill_do_not_scale_its_template():
    """The ring enters skill 0 from skill 1 on skill 0's own feedback: its
    template (already exact) must stay exact; fitted on the steps into it,
    where its bases carry only part of ΣB, it was scaled up."""
    net = chain([0], seed=13)
    net.reset(TEMPLATES[1])
    leads(net, TEMPLATES[1], 60)  # the ring runs in skill 1
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=13)
    for _ in range(3):
        _episode(learner, TEMPLATES[0], np.full(30, 0.1))
    np.testing.assert_allclose(
        net.params.W_O[0:4], np.broadcast_to(TEMPLATES[0], (4, F)), atol=1e-9
    )


def _stale(net: GollumNetwork, skill: int, fb: np.ndarray, moved: np.ndarray) -> None:
    """I' fitted while ``skill``'s template was at ``fb``; the template has
    since moved to ``moved`` (it learned), I' not refitted."""
    net.params.W_O[4 * skill : 4 * skill + 4] = fb
    fit_selection(net.params, net.structure)
    net.params.W_O[4 * skill : 4 * skill + 4] = moved


def test_reuse_picks_the_nearest_holder_not_the_first():
    net = chain([0, 1], seed=14)
    fb = 0.9 * TEMPLATES[2] + 0.1 * TEMPLATES[0]
    _stale(net, 1, fb, TEMPLATES[1])  # the stale I' sends fb to skill 1, which no longer holds it
    net.params.W_Od[0:4] = net.params.W_Od[8:12] = 0.5  # skills 0 and 2 hold it; 2 is nearer
    assert preferred_subnetwork(net, fb) == 1
    assert holders(net, fb, 0.01).tolist() == [True, False, True]
    net.reset(TEMPLATES[1])
    leads(net, TEMPLATES[1], 60)
    learner = GollumLearner(net, LearnerConfig(), seed=14)
    record, _ = _episode(learner, fb, np.full(30, 0.1))
    assert (record["growth/event"], record["growth/source"]) == ("reuse", 2)


def test_the_paper_rule_decides_on_an_i_layer_retrained_on_todays_templates():
    """Under the paper's rule the reused skill is the I layer's winner; with
    an I' fitted before skill 1's template moved, the winner is stale and a
    skill that holds the feedback would be grown again."""
    from gollum.learning.profiles import profile

    net = chain([0], seed=15)
    moved = 0.25 * np.eye(F)[0] + 0.1 * np.eye(F)[1]
    _stale(net, 1, TEMPLATES[1], moved)
    assert preferred_subnetwork(net, moved) == 0
    net.reset(TEMPLATES[0])
    learner = GollumLearner(net, profile("paper").configs()[0], seed=15)
    record, _ = _episode(learner, moved, np.full(30, -1.0))  # below every value: double mismatch
    assert record["growth/event"] == "reuse" and net.n_subnetworks == 2
