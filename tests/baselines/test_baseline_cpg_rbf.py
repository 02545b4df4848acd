"""CPG-RBF + PI^BB baseline."""

import numpy as np
import pytest

from gollum.baselines.cpg_rbf_pibb import PIBB, CpgRbf, for_body, train
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import MorfEnv


def test_cpg_cycle_is_one_episode_and_kernels_tile_it():
    c = for_body(MorfEnv(), period=30)
    lead = []
    for _ in range(90):
        c.step()
        lead.append(int(np.argmax(c.activity[:20])))
    changes = np.flatnonzero(np.diff(lead)) + 1
    assert set(lead) == set(range(20)), "every kernel leads once per cycle"
    onsets = [t for t in changes if lead[t] == 0]
    assert np.all(np.diff(onsets) == 30)
    k = c.kernels(c.o)
    assert 5.5 < k.sum() < 7.0  # broad, overlapping kernels (facts: 6.15–6.30)


def test_tripod_delay_and_standing_posture():
    c = for_body(MorfEnv(), 30, np.zeros((3, 20)))  # the indirect tripod encoding
    np.testing.assert_allclose(c.step(), K.standing_pose())
    c.weights = np.zeros((3, 20))
    c.weights[0, 0] = 0.3  # TC bump on kernel 0
    qs = np.array([c.step() for _ in range(30)])
    lf, lm = K.LEGS.index("LF"), K.LEGS.index("LM")
    peak_lf, peak_lm = np.argmax(qs[:, 3 * lf]), np.argmax(qs[:, 3 * lm])
    assert abs(abs(peak_lf - peak_lm) - 15) <= 1, "the other tripod lags half a cycle"
    lo, hi = K.joint_limits()
    c.weights[:] = 50.0
    q = c.step()
    assert np.all(q >= lo) and np.all(q <= hi)


def test_pibb_update_matches_hand_computation():
    pibb = PIBB(np.zeros(2), rollouts=3, h=10.0)
    noises = [np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([-1.0, -1.0])]
    p = pibb.tell(noises, np.array([2.0, 1.0, 0.0]))
    s = np.exp(10 * np.array([1.0, 0.5, 0.0]))
    expected_p = s / s.sum()
    np.testing.assert_allclose(p, expected_p)
    np.testing.assert_allclose(
        pibb.theta,
        expected_p[0] * noises[0] + expected_p[1] * noises[1] + expected_p[2] * noises[2],
    )
    p = pibb.tell(noises, np.array([1.0, 1.0, 1.0]))  # equal fitness: plain average
    np.testing.assert_allclose(p, [1 / 3] * 3)


def test_pibb_noise_schedule():
    pibb = PIBB(np.zeros(1), sigma0=0.02)
    sigmas = []
    for _ in range(4):
        sigmas.append(pibb.sigma())
        pibb.tell([np.zeros(1)] * 8, np.arange(8.0))
    assert sigmas[0] == 0.0
    assert sigmas[1] == pytest.approx(2 * 0.02 * 0.995)
    assert sigmas[3] == pytest.approx(0.02 * 0.995**3)


def test_pibb_climbs_a_synthetic_quadratic():
    rng = np.random.default_rng(0)
    pibb = PIBB(np.zeros(3), sigma0=0.1)
    target = np.array([0.5, -0.2, 0.3])
    for _ in range(60):
        noises = pibb.ask(rng)
        fitness = np.array([-np.sum((pibb.theta + e - target) ** 2) for e in noises])
        pibb.tell(noises, fitness)
    assert np.linalg.norm(pibb.theta - target) < 0.1


def test_trains_at_a_tiny_budget():
    out = train(MorfEnv(), episodes=12, seed=0)
    assert len(out["speeds"]) == 12 and out["pibb"].iteration == 1


def test_the_encoding_follows_the_body_a_trot_on_the_amputated_hexapod():
    from gollum.envs.morf.amputated import AmputatedMorfEnv

    rng = np.random.default_rng(0)
    cpg = for_body(AmputatedMorfEnv(), 30, rng.normal(0, 0.02, (3, 20)))  # unclipped
    q = np.array([cpg.step() for _ in range(30)])
    assert q.shape == (30, 12)  # LF, LH, RF, RH × TC, CF, FT
    lf, lh, rf, rh = (q[:, 3 * i] for i in range(4))
    np.testing.assert_allclose(lf - lf.mean(), rh - rh.mean(), atol=1e-9)  # a diagonal pair
    assert not np.allclose(lf - lf.mean(), lh - lh.mean(), atol=1e-3)  # the other pair is late
    np.testing.assert_allclose(lh - lh.mean(), rf - rf.mean(), atol=1e-9)


def test_leg_groups_must_cover_the_bodys_legs():
    with pytest.raises(ValueError, match="leave out the legs"):
        CpgRbf(K.output_spec(), gait=(("LF",), ("RF",)))


def test_a_body_without_leg_groups_gets_the_direct_encoding():
    import gymnasium as gym

    from gollum.baselines.cpg_rbf_pibb import train

    env = gym.make("gollum/HalfCheetah-v0").unwrapped
    out = train(env, 9, seed=0)
    controller = out["controller"]
    assert controller.weights.shape == (6, 20)  # one row per joint
    assert controller.step().shape == (6,) and len(out["speeds"]) == 9
