"""DNN + PPO and DNN + DroQ: wrappers, DroQ's departures from SAC, tiny runs."""

import tempfile

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="install the 'baselines' extra")  # noqa: F841

from torch import nn  # noqa: E402

from gollum.baselines.deep import droq, ppo  # noqa: E402
from gollum.baselines.droq import DroQ, DroQPolicy  # noqa: E402
from gollum.baselines.wrappers import baseline_env  # noqa: E402
from gollum.envs.morf import constants as K  # noqa: E402


def test_wrappers_keep_the_continual_protocol():
    env = baseline_env(steps=5)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (57,) and env.action_space.shape == (18,)
    for t in range(5):
        obs, _, _, truncated, info = env.step(np.zeros(18))
        assert truncated == (t == 4)
    pose = info["ground_pose"].copy()
    again, _ = env.reset()
    np.testing.assert_array_equal(again, obs)  # no simulation reset between episodes
    np.testing.assert_array_equal(env.unwrapped._ground_pose()[:2], pose[:2])
    q = env.unwrapped.data.ctrl[: len(K.JOINTS)]  # the servos come first in the model
    env.step(np.zeros(18))
    np.testing.assert_allclose(q, K.standing_pose())


def quiet(model):
    """SB3's learn without a logger of one's own makes an empty SB3-<date>
    folder in the temp directory on every call."""
    from stable_baselines3.common.logger import Logger

    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def make(gradient_steps=4):
    return quiet(
        DroQ(
            DroQPolicy,
            baseline_env(),
            learning_starts=10,
            gradient_steps=gradient_steps,
            policy_delay=gradient_steps,
            seed=0,
            device="cpu",
            policy_kwargs={"net_arch": [32, 32], "dropout_rate": 0.01},
        )
    )


def test_droq_critic_layers_and_target_dropout():
    model = make()
    kinds = [type(m) for m in model.critic.qf0]
    assert kinds == [
        nn.Linear,
        nn.Dropout,
        nn.LayerNorm,
        nn.ReLU,
        nn.Linear,
        nn.Dropout,
        nn.LayerNorm,
        nn.ReLU,
        nn.Linear,
    ]
    assert model.critic.qf0[1].p == 0.01
    model.learn(20)
    assert model.critic_target.training, "dropout stays on in the target critic"


def test_droq_updates_per_env_step():
    model = make(gradient_steps=5)
    model.learn(20)  # 10 random warm-up steps, then 10 trained steps
    assert model.critic_updates == 10 * 5
    assert model.actor_updates == 10, "one actor/temperature update per env step"


def test_droq_actor_loss_uses_the_mean_of_the_critics():
    model = make()
    model.learn(12)
    obs = torch.as_tensor(np.random.default_rng(0).normal(size=(8, 57)), dtype=torch.float32)
    torch.manual_seed(0)
    model.critic.eval()
    actions, log_prob = model.actor.action_log_prob(obs)
    q = torch.cat(model.critic(obs, actions), dim=1)
    assert not torch.allclose(q.mean(dim=1), q.min(dim=1)[0])  # the two differ here
    calls = []
    original = model.critic.forward

    def spy(o, a):
        out = original(o, a)
        calls.append(out)
        return out

    model.critic.forward = spy
    model._update_actor(obs)
    assert len(calls) == 1 and len(calls[0]) == 2


def _replay_actions(model, normalize, steps):
    """Joint targets of SB3's own deterministic predict over a rollout."""
    from gollum.baselines.wrappers import ProprioceptiveObservation
    from gollum.envs.morf.env import MorfEnv, stance_targets

    env = ProprioceptiveObservation(MorfEnv())
    obs, _ = env.reset(seed=0)
    out = []
    for _ in range(steps):
        a, _ = model.predict(normalize(obs).astype(np.float32), deterministic=True)
        out.append(stance_targets(a))
        obs = env.step(out[-1])[0]
    return np.array(out)


