"""Skills that conflict by construction: commanded directions and lost legs,
and the frozen evaluation that measures forgetting (it changes nothing in the run)."""

import csv

import gymnasium as gym
import numpy as np
import pytest

from gollum.envs import make_env
from gollum.envs.conditions import COMMANDS, Condition, Schedule
from gollum.envs.morf.env import MorfEnv
from gollum.envs.morf.gaits import Tripod
from gollum.learning import Evaluations, RunConfig, learn

DT = 0.05


GAIT = Tripod()


def walk(env, steps=60, gait=GAIT):
    """Tripod steps from a fresh reset; the infos."""
    env.reset(seed=0)
    return [env.step(gait(i * DT))[4] for i in range(steps)]


def test_commands_change_the_direction_the_reward_pays_for():
    env = make_env("gollum/MORF-v0", Condition(), commands=True)
    by_command = {}
    for c in COMMANDS:
        env.set_condition(Condition(command=c))
        infos = walk(env)
        for i in infos:
            turn = {"left": 1, "right": -1}.get(c, 0) * i["yaw_rate"] * 0.24
            straight = {"forward": 1, "backward": -1}.get(c, 0) * i["forward"]
            assert i["velocity"] == pytest.approx(straight + turn)
            assert i["velocity"] == i["reward_terms"]["progress"]
        by_command[c] = np.mean([i["velocity"] for i in infos])
    # the tripod walks forward: paid walking forward, penalised walking backward
    assert by_command["forward"] > 0.02 > -0.02 > by_command["backward"]
    env.close()


def test_the_robot_senses_its_command_as_one_hot_inputs():
    env = make_env("gollum/MORF-v0", Condition(command="left"), commands=True)
    obs, _ = env.reset(seed=0)
    names = env.observation_structure
    assert [obs[names[f"command_{c}"]] for c in COMMANDS] == [0, 0, 1, 0]
    env.set_condition(Condition(command="backward"))
    obs = env.step(Tripod()(0))[0]
    assert [obs[names[f"command_{c}"]] for c in COMMANDS] == [0, 1, 0, 0]
    assert len(obs) == 25 and env.observation_space.contains(obs)
    plain = gym.make("gollum/MORF-v0").unwrapped
    assert plain.observation_space.shape == (21,)  # no command inputs unless asked


def _touching(env, legs):
    m, d = env.model, env.data
    bodies = {m.body(f"{leg}_{p}").id for leg in legs for p in ("femur", "tibia")}
    return sum(
        m.geom_bodyid[d.contact[i].geom1] in bodies or m.geom_bodyid[d.contact[i].geom2] in bodies
        for i in range(d.ncon)
    )


def test_lost_legs_never_touch_the_ground_and_their_mass_is_gone():
    env = make_env("gollum/MORF-v0", Condition())
    whole = float(env.model.body_mass.sum())
    env.reset(seed=0)
    contacts = 0
    for i in range(60):
        env.step(Tripod()(i * DT))
        contacts += _touching(env, ("LM", "RM"))
    assert contacts > 0  # intact middle legs do walk on the ground
    env.set_condition(Condition(legs_lost=("LM", "RM")))
    lost = float(env.model.body_mass.sum())
    assert whole - lost == pytest.approx(2 * (0.018 + 0.1317), rel=1e-3)
    names = env.observation_structure
    for i in range(200):
        obs = env.step(Tripod()(i * DT))[0]
        assert _touching(env, ("LM", "RM")) == 0
    assert obs[names["LM_CF_dysfunction"]] == 1 and obs[names["LF_CF_dysfunction"]] == 0
    # the motors of a lost leg still follow their targets
    assert env.data.qpos[env.model.joint("LM_TC").qposadr[0]] != pytest.approx(0.0, abs=1e-3)
    env.set_condition(Condition())
    assert float(env.model.body_mass.sum()) == whole


def test_a_lost_leg_checkpoint_continues_bit_for_bit():
    env = make_env("gollum/MORF-v0", Condition(legs_lost=("LM", "RM"), command="right"), True)
    walk(env, 20)
    state = env.get_state()
    ahead = [env.step(Tripod()(i * DT))[0] for i in range(20)]
    other = make_env("gollum/MORF-v0", Condition(), True)
    other.reset(seed=1)
    other.set_state_from(state)
    assert other.condition == env.condition
    again = [other.step(Tripod()(i * DT))[0] for i in range(20)]
    np.testing.assert_array_equal(np.array(ahead), np.array(again))


