"""Properties of the ring, bases and switching (paper §Interpretable Neural Control)."""

import numpy as np
import pytest

from gollum.network import GollumNetwork, NetworkConfig, OutputSpec
from gollum.network.examples import LEVEL, SLOPE, two_skill_network


def run(net: GollumNetwork, steps: int, fb: np.ndarray | None = None) -> dict[str, np.ndarray]:
    fb = np.zeros(net.n_feedback) if fb is None else fb
    rows = []
    for _ in range(steps):
        net.step(fb)
        rows.append((net.C.copy(), net.B.copy()))
    return {"C": np.array([r[0] for r in rows]), "B": np.array([r[1] for r in rows])}


def single(tau: float = 0.18, inhibition: str = "code") -> GollumNetwork:
    net = GollumNetwork(
        3, OutputSpec.uniform(2), NetworkConfig(tau=tau, basis_inhibition=inhibition)
    )
    net.reset()
    return net


def onsets(lead: np.ndarray, neuron: int) -> np.ndarray:
    return np.flatnonzero((lead[1:] == neuron) & (lead[:-1] != neuron)) + 1


@pytest.mark.parametrize("inhibition", ["paper", "code"])
def test_ring_propagates_in_order_forever(inhibition):
    lead = run(single(inhibition=inhibition), 600)["C"].argmax(axis=1)
    changes = lead[np.flatnonzero(np.diff(lead)) + 1]
    assert len(changes) > 80
    assert np.all(np.diff(changes) % 4 == 1), "C must step 0→1→2→3→0 and never skip"


def test_one_state_active_at_a_time():
    c = run(single(), 400)["C"]
    assert np.all((c > 0.5).sum(axis=1) <= 2)
    assert np.mean((c > 0.5).sum(axis=1) == 1) > 0.85


def test_period_shortens_as_tau_grows():
    periods = []
    for tau in (0.1, 0.18, 0.3):
        lead = run(single(tau), 400)["C"].argmax(axis=1)
        periods.append(np.diff(onsets(lead, 0)).mean())
    assert periods[0] > periods[1] > periods[2]


