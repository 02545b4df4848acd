"""The online loop: records, checkpoints, exact resume, learning on MORF."""

import csv
import json
from dataclasses import replace

import numpy as np
import pytest

from gollum.envs.conditions import Condition, Schedule
from gollum.learning.checkpoints import checkpoint
from gollum.learning.config import LearnerConfig
from gollum.learning.loop import (
    RunConfig,
    advance,
    learn,
    reopen,
    resume,
    run_episode,
    start,
)
from gollum.runs import RunError, append_record, read_checkpoint, write_checkpoint

SHORT = RunConfig(Schedule(((0, Condition()), (5, Condition(slope_deg=10))), 10), seed=3)


def rows(path):
    with open(path / "records.csv") as f:
        return [
            {k: v for k, v in r.items() if not k.startswith("time/")} for r in csv.DictReader(f)
        ]


def test_records_hold_what_the_paper_logs(tmp_path):
    learn(SHORT, tmp_path, progress=False)
    records = rows(tmp_path)
    assert len(records) == 10
    r = records[-1]
    for key in (
        "episode",
        "condition",
        "learn/reward",
        "learn/value",
        "learn/value_min",
        "learn/value_bound",
        "growth/active",
        "growth/n_subnetworks",
        "growth/event",
        "contrib/primary",
        "contrib/supplementary",
        "sigma/primary",
        "obs/pitch/actual",
        "obs/pitch/predicted",
        "obs/pitch/upper",
        "obs/pitch/lower",
        "health/stalled_steps",
        "health/never_active",
    ):
        assert key in r
    assert records[7]["condition"] == "flat 10°"
    assert abs(sum(json.loads(r["contrib/primary"])) - 1) < 1e-3
    assert (tmp_path / "network.npz").exists() and (tmp_path / "config.json").exists()


def test_resume_gives_identical_records(tmp_path):
    learn(SHORT, tmp_path / "whole", progress=False)
    run = start(SHORT, tmp_path / "split")
    advance(run, until=4, progress=False)
    # a crash after the record of episode 5 was written, before its checkpoint:
    append_record(run.directory, run_episode(run))
    run.close()
    resume(tmp_path / "split", progress=False)
    assert rows(tmp_path / "whole") == rows(tmp_path / "split")
    evaluation = "evaluation.json"
    assert (tmp_path / "whole" / evaluation).read_text() == (
        tmp_path / "split" / evaluation
    ).read_text()


def test_a_gait_encoded_run_walks_its_tripods_and_resumes_identically(tmp_path):
    """encoding="gait" on MORF reads the env's tripods; a resumed run repeats
    the whole one bit for bit."""
    config = replace(SHORT, learner=LearnerConfig(encoding="gait"))
    learn(config, tmp_path / "whole", progress=False)
    run = start(config, tmp_path / "split")
    advance(run, until=4, progress=False)
    rings = run.learner.theta_M.reshape(-1, 4, 18)  # each ring's 4 neurons × 18 joints
    np.testing.assert_array_equal(rings[..., 0], rings[..., 12])  # LF_TC = RM_TC (a tripod)
    late = np.roll(rings[..., 0], 2, axis=1)  # LM_TC: half a cycle later
    np.testing.assert_array_equal(rings[..., 3], late)
    run.close()
    resume(tmp_path / "split", progress=False)
    assert rows(tmp_path / "whole") == rows(tmp_path / "split")


def test_checkpoint_is_atomic_and_errors_are_clear(tmp_path):
    run = start(SHORT, tmp_path)
    advance(run, until=2, progress=False)
    checkpoint(run)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        ".lock",
        "checkpoint.npz",
        "config.json",
        "records.csv",
    ]
    with pytest.raises(RunError, match="in use by process"):
        start(SHORT, tmp_path)
    run.close()
    with pytest.raises(FileExistsError):
        start(SHORT, tmp_path)
    with pytest.raises(RunError, match="no such run directory"):
        reopen(tmp_path / "nothing")
    (tmp_path / "checkpoint.npz").write_bytes(b"garbage")
    with pytest.raises(RunError, match="unreadable checkpoint"):
        reopen(tmp_path)


def test_same_seed_same_run(tmp_path):
    learn(SHORT, tmp_path / "a", progress=False)
    learn(SHORT, tmp_path / "b", progress=False)
    assert rows(tmp_path / "a") == rows(tmp_path / "b")


@pytest.mark.slow
def test_learns_to_walk_on_flat_ground(tmp_path):
    """Learning smoke test at CI size: 60 episodes (3 min of robot time)."""
    config = RunConfig(Schedule.constant(Condition(), 60), seed=3)
    learn(config, tmp_path, progress=False)
    speed = np.array([float(r["learn/speed_cm_s"]) for r in rows(tmp_path)])
    assert speed[-10:].mean() > 2.0, f"last 10 episodes {speed[-10:].mean():.2f} cm/s"
    assert speed[-10:].mean() > speed[:10].mean() + 1.5


def test_a_checkpoint_from_before_the_selection_records_still_resumes(tmp_path):
    """Replay episodes without ``selected`` (older checkpoints) take the
    subnetwork whose bases led each step."""
    run = start(SHORT, tmp_path)
    advance(run, until=4, progress=False)
    run.close()
    a = dict(np.load(tmp_path / "checkpoint.npz"))
    old = {k: v for k, v in a.items() if not k.endswith("/selected")}
    assert len(old) < len(a)
    np.savez(tmp_path / "checkpoint.npz", **old)
    assert len(resume(tmp_path, progress=False).learner.replay) > 0


