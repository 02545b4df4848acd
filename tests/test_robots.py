"""docs/robots.md's "bring your own robot" runs as written, and a run on it resumes."""

import re
from pathlib import Path

import numpy as np
import pytest

from gollum.faults import records_without_times
from gollum.learning import resume, start
from gollum.learning.loop import advance
from gollum.runs import Records

LOCOMOTION = ("Ant-v5", "HalfCheetah-v5", "Hopper-v5", "Walker2d-v5", "Swimmer-v5", "Humanoid-v5")
"""Gymnasium's MuJoCo locomotion bodies."""

GUIDE = Path(__file__).parents[1] / "docs" / "robots.md"


def test_a_robot_of_thirty_lines_runs_and_resumes_exactly(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)
    env_code = blocks[0]
    assert len([line for line in env_code.splitlines() if line.strip()]) <= 30
    namespace: dict = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"{GUIDE.name} block {i + 1}", "exec"), namespace)
    assert namespace["run"].learner.net.output.n_joints == 2
    from gymnasium.utils.env_checker import check_env

    check_env(namespace["Swimmer"](), skip_render_check=True)
    split = start(namespace["config"], tmp_path / "split")
    advance(split, until=1, progress=False)
    split.close()
    resume(tmp_path / "split", progress=False)
    assert records_without_times(tmp_path / "runs/my-swimmer") == records_without_times(
        tmp_path / "split"
    )


def test_the_half_cheetah_learns_from_the_command_line_and_resumes_exactly(tmp_path):
    from gollum.cli import main
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning import RunConfig
    from gollum.network import load

    run = tmp_path / "cheetah"
    argv = ["learn", "--env", "gollum/HalfCheetah-v0", "--episodes", "4", "--out", str(run)]
    assert main(argv) == 0
    assert load(run / "network.npz").output.n_joints == 6
    config = RunConfig(Schedule.constant(Condition(), 4), seed=0, env_id="gollum/HalfCheetah-v0")
    split = start(config, tmp_path / "split")
    advance(split, until=2, progress=False)
    split.close()
    resume(tmp_path / "split", progress=False)
    assert records_without_times(run) == records_without_times(tmp_path / "split")


def test_video_sim_and_compare_take_any_robot(tmp_path, capsys):
    from gollum.cli import main

    run = tmp_path / "ant"
    assert main(["learn", "--env", "gollum/Ant-v0", "--episodes", "2", "--out", str(run)]) == 0
    assert main(["video", str(run), "--seconds", "0.5", "--activity"]) == 0
    assert (run / "video.mp4").stat().st_size > 0
    net = str(run / "network.npz")
    assert main(["sim", "--env", "gollum/Ant-v0", "--policy", net, "--seconds", "0.5"]) == 0
    assert main(["sim", "--env", "gollum/Ant-v0", "--seconds", "0.5"]) == 2
    assert "gollum/Ant-v0 has no scripted gait" in capsys.readouterr().err
    out = tmp_path / "compare.json"
    argv = ["compare", "--env", "gollum/HalfCheetah-v0", "--methods", "gollum,cpg-rbf"]
    assert main([*argv, "--seeds", "1", "--episodes", "3", "--out", str(out)]) == 0
    import json

    assert set(json.loads(out.read_text())["speed_cm_s"]) == {"gollum", "cpg-rbf"}


def test_every_robot_reports_its_reward_terms_with_its_own_mass():
    import gymnasium as gym

    from gollum.rewards import GRAVITY, reward

    robots = ("MORF", "MORF-amputated", "Ant", "HalfCheetah", "Pusher")
    for env_id in (f"gollum/{r}-v0" for r in robots):
        env = gym.make(env_id).unwrapped
        env.reset(seed=0)
        info = env.step(env.output_spec.offsets + 0.1)[4]
        terms = info["reward_terms"]
        power = float(np.sum(info["power"]))
        assert terms["inverse_cot"] == pytest.approx(env.mass * GRAVITY * terms["progress"] / power)
        assert reward("speed", info) == terms["progress"] == info["velocity"]
        if not env_id.startswith("gollum/MORF"):  # the body's mass, from its model
            assert 0 < env.mass <= float(env.model.body_mass.sum())
    intact = gym.make("gollum/MORF-v0").unwrapped.mass
    assert intact == 4.7  # the paper's
    assert gym.make("gollum/MORF-v0", legs_lost=("LM",)).unwrapped.mass < intact
    assert gym.make("gollum/MORF-amputated-v0").unwrapped.mass < intact


def test_explain_and_interpret_read_the_runs_robot(tmp_path, capsys):
    """A run of the Ant: its behaviour model names the Ant's inputs, and its
    XAI rollouts walk the Ant (a network of 2 inputs would not fit MORF)."""
    import json

    from gollum.cli import main

    run = tmp_path / "ant"
    assert main(["learn", "--env", "gollum/Ant-v0", "--episodes", "2", "--out", str(run)]) == 0
    assert main(["explain", str(run)]) == 0
    model = json.loads((run / "explain" / "behavior_model.json").read_text())
    assert set(model["skills"][0]["template"]) == {"pitch", "roll"}
    capsys.readouterr()
    assert main(["interpret", str(run)]) == 0
    assert "fidelity_r2" in capsys.readouterr().out


@pytest.mark.parametrize("env_id", LOCOMOTION)
def test_every_gymnasium_locomotion_body_learns_by_its_own_id_and_resumes_exactly(env_id, tmp_path):
    """``--env Walker2d-v5`` as typed: the generic adapter drives the body
    from its model (joints, ranges, posture, PD gains, heading, falls), a
    run learns a few episodes and a resumed run gives the same records."""
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning import RunConfig

    config = RunConfig(
        Schedule.constant(Condition(), 4), seed=1, env_id=env_id, evaluation_steps=20
    )
    whole = tmp_path / "whole"
    run = start(config, whole)
    advance(run, progress=False)
    run.close()
    part = start(config, tmp_path / "part")
    advance(part, until=2, progress=False)
    part.close()
    resume(tmp_path / "part", progress=False)
    assert records_without_times(whole) == records_without_times(tmp_path / "part")
    speeds = Records.load(whole).column("learn/speed_cm_s")
    assert len(speeds) == 4 and np.isfinite(speeds).all()


@pytest.mark.parametrize(
    "env_id, reason",
    [
        ("Reacher-v5", "fixed base"),
        ("InvertedPendulum-v5", "no actuator drives a hinge joint of a limb"),
        ("CartPole-v1", "not a MuJoCo body"),
    ],
)
def test_a_body_the_adapter_cannot_drive_is_refused_saying_why(env_id, reason, tmp_path, capsys):
    from gollum.cli import main

    out = tmp_path / "run"
    assert main(["learn", "--env", env_id, "--episodes", "2", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert reason in err and "\n" not in err, err
    assert not out.exists()
