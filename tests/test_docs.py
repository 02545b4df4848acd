"""The Python API guide runs as written (docs/api.md): every block on its
own, in a fresh interpreter, in order (later blocks read the runs earlier
ones wrote), so each can be copied alone."""

import re
import subprocess
import sys
from pathlib import Path

GUIDE = Path(__file__).parents[1] / "docs" / "api.md"


def test_every_code_block_of_the_api_guide_runs_on_its_own(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)
    assert len(blocks) >= 10
    for i, code in enumerate(blocks):
        done = subprocess.run(
            [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600
        )
        assert done.returncode == 0, f"block {i + 1} of {GUIDE.name}:\n{code}\n{done.stderr}"


def test_the_experiments_guide_names_every_ablation():
    from gollum.experiments.presets import ABLATIONS

    text = (GUIDE.parent / "experiments.md").read_text()
    assert [a for a in ABLATIONS if a not in text] == []
