"""Runs that cannot be corrupted: locks, kills, damaged files, non-finite numbers,
and one clear line (exit 2) for every bad input of the command line."""

import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gollum.cli import main
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.morf.env import MorfEnv
from gollum.faults import MUTATIONS, NAN_PROBES, cli, kill_and_resume, mutate, probe, writing
from gollum.learning.config import LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.learning.loop import RunConfig, learn, reopen
from gollum.network import GollumNetwork, OutputSpec
from gollum.runs import RunError, RunLock

SHORT = RunConfig(Schedule.constant(Condition(), 8), seed=5)
FUZZ = settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
damage = st.tuples(
    st.sampled_from(MUTATIONS),
    st.floats(0, 0.999),
    st.integers(1, 64),
    st.binary(min_size=1, max_size=32),
)


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("faults") / "run"
    learn(SHORT, d, progress=False)
    return d


# ------------------------------------------------------------------ writers
def test_a_second_writer_is_refused_naming_the_holder(tmp_path):
    with RunLock(tmp_path):
        with pytest.raises(RunError, match=f"in use by process {os.getpid()}"):
            RunLock(tmp_path).acquire()
    RunLock(tmp_path).acquire().release()  # free again


def test_a_second_command_line_writer_exits_2(tmp_path):
    run = tmp_path / "run"
    with writing(run) as pid:
        for argv in (["learn", "--episodes", "400", "--out", str(run)], ["resume", str(run)]):
            second = cli(*argv)
            assert second.returncode == 2
            assert f"in use by process {pid}" in second.stderr
            assert "Traceback" not in second.stderr


def test_pool_workers_end_when_their_parent_is_killed(tmp_path):
    pids = tmp_path / "pids"
    code = f"""
import os, time
from multiprocessing import Pool
from gollum.runs import die_with_parent
def work(_):
    open({str(pids)!r}, "a").write(f"{{os.getpid()}}\\n")
    time.sleep(60)
with Pool(2, initializer=die_with_parent) as pool:
    pool.map(work, range(2))
"""
    parent = subprocess.Popen([sys.executable, "-c", code])
    for _ in range(100):
        if pids.exists() and len(pids.read_text().split()) == 2:
            break
        time.sleep(0.1)
    workers = [int(p) for p in pids.read_text().split()]
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    for _ in range(50):
        if not any(_running(pid) for pid in workers):
            break
        time.sleep(0.1)
    assert not any(_running(pid) for pid in workers)


def _running(pid):
    """Alive and not a zombie waiting to be reaped."""
    try:
        with open(f"/proc/{pid}/status") as f:
            state = next(line for line in f if line.startswith("State:"))
    except FileNotFoundError:
        return False
    return "Z" not in state.split()[1]


# -------------------------------------------------------------------- kills
def test_ten_random_kills_resume_to_the_uninterrupted_records(tmp_path, finished_run):
    # long enough that no kill lands after the end (ten kills at most five
    # episodes apart), with a change the resumed runs meet
    config = RunConfig(Schedule(((0, Condition()), (30, Condition(slope_deg=10))), 80), seed=5)
    report = kill_and_resume(config, tmp_path / "killed", kills=10, seed=1)
    assert report.tried == 10 and report.killed_mid_run == 10
    assert report.corrupted_checkpoints == 0 and report.identical


# ----------------------------------------------------------------- fuzzing
@pytest.mark.parametrize("target", ["checkpoint", "network", "records", "config"])
def test_a_damaged_file_loads_or_gives_one_clear_error(target, finished_run, tmp_path):
    @FUZZ
    @given(how=damage)
    def check(how):
        p = probe(finished_run, tmp_path / "work", target, lambda data: mutate(data, *how))
        assert p.outcome != "traceback", p.message
        assert not p.changed

    check()


# -------------------------------------------------------------- non-finite
def test_a_non_finite_reward_is_refused_before_anything_changes():
    net = GollumNetwork(1, OutputSpec.uniform(2))
    learner = GollumLearner(net, LearnerConfig(), seed=0)
    learner.begin_episode(np.zeros(1))
    learner.act(np.zeros(1))
    with pytest.raises(ValueError, match="reward nan at step 0 is not finite"):
        learner.reward(float("nan"))
    learner.reward(0.0)  # the episode goes on


