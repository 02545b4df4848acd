"""The layer contract (pyproject.toml, docs/developer.md): every import
points down, checked by import-linter on the package's real import graph."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_every_arrow_points_down():
    linter = Path(sys.executable).parent / "lint-imports"
    done = subprocess.run([str(linter)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "Arrows point down KEPT" in done.stdout