@pytest.mark.slow
def test_ppo_and_droq_run_at_a_tiny_budget_and_their_saved_policies_replay(tmp_path, monkeypatch):
    """The XAI rollout of a saved policy (read layer by layer, for the hidden
    activity) acts exactly as stable-baselines3's predict, within the limits;
    training leaves nothing in the temp directory."""
    from gollum.baselines import saved
    from gollum.experiments.methods import rollout

    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    speeds, powers = ppo(episodes=10, seed=0, save=tmp_path / "ppo")
    assert len(speeds) == len(powers) == 10 and min(powers) > 0  # W, every motor's
    assert [len(x) for x in droq(episodes=2, seed=0, save=tmp_path / "droq", utd=1)] == [2, 2]
    assert not list(scratch.glob("SB3-*"))  # no empty log folders of stable-baselines3
    lo, hi = K.joint_limits()
    for method, width in (("ppo", 64), ("droq", 256)):
        trace = rollout(method, tmp_path / method)(0)
        assert trace["hidden"].shape == (120, 2 * width)
        assert trace["explain"].shape == (120, width)
        assert np.all(trace["action"] >= lo - 1e-9) and np.all(trace["action"] <= hi + 1e-9)
        assert not list((tmp_path / method).glob("*.zip")) + list((tmp_path / method).glob("*.pkl"))
        policy, normalize = saved.load(tmp_path / method, method, baseline_env())
        model = type("M", (), {"predict": policy.predict})
        np.testing.assert_allclose(
            trace["action"][:20], _replay_actions(model, normalize, 20), atol=1e-5
        )


def test_unknown_baseline_settings_are_refused():
    with pytest.raises(ValueError, match="unknown settings"):
        ppo(episodes=1, learning_rat=1e-3)


def test_the_deep_baselines_size_themselves_from_any_robot():
    from gollum.baselines.deep import droq, ppo

    env = baseline_env(steps=5, env_id="gollum/HalfCheetah-v0")
    assert env.action_space.shape == (6,)
    assert env.observation_space.shape == (1 + 12,)  # pitch, 6 angles, 6 velocities
    obs, _ = env.reset(seed=0)
    assert obs.shape == (13,)
    assert len(ppo(4, 0, steps=5, env_id="gollum/Ant-v0", batch_size=10)[0]) == 4
    assert len(droq(4, 0, steps=5, env_id="gollum/HalfCheetah-v0", utd=1, batch_size=8)[1]) == 4


def test_a_received_pickled_controller_is_refused_and_never_run(tmp_path, capsys):
    from gollum.attacks import crafted_controller
    from gollum.baselines.saved import PickledControllerError
    from gollum.cli import main
    from gollum.experiments.methods import rollout

    marker = tmp_path / "pwned"
    folder = crafted_controller(tmp_path / "ppo", marker)
    with pytest.raises(PickledControllerError, match="convert-controller"):
        rollout("ppo", folder)
    assert main(["interpret", str(folder)]) == 2
    assert "can run code" in capsys.readouterr().err
    assert main(["convert-controller", str(folder)]) == 2  # no --trust: refused
    assert not marker.exists(), "a payload ran"


@pytest.mark.slow
def test_an_old_pickled_controller_converts_once_when_trusted(tmp_path):
    """A folder written as older gollums did (model.save, VecNormalize.save)
    converts with --trust and then rolls out as before."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from gollum.baselines import saved
    from gollum.cli import main

    vec = VecNormalize(DummyVecEnv([lambda: baseline_env()]))
    model = quiet(PPO("MlpPolicy", vec, n_steps=60, batch_size=30, seed=0, device="cpu"))
    model.learn(60)
    folder = tmp_path / "ppo"
    folder.mkdir()
    model.save(folder / "ppo.zip")
    vec.save(str(folder / "vecnormalize.pkl"))
    assert main(["convert-controller", str(folder), "--trust"]) == 0
    policy, normalize = saved.load(folder, "ppo", baseline_env())
    obs = np.random.default_rng(0).normal(size=vec.observation_space.shape).astype(np.float32)
    vec.training = False
    np.testing.assert_allclose(normalize(obs), vec.normalize_obs(obs), rtol=1e-6)
    ours, _ = policy.predict(normalize(obs), deterministic=True)
    theirs, _ = model.policy.predict(vec.normalize_obs(obs), deterministic=True)
    np.testing.assert_allclose(ours, theirs, atol=1e-6)
