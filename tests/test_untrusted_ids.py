"""Env ids read from files someone sent never import a module (Gymnasium
imports ``module`` for an id ``module:Name-v0``)."""

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import json, sys
    from pathlib import Path
    from gollum.cli import main
    from gollum.demonstration.demonstration import DemonstrationFileError, load
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning.loop import RunConfig

    d = Path(sys.argv[1])
    (d / "pwn.py").write_text("import sys; sys.modules['__main__'].PWNED = True\\n")
    sys.path.insert(0, str(d))
    config = RunConfig(Schedule(((0, Condition()),), 2)).to_json()
    config["env_id"] = "pwn:Fly-v0"
    try:
        RunConfig.from_json(config)
        print("config accepted")
    except ValueError as e:
        print("config refused:", e)
    (d / "run").mkdir()
    (d / "run" / "config.json").write_text(json.dumps(config))
    code = main(["explain", str(d / "run")])
    print("explain exit", code)
    (d / "demo.csv").write_text("# env: pwn:Fly-v0\\ntime,a\\n0,0\\n0.05,0\\n")
    try:
        load(d / "demo.csv")
        print("demonstration accepted")
    except DemonstrationFileError as e:
        print("demonstration refused:", e)
    print("imported" if "pwn" in sys.modules or globals().get("PWNED") else "never imported")
    """
)


def test_ids_from_files_never_import_a_module(tmp_path):
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True, text=True, timeout=120
    )
    text = out.stdout + out.stderr
    assert "config refused:" in text and "pwn:Fly-v0" in text
    assert "demonstration refused:" in text
    assert "never imported" in text, text
    assert "Traceback" not in text, text
