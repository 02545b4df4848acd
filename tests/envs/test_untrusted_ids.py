"""Env ids read from files someone sent never import a module (Gymnasium
imports ``module`` for an id ``module:Name-v0``)."""

import os
import subprocess
import sys
import textwrap

from gollum.attacks import imports_from_files


def test_ids_from_files_never_import_a_module(tmp_path):
    """A ``pwn.py`` beside a crafted config.json and demonstrations (``# env:
    pwn:Fly-v0``) is never imported by any command that reads them."""
    tally = imports_from_files(tmp_path)
    assert tally.tried == 8 and tally.through == 0, tally.examples


ROBOT = textwrap.dedent(
    """
    from pathlib import Path
    import gymnasium as gym

    Path(__file__).with_name("imported").write_text("yes")
    gym.register("MyBot-v0", entry_point="gollum.envs.morf.env:MorfEnv")
    """
)


def test_a_users_own_robot_module_is_imported_only_when_allowed(tmp_path):
    """An id typed with --env may import its module; the same id read back
    from the run's config.json imports it only under --allow-import."""
    (tmp_path / "mybot.py").write_text(ROBOT)
    marker = tmp_path / "imported"

    def gollum(*argv):
        env = {**os.environ, "PYTHONPATH": str(tmp_path)}
        cmd = [sys.executable, "-m", "gollum.cli", *argv]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)

    run = tmp_path / "run"
    learned = gollum("learn", "--env", "mybot:MyBot-v0", "--episodes", "2", "--out", str(run))
    assert learned.returncode == 0, learned.stderr
    assert '"env_id": "mybot:MyBot-v0"' in (run / "config.json").read_text()
    marker.unlink()
    refused = gollum("resume", str(run))
    assert refused.returncode == 2 and "`gollum --allow-import mybot`" in refused.stderr
    assert not marker.exists(), "an id read from a file imported its module"
    allowed = gollum("--allow-import", "mybot", "resume", str(run))
    assert allowed.returncode == 0, allowed.stderr
    assert marker.exists()
