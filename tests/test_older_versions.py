"""Run directories written by an earlier gollum (main 7a295bd, tests/data)
still load: their config, records, evaluations and network are read, the
report, summary and behaviour model are written from them, and their config
runs again; resuming one is refused with one clear line (its records lack
today's columns)."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gollum.learning.run_config import RunConfig
from gollum.network.io import load
from gollum.runs import Records, read_config

OLD = Path(__file__).parent / "data" / "7a295bd"


@pytest.fixture
def old(tmp_path):
    shutil.copytree(OLD, tmp_path / "old")
    return tmp_path / "old"


def gollum(*argv, cwd):
    cmd = [sys.executable, "-m", "gollum.cli", *argv]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=cwd)


def test_an_old_config_loads_with_the_values_it_was_run_with(old):
    config = RunConfig.from_json(read_config(old / "finished"))
    assert config.learner.encoding == "joint" and config.learner.tau.sigma == 0.0
    assert config.learner.growth.rule == "novelty" and config.seed == 3
    # fields it lacks mean what they meant then (gollum.learning.versions.BEFORE)
    assert config.learner.growth.template_anchor == 0 and config.learner.growth.memory == 1
    assert [c.slope_deg for _, c in config.schedule.changes] == [0.0, 10.0]


def test_an_old_run_is_read_reported_and_its_network_walks(old):
    records = Records.load(old / "finished")
    assert list(records.column("episode")) == list(range(8))
    net = load(old / "finished" / "network.npz")
    assert np.isfinite(net.step(np.zeros(net.n_feedback))).all()
    commands = (["report", "finished"], ["summary", "finished", "stopped"], ["explain", "finished"])
    for argv in commands:
        done = gollum(*argv, cwd=old)
        assert done.returncode == 0, (argv, done.stderr)
    assert (old / "finished" / "report.html").stat().st_size > 1000


def test_an_old_config_runs_again(old):
    done = gollum("learn", "--config", "finished/config.json", "--out", "again", cwd=old)
    assert done.returncode == 0, done.stderr
    assert list(Records.load(old / "again").column("episode")) == list(range(8))


def test_resuming_an_old_run_is_one_clear_line(old):
    done = gollum("resume", "stopped", cwd=old)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "another version" in done.stderr
    assert len(Records.load(old / "stopped").column("episode")) == 5  # nothing written