def test_bad_commands_and_legs_are_clear_errors():
    with pytest.raises(ValueError, match="command"):
        Condition(command="up")
    with pytest.raises(ValueError, match="unknown leg"):
        MorfEnv(legs_lost=("LX",))
    assert Condition(legs_lost=("RM", "LM")).legs_lost == ("LM", "RM")
    assert Condition(legs_lost=("LM",), command="left").label == "flat LM lost left"


TWO = Schedule(((0, Condition()), (4, Condition(command="backward")), (8, Condition())), 10)


def _rows(directory):
    with open(directory / "records.csv") as f:
        return [
            {k: v for k, v in r.items() if not k.startswith("time/")} for r in csv.DictReader(f)
        ]


def test_frozen_evaluation_changes_nothing_in_the_run(tmp_path):
    learn(RunConfig(TWO, seed=2, evaluation_steps=40), tmp_path / "evaluated", progress=False)
    learn(RunConfig(TWO, seed=2, evaluation_steps=0), tmp_path / "plain", progress=False)
    assert _rows(tmp_path / "evaluated") == _rows(tmp_path / "plain")
    assert not (tmp_path / "plain" / "evaluation.json").exists()
    e = Evaluations.load(tmp_path / "evaluated")
    assert e.episodes == [4, 8, 10]
    assert [c.command for c in e.conditions] == ["forward", "backward"]
    assert e.matrix("speed_cm_s").shape == (3, 2)
    assert e.owners[0] == [0, None]  # backward not met at the first segment's end
    for row in e.results:
        for cell in row:
            assert sum(cell.selected) == pytest.approx(1.0)


def test_the_amputated_hexapod_drives_twelve_joints_and_never_regrows_its_legs():
    from gollum.envs.morf.amputated import KEPT

    env = gym.make("gollum/MORF-amputated-v0").unwrapped
    env.reset(seed=0)
    assert env.action_space.shape == (12,) and env.output_spec.names == KEPT
    env.set_condition(Condition(slope_deg=10))  # a condition that does not say "lost"
    assert env.condition.legs_lost == ("LM", "RM")
    rng = np.random.default_rng(0)
    for _ in range(100):
        env.step(env.action_space.sample() if rng.random() < 0.5 else env.output_spec.offsets)
        assert _touching(env, ("LM", "RM")) == 0
    # the middle legs' motors (LM_CF, RM_CF) are held at the standing posture
    assert np.allclose(env.data.ctrl[[4, 13]], env.output_spec.offsets[1])
    with pytest.raises(ValueError, match="12"):
        env.step(np.zeros(18))


def test_gollum_learns_on_the_amputated_hexapod_from_the_command_line(tmp_path):
    from gollum.cli import main
    from gollum.network import load

    run = tmp_path / "amputated"
    argv = ["learn", "--env", "gollum/MORF-amputated-v0", "--episodes", "4", "--out", str(run)]
    assert main(argv) == 0
    net = load(run / "network.npz")
    assert net.output.n_joints == 12 and (run / "evaluation.json").exists()


def test_the_ant_learns_through_the_adapter_and_resumes_exactly(tmp_path):
    from gollum.learning import resume, start
    from gollum.learning.loop import advance

    config = RunConfig(Schedule.constant(Condition(), 6), seed=1, env_id="gollum/Ant-v0")
    learn(config, tmp_path / "whole", progress=False)
    run = start(config, tmp_path / "split")
    advance(run, until=3, progress=False)
    run.close()
    resume(tmp_path / "split", progress=False)
    assert _rows(tmp_path / "whole") == _rows(tmp_path / "split")
    env = make_env("gollum/Ant-v0", Condition())
    assert env.output_spec.names[:2] == ("hip_4", "ankle_4") and env.action_space.shape == (8,)
    with pytest.raises(ValueError, match="no conditions"):
        make_env("gollum/Ant-v0", Condition(slope_deg=10))
