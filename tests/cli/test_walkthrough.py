"""What a newcomer trips on (issue 37): every budget finishes, a failed
command leaves nothing behind, options say what they are, results read
without parsing, a learned controller acts like an SB3 model."""

import builtins
import json
import re

import numpy as np
import pytest

from gollum.cli import main
from gollum.envs.conditions import Condition, Schedule
from gollum.learning import RunConfig, learn


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("walk") / "run"
    learn(RunConfig(Schedule.constant(Condition(), 4), seed=0), d, progress=False)
    return d


def test_a_comparison_of_any_budget_finishes_into_a_folder(tmp_path, capsys):
    out = tmp_path / "cmp"
    argv = ["compare", "--methods", "cpg-rbf", "--seeds", "1", "--episodes", "3"]
    assert main([*argv, "--out", str(out)]) == 0
    assert json.loads((out / "compare.json").read_text())["episodes"] == 3
    assert main([*argv, "--out", str(tmp_path / "cmp.csv")]) == 2
    assert "--out must be a .json file or a folder" in capsys.readouterr().err


def test_ppo_finishes_a_budget_its_rollout_does_not_divide():
    from gollum.baselines.deep import ppo

    speeds, powers = ppo(12, 0, steps=5, batch_size=10)  # rollouts of 10 episodes
    assert len(speeds) == len(powers) == 12


def test_a_refused_run_leaves_no_directory(tmp_path, capsys):
    out = tmp_path / "ant"
    assert main(["learn", "--env", "gollum/Ant-v0", "--slope", "10", "--out", str(out)]) == 2
    assert "has no conditions" in capsys.readouterr().err and not out.exists()


def test_config_refuses_the_options_it_would_ignore(run, tmp_path, capsys):
    argv = ["learn", "--config", str(run / "config.json"), "--out", str(tmp_path / "x")]
    assert main([*argv, "--episodes", "5", "--seed", "3"]) == 2
    assert "so --episodes, --seed cannot be given with it" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_learn_names_its_run_in_ascii_with_the_robot_and_prints_the_final_speed(tmp_path, capsys):
    argv = ["learn", "--slope", "10", "--episodes", "2", "--runs", str(tmp_path)]
    assert main(argv) == 0
    (made,) = tmp_path.iterdir()
    assert re.fullmatch(r"learn__MORF-v0__flat_10deg__0__\d{8}-\d{6}", made.name), made.name
    assert re.search(r"final speed -?\d+\.\d\d cm/s", capsys.readouterr().out)


def test_report_on_a_folder_of_runs_skips_the_unfinished_and_unlike(run, tmp_path, capsys):
    import shutil

    for name in ("a", "b", "c"):
        shutil.copytree(run, tmp_path / name)
    (tmp_path / "b" / "network.npz").unlink()
    learn(RunConfig(Schedule.constant(Condition(), 5), seed=1), tmp_path / "d", progress=False)
    assert main(["report", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert f"skipped: {tmp_path / 'b'} (not finished" in out
    assert "no aggregate: the runs are not seeds of one experiment (schedule.episodes" in out
    (tmp_path / "d" / "network.npz").unlink()
    assert main(["report", str(tmp_path)]) == 0
    assert (tmp_path / "aggregate.json").exists(), "a and c: seeds of one experiment"


def test_summary_is_a_table_with_the_mean_and_ci_of_several_runs(run, capsys):
    assert main(["summary", str(run), str(run)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:4] == ["run", "robot", "episodes", "cm/s"]
    assert lines[1].split()[1] == "gollum/MORF-v0"
    assert lines[-1].startswith("mean [95% CI]")


def test_records_load_into_pandas_without_json_cells(run):
    from gollum.runs import Records

    frame = Records.load(run).frame()
    assert len(frame) == 4 and "contrib/primary/0" in frame.columns
    assert not any(frame[c].map(lambda v: isinstance(v, str) and v[:1] == "[").any()
                   for c in frame.columns)  # fmt: skip


def test_a_learned_policy_acts_frozen_like_an_sb3_model(run):
    from gollum.envs import make_env
    from gollum.network import Policy, load

    policy, again = Policy.load(run), Policy.load(run / "network.npz")
    env = make_env("gollum/MORF-v0")
    obs, _ = env.reset(seed=0)
    actions = []
    for i in range(10):
        action, state = policy.predict(obs, episode_start=i == 0)
        assert state is None and np.array_equal(action, again.act(obs))
        actions.append(action)
        obs = env.step(action)[0]
    assert np.array_equal(load(run / "network.npz").params.W_M, policy.network.params.W_M)
    assert np.ptp(np.array(actions), axis=0).max() > 0, "it walks"


def test_options_say_their_default_and_what_an_episode_is(capsys):
    with pytest.raises(SystemExit):
        main(["learn", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "gollum/Ant-v0" in text and "MODULE:ID" in text
    assert "30 control steps (1.5 s at 20 Hz)" in text and "(default: 200)" in text
    assert "(default: 0)" in text  # --seed


def test_a_missing_extra_is_named(monkeypatch, tmp_path, capsys):
    real = builtins.__import__

    def without_torch(name, *args, **kwargs):
        if name.split(".")[0] in ("torch", "stable_baselines3"):
            raise ModuleNotFoundError(f"No module named '{name}'", name=name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", without_torch)
    argv = ["compare", "--methods", "ppo", "--seeds", "1", "--episodes", "2", "--workers", "1"]
    assert main([*argv, "--out", str(tmp_path / "c.json")]) == 2
    assert "the baselines extra: pip install 'gollum-locomotion[baselines]'" in (
        capsys.readouterr().err
    )


def test_progress_in_a_log_is_plain_lines(capsys):
    from gollum.progress import bar

    b = bar(20, unit="ep")  # pytest's stderr is not a terminal
    for i in range(20):
        b.set_postfix(speed=f"{i}cm/s")
        b.update(1)
    b.close()
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 10 and lines[-1].startswith("20/20 ep (100 %)")
    assert "s left" in lines[0] and lines[-1].endswith("speed=19cm/s")


def test_tensorboard_logs_every_method_of_a_comparison_with_sb3s_own(tmp_path):
    from tensorboard.backend.event_processing.event_multiplexer import EventMultiplexer

    board = tmp_path / "tb"
    argv = ["compare", "--methods", "cpg-rbf,ppo", "--seeds", "1", "--episodes", "10"]
    assert main([*argv, "--workers", "1", "--out", str(tmp_path), "--tensorboard", str(board)]) == 0
    runs = EventMultiplexer().AddRunsFromDirectory(str(board))
    runs.Reload()
    tags = {name: set(t["scalars"]) for name, t in runs.Runs().items()}
    assert "learn/speed_cm_s" in tags["cpg-rbf_seed0"] and "learn/speed_cm_s" in tags["ppo_seed0"]
    assert "time/fps" in tags["ppo_seed0"], tags  # SB3's own logger (train/* from its 2nd rollout)
