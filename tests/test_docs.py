"""The Python API guide runs as written (docs/api.md)."""

import re
from pathlib import Path

GUIDE = Path(__file__).parents[1] / "docs" / "api.md"


def test_every_code_block_of_the_api_guide_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)
    assert len(blocks) >= 5
    namespace: dict = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"{GUIDE.name} block {i + 1}", "exec"), namespace)
