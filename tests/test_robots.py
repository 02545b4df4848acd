"""docs/robots.md's "bring your own robot" runs as written, and a run on it resumes."""

import re
from pathlib import Path

from gollum.faults import records_without_times
from gollum.learning import resume, start
from gollum.learning.loop import advance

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