def test_each_skill_walks_at_its_own_tau():
    """τ per subnetwork: skill 1 retimed to 0.4 cycles faster than skill 0
    at 0.18 in the same network, and a whole-network retime sets both."""
    from gollum.interpret.modify import retime

    net = retime(two_skill_network(), 0.4, skill=1)
    np.testing.assert_array_equal(net.taus, [0.18, 0.4])
    periods = []
    for fb in (LEVEL, SLOPE):
        net.reset(np.array([fb]))
        lead = run(net, 300, np.array([fb]))["C"].argmax(axis=1)[100:]
        first = 0 if fb == LEVEL else 4
        assert set(lead // 4) == {first // 4}, "the selected skill's ring cycles"
        periods.append(np.diff(onsets(lead, first)).mean())
    assert periods[0] > 1.3 * periods[1]  # ≈ 22 vs ≈ 15 steps
    np.testing.assert_array_equal(retime(net, 0.25).taus, [0.25, 0.25])
    with pytest.raises(ValueError, match="skill 2 not in the network"):
        retime(net, 0.3, skill=2)
    with pytest.raises(ValueError, match="taus must be 2 values in"):
        net.set_taus(np.array([0.2, 1.2]))


@pytest.mark.parametrize("inhibition", ["paper", "code"])
def test_bases_triangular_and_overlap_only_neighbours(inhibition):
    b = run(single(inhibition=inhibition), 400)["B"][100:]
    non_neighbour = np.minimum(b[:, [0, 1]], b[:, [2, 3]])
    assert non_neighbour.max() < 0.05
    assert np.all((b > 0.05).sum(axis=1) <= 2)
    # one dominant basis at a time, each peak reached by a rise then a fall
    for i in range(4):
        d = np.sign(np.diff(b[:, i]))
        d = d[d != 0]
        rises_to_falls = np.sum((d[:-1] > 0) & (d[1:] < 0))
        cycles = len(onsets(b.argmax(axis=1), i))
        assert abs(rises_to_falls - cycles) <= 1, "each basis is one triangle per cycle"


def test_about_half_the_neurons_active():
    b = run(single(), 400)["B"][100:]
    share = (b > 1e-3).sum(axis=1).mean() / 4
    assert 0.4 <= share <= 0.7


def switching_run(schedule: list[tuple[int, float]]) -> np.ndarray:
    net = two_skill_network()
    net.reset(np.array([LEVEL]))
    leads = []
    for steps, theta in schedule:
        leads.append(run(net, steps, np.array([theta]))["C"].argmax(axis=1))
    return np.concatenate(leads)


def test_second_skill_takes_over_at_the_branch_and_cycles_there():
    lead = switching_run([(40, LEVEL), (120, SLOPE)])
    assert set(lead[:40]) <= {0, 1, 2, 3}
    tail = lead[80:]
    assert set(tail) == {4, 5, 6, 7}, "activity cycles inside the second ring"
    first_new = np.flatnonzero(lead >= 4)[0]
    assert lead[first_new] == 5 and lead[first_new - 1] == 0, "entered at the branch 0 → 5"


def test_first_skill_comes_back():
    lead = switching_run([(30, LEVEL), (90, SLOPE), (120, LEVEL)])
    assert set(lead[-60:]) == {0, 1, 2, 3}
    back = np.flatnonzero((lead[1:] < 4) & (lead[:-1] >= 4))[-1]
    assert (lead[back], lead[back + 1]) == (4, 1), "returned through the branch 4 → 1"


def test_a_weak_classification_still_selects_one_skill():
    """With every I' score low (no template near the feedback), the I layer
    still selects the best-scoring skill, so the ring keeps cycling."""
    net = two_skill_network()
    net.reset(np.array([LEVEL]))
    net.params.b_Ip[:] = -20.0
    net.params.b_Ip[4:] = -21.0
    net.params.W_Ip[:] = 0.0
    lead = run(net, 200, np.array([LEVEL]))["C"].argmax(axis=1)
    assert set(lead[-50:]) == {0, 1, 2, 3}


def _skills(net, fb):
    """The active skill (subnetwork of the strongest C) after each step."""
    return [(net.step(f), int(net.C.argmax()) // 4)[1] for f in fb]


def test_low_passed_selection_ignores_the_gait_pitch_swing():
    """A pitch swinging across the boundary of the two templates (the gait's
    ±0.1 rad on a slope) alternates the skills with the instantaneous FB of
    Eq. ip1, and holds the nearer skill when I' sees FB low-passed over a
    gait cycle; a lasting change still switches."""
    t = np.arange(600)
    swing = (0.13 + 0.1 * np.sin(2 * np.pi * t / 22))[:, None]  # mean nearer SLOPE (0.2)
    runs = {}
    for smoothing in (0.0, 22.0):
        net = two_skill_network(NetworkConfig(selection_smoothing=smoothing))
        net.reset(swing[0])
        runs[smoothing] = (net, _skills(net, swing))
    assert set(runs[0.0][1][200:]) == {0, 1}
    net, smoothed = runs[22.0]
    assert set(smoothed[200:]) == {1}
    assert set(_skills(net, np.full((200, 1), LEVEL))[-60:]) == {0}


@pytest.mark.parametrize("held", [(1, 3), (1, 3, 7)])
def test_a_deadlocked_c_layer_is_restarted_and_cycles_on(held):
    """C neurons that κ does not link, held on by their self-excitation
    (ring 0's second and fourth neurons; and the last of ring 1 as well),
    block each other's way on: the network restarts the selected skill's
    ring, counts it, and the ring cycles again."""
    net = two_skill_network()
    net.reset(np.array([LEVEL]))
    n = net.n_neurons
    state = np.zeros(3 * n)
    state[list(held)] = 1.0
    net.state = state
    lead = run(net, 400, np.array([LEVEL]))["C"].argmax(axis=1)
    assert net.deadlocks == 1
    assert len(onsets(lead, 0)) > 5, "the ring must cycle after the restart"
    assert set(lead[-100:]) == {0, 1, 2, 3}, "the selected skill (0, level) walks"


def test_a_deadlock_restarts_in_the_selected_skill_and_the_learner_records_it():
    """With the slope skill (1) selected, the restart puts ring 1's first
    neuron in the lead at once; the learner's record of that episode counts
    the deadlock, the next episode's none."""
    from gollum.learning.config import LearnerConfig
    from gollum.learning.learner import GollumLearner

    net = two_skill_network()
    learner = GollumLearner(net, LearnerConfig(neurogenesis=False), seed=0)
    fb = np.array([SLOPE])
    learner.begin_episode(fb)
    for _ in range(30):
        learner.act(fb)
        learner.reward(0.0)
    state = np.zeros(3 * net.n_neurons)
    state[[1, 3]] = 1.0
    net.state = state
    learner.act(fb)
    assert net.deadlocks == 1 and int(np.argmax(net.C)) == 4
    learner.reward(0.0)
    assert learner.end_episode()["health/deadlocks"] == 1
    learner.begin_episode(fb)
    for _ in range(30):
        learner.act(fb)
        learner.reward(0.0)
    assert learner.end_episode()["health/deadlocks"] == 0


def test_a_healthy_hand_over_is_not_a_deadlock():
    net = two_skill_network()
    net.reset(np.array([LEVEL]))
    run(net, 2000, np.array([LEVEL]))
    for theta in np.where(np.arange(1200) % 300 < 150, LEVEL, SLOPE):
        net.step(np.array([theta]))
    assert net.deadlocks == 0


@pytest.mark.parametrize("skills", [3, 16])  # 12 neurons: dense; 64: sparse
@pytest.mark.parametrize("inhibition", ["paper", "code"])
def test_each_row_of_the_transition_matrix_follows_its_own_tau(skills, inhibition):
    """A = F + diag(τ_rows) T (Eqs. ip2, zpg, tb): with one τ per subnetwork,
    each neuron's rows equal those of the whole matrix at that neuron's τ."""
    from gollum.network.layers import NeuronConstants, transition_matrix
    from gollum.network.structure import Structure, ring

    rng = np.random.default_rng(skills)
    n = 4 * skills
    kappa = ring(skills) | (rng.random((n, n)) < 0.1)
    np.fill_diagonal(kappa, False)
    s, k = Structure(kappa), NeuronConstants()
    taus = rng.uniform(0.05, 0.6, skills)
    dense = lambda a: a.toarray() if hasattr(a, "toarray") else a  # noqa: E731
    mixed = dense(transition_matrix(s, np.repeat(taus, 4), k, inhibition))
    for skill, tau in enumerate(taus):
        whole = dense(transition_matrix(s, tau, k, inhibition))
        mine = [layer * n + 4 * skill + j for layer in range(3) for j in range(4)]
        np.testing.assert_array_equal(mixed[mine], whole[mine])
    assert np.all(np.diag(mixed)[n:] == 1 - np.tile(np.repeat(taus, 4), 2))  # B and I rows