def test_learn_on_a_directory_holding_another_run_refuses_naming_what_differs(tmp_path, capsys):
    from gollum.cli import main

    run = tmp_path / "run"
    assert main(["learn", "--episodes", "3", "--seed", "1", "--out", str(run)]) == 0
    before = (run / "records.csv").read_text()
    code = main(["learn", "--episodes", "5", "--seed", "9", "--set", "tau=0.3", "--out", str(run)])
    err = capsys.readouterr().err
    assert code == 2 and "gollum resume" in err
    assert "seed" in err and "network.tau" in err and "schedule.episodes" in err
    assert (run / "records.csv").read_text() == before, "nothing of the old run changed"


@pytest.mark.parametrize("stage", ["started", "finished"])
def test_a_sweep_given_other_settings_refuses_the_run_it_would_reuse(tmp_path, stage):
    """finish() on a directory holding a run of other settings (a sweep after
    a default changed) refuses instead of reusing or resuming it."""
    from gollum.learning.loop import finish

    old = RunConfig(Schedule.constant(Condition(), 4), seed=3)
    run = start(old, tmp_path / "run")
    advance(run, until=2 if stage == "started" else None, progress=False)
    run.close()
    finish(old, tmp_path / "run", progress=False)  # the same settings: goes on (or nothing)
    new = replace(old, learner=LearnerConfig.from_dict({"primary.lr": 0.25}))
    with pytest.raises(RunError, match="learner.primary.lr"):
        finish(new, tmp_path / "run", progress=False)


def test_an_edited_config_is_refused_on_resume_naming_the_fields(tmp_path):
    run = start(RunConfig(Schedule.constant(Condition(), 6), seed=3), tmp_path / "run")
    advance(run, until=3, progress=False)
    run.close()
    path = tmp_path / "run" / "config.json"
    config = json.loads(path.read_text())
    config["seed"], config["learner"]["primary"]["lr"] = 99, 0.3
    path.write_text(json.dumps(config))
    with pytest.raises(RunError, match=r"learner\.primary\.lr, seed"):
        reopen(tmp_path / "run")


@pytest.mark.parametrize("episode", [-3, 99])
def test_a_checkpoint_whose_episode_is_out_of_range_is_refused(tmp_path, episode):
    run = start(RunConfig(Schedule.constant(Condition(), 6)), tmp_path / "run")
    advance(run, until=3, progress=False)
    run.close()
    path = tmp_path / "run" / "checkpoint.npz"
    with np.load(path) as f:
        arrays = dict(f)
    arrays["learner/episode"] = np.array(episode)
    np.savez(path, **arrays)
    with pytest.raises(RunError, match="episode count"):
        reopen(tmp_path / "run")


def test_a_robot_in_real_time_holds_while_the_episode_is_learned(tmp_path):
    """After an episode's steps the loop sends the robot a hold, and only
    then updates, records and checkpoints; the next episode starts from the
    hold's answer: no command waits for learning."""
    import gymnasium as gym

    from gollum.envs.morf.env import MorfEnv
    from gollum.runs import Records

    log: list[str] = []
    run = tmp_path / "run"

    class Holding(MorfEnv):
        def step(self, action):  # noqa: ANN001, ANN201
            log.append("step")
            out = super().step(action)
            self.last = out[0]
            return out

        def hold(self) -> None:
            log.append("hold")

        def settle(self) -> np.ndarray:
            log.append(f"settle with {len(Records.load(run).column('episode'))} records")
            return self.last

    gym.register("test/HoldingMORF-v0", entry_point=Holding)
    config = RunConfig(
        Schedule.constant(Condition(), 3), seed=0, env_id="test/HoldingMORF-v0", evaluation_steps=0
    )
    learn(config, run, progress=False)
    steps = ["step"] * config.learner.steps_per_episode
    assert log == [
        *steps,
        "hold",
        "settle with 1 records",
        *steps,
        "hold",
        "settle with 2 records",
        *steps,
        "hold",
    ]


def _as_an_older_version_wrote_it(directory, **learner) -> None:
    """Give the run's config.json and its checkpoint's config the learner
    fields ``learner`` (as a version that still had them recorded them)."""
    config = json.loads((directory / "config.json").read_text())
    config["learner"].update(learner)
    (directory / "config.json").write_text(json.dumps(config))
    arrays = read_checkpoint(directory)
    recorded = json.loads(str(arrays["config"]))
    recorded["learner"].update(learner)
    arrays["config"] = np.array(json.dumps(recorded))
    write_checkpoint(directory, arrays)


def test_a_run_of_a_version_with_a_retired_field_resumes_and_the_field_is_not_read(tmp_path):
    """``reset_each_episode`` (retired: the network was never reset between
    episodes) in an older run's files: at its only value the run resumes to
    the records of an uninterrupted run; at another, one clear error."""
    learn(SHORT, tmp_path / "whole", progress=False)
    run = start(SHORT, tmp_path / "old")
    advance(run, until=4, progress=False)
    run.close()
    _as_an_older_version_wrote_it(tmp_path / "old", reset_each_episode=False)
    resume(tmp_path / "old", progress=False)
    assert rows(tmp_path / "whole") == rows(tmp_path / "old")

    run = start(SHORT, tmp_path / "reset")
    advance(run, until=4, progress=False)
    run.close()
    _as_an_older_version_wrote_it(tmp_path / "reset", reset_each_episode=True)
    with pytest.raises(RunError, match="reset_each_episode=True is no longer supported"):
        resume(tmp_path / "reset", progress=False)