def test_an_episode_of_implausible_readings_trains_nothing():
    """``end_episode(learn=False)`` (the loop's answer to readings no robot
    could make): recorded as skipped, θ and the replay as before it, and
    learning goes on after it."""
    from gollum.envs.morf.ros import implausible

    net = GollumNetwork(1, OutputSpec.uniform(2))
    learner = GollumLearner(net, LearnerConfig(), seed=0)
    events, thetas, rng = [], [], np.random.default_rng(1)
    for e in range(4):
        learner.begin_episode(np.zeros(1))
        for _ in range(30):
            learner.act(np.zeros(1))
            learner.reward(rng.normal() if e != 1 else 100.0)
        events.append(learner.end_episode(learn=e != 1)["growth/event"])
        thetas.append(net.params.W_M.copy())
    assert events[1] == "skipped" and "skipped" not in events[:1] + events[2:]
    np.testing.assert_array_equal(thetas[1], thetas[0])
    assert len(learner.replay) == 3 and not np.allclose(thetas[3], thetas[1])
    q, dq = np.zeros(18), np.zeros(18)
    fine = (0.2, (1.0, 0.0, 0.0, 0.0), np.zeros(21), np.zeros(21), 0.05, (q, dq, dq))
    assert implausible(*fine) == ""
    assert "odometry velocity 5" in implausible(5.0, *fine[1:])
    assert "unit quaternion" in implausible(0.2, (np.nan, 0, 0, 0), *fine[2:])
    assert "pitch jump" in implausible(0.2, fine[1], np.r_[1.0, np.zeros(20)], *fine[3:])
    assert "non-finite" in implausible(*fine[:5], (q, dq, np.full(18, np.inf)))


@pytest.mark.parametrize("name", sorted(NAN_PROBES))
def test_nothing_non_finite_passes_silently(name):
    with pytest.raises((ValueError, FloatingPointError), match="finite|NaN|shape"):
        NAN_PROBES[name]()


@pytest.mark.parametrize(
    ("action", "message"),
    [(np.full(18, np.nan), "not finite at joints"), (0.1, "shape"), (np.zeros(17), "shape")],
)
def test_env_step_refuses_bad_actions_and_leaves_the_simulation(action, message):
    env = MorfEnv()
    env.reset(seed=0)
    qpos = env.data.qpos.copy()
    with pytest.raises(ValueError, match=message):
        env.step(action)
    np.testing.assert_array_equal(env.data.qpos, qpos)


# ------------------------------------------------------- the command line
def _damaged(run, tmp_path, name, edit):
    d = tmp_path / name.replace("/", "_")
    shutil.copytree(run, d)
    edit(d)
    return d


def _npz_without(d, key):
    a = dict(np.load(d / "checkpoint.npz"))
    a.pop(key)
    np.savez(d / "checkpoint.npz", **a)


def _short_physics(d):
    a = dict(np.load(d / "checkpoint.npz"))
    a["env/physics"] = a["env/physics"][:5]
    np.savez(d / "checkpoint.npz", **a)


def _config_field(d, path, value):
    import json

    c = json.loads((d / "config.json").read_text())
    node = c
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    (d / "config.json").write_text(json.dumps(c))


def _nan_speed(d):
    lines = (d / "records.csv").read_text().splitlines(keepends=True)
    column = lines[0].split(",").index("learn/speed_cm_s")
    row = lines[3].split(",")
    row[column] = "nan"
    (d / "records.csv").write_text("".join([*lines[:3], ",".join(row), *lines[4:]]))


PROBES = {
    "empty checkpoint": ("resume", lambda d: (d / "checkpoint.npz").write_bytes(b"")),
    "checkpoint without env/meta": ("resume", lambda d: _npz_without(d, "env/meta")),
    "checkpoint without learner/rng": ("resume", lambda d: _npz_without(d, "learner/rng")),
    "short physics state": ("resume", _short_physics),
    "records garbage": ("report", lambda d: (d / "records.csv").write_text("a,b\n\x00,\n")),
    "records renamed header": (
        "report",
        lambda d: (d / "records.csv").write_text(
            (d / "records.csv").read_text().replace("episode", "epi", 1)
        ),
    ),
    "records empty": ("report", lambda d: (d / "records.csv").write_text("")),
    "records with a NaN speed": ("report", lambda d: _nan_speed(d)),
    "records deleted before resume": ("resume", lambda d: (d / "records.csv").unlink()),
    "records shortened before resume": (
        "resume",
        lambda d: (d / "records.csv").write_text(
            "".join((d / "records.csv").read_text().splitlines(keepends=True)[:4])
        ),
    ),
    "records garbage line before resume": (
        "resume",
        lambda d: (d / "records.csv").write_text(
            "".join(
                line if i != 3 else "garbage\n"
                for i, line in enumerate((d / "records.csv").read_text().splitlines(True))
            )
        ),
    ),
    "config seed a list": ("resume", lambda d: _config_field(d, ["seed"], [1])),
    "config steps text": (
        "resume",
        lambda d: _config_field(d, ["learner", "steps_per_episode"], "abc"),
    ),
    "config episodes text": ("resume", lambda d: _config_field(d, ["schedule", "episodes"], "x")),
}


@pytest.mark.parametrize("name", sorted(PROBES))
def test_every_bad_run_file_is_one_line_and_exit_2(name, finished_run, tmp_path, capsys):
    command, edit = PROBES[name]
    d = _damaged(finished_run, tmp_path, name, edit)
    (d / "network.npz").unlink()  # so resume has something to do
    assert main([command, str(d)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("gollum: error: ") and "\n" not in err, err
    assert str(d) in err, "the message names the file"


@pytest.mark.parametrize(
    "argv",
    [
        ["learn", "--set", "steps_per_episode=abc", "--episodes", "2"],
        ["sim", "--width", "10000", "--video", "x.mp4", "--seconds", "0.1"],
        ["sim", "--width", "0", "--video", "x.mp4", "--seconds", "0.1"],
        ["ros-link", "--loss", "1.5"],
        ["ros-link", "--profile", "wifi", "--delay-ms", "-5"],
        ["ros-link", "--namespace", ""],
    ],
)
def test_bad_command_line_values_are_one_line_and_exit_2(argv, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("gollum: error: ") and "\n" not in err, err
    assert not (tmp_path / "x.mp4").exists()


def test_debug_shows_the_traceback(tmp_path):
    with pytest.raises(RunError):
        main(["--debug", "resume", str(tmp_path / "nothing")])


def test_a_killed_write_leaves_no_temporary_behind(finished_run, tmp_path):
    d = tmp_path / "run"
    shutil.copytree(finished_run, d)
    (d / ".checkpoint.npz.abc123.tmp").write_bytes(b"half")
    (d / "network.npz").unlink()
    reopen(d).close()
    assert not list(d.glob(".*.tmp"))


def test_records_of_another_column_set_are_refused_before_anything_is_written(
    finished_run, tmp_path, capsys
):
    """A run of an older gollum (records without a column this one writes)
    is not resumed into a file of two widths: refused, checkpoint untouched."""
    d = tmp_path / "older"
    shutil.copytree(finished_run, d)
    (d / "network.npz").unlink()
    lines = (d / "records.csv").read_text().splitlines(keepends=True)
    (d / "records.csv").write_text("".join(",".join(x.split(",")[:-1]) + "\n" for x in lines[:5]))
    a = dict(np.load(d / "checkpoint.npz"))
    a["learner/episode"] = np.array(4)
    np.savez(d / "checkpoint.npz", **a)
    before = {p.name: p.read_bytes() for p in (d / "records.csv", d / "checkpoint.npz")}
    assert main(["resume", str(d)]) == 2
    err = capsys.readouterr().err
    assert "records.csv: its columns are not the ones this gollum records (missing: " in err
    assert {p.name: p.read_bytes() for p in (d / "records.csv", d / "checkpoint.npz")} == before


def test_a_run_killed_before_its_report_gets_it(finished_run, tmp_path):
    from gollum.experiments.runner import run_one

    d = tmp_path / "run"
    shutil.copytree(finished_run, d)
    for name in ("report.html", "summary.json"):
        (d / name).unlink(missing_ok=True)
    run_one(SHORT, d, progress=False)
    assert (d / "report.html").is_file() and (d / "summary.json").is_file()


def test_a_temporary_a_killed_writer_left_beside_a_results_file_is_removed(tmp_path):
    from gollum.atomic import write_json

    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    orphan = tmp_path / f".results.json.{dead}.abc.tmp"
    live = tmp_path / f".results.json.{os.getpid()}.def.tmp"  # a writer still at work
    other = tmp_path / f".other.json.{dead}.abc.tmp"
    for p in (orphan, live, other):
        p.write_text("half")
    write_json(tmp_path / "results.json", {"a": 1})
    assert not orphan.exists() and live.exists() and other.exists()


def test_a_full_disk_names_the_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    import errno

    from gollum.atomic import write_json

    path = write_json(tmp_path / "results.json", {"kept": True})

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError, match=r"results.json: could not write it \(No space left"):
        write_json(path, {"kept": False})
    assert path.read_text() == '{\n  "kept": true\n}\n'
    assert not list(tmp_path.glob(".*.tmp"))
