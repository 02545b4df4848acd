"""The mutation check (benchmarks/mutation.py) follows the code: every
mutation's text occurs exactly once where it points, so none is silently
reported as "moved"."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_mutation_applies_to_the_current_code():
    spec = importlib.util.spec_from_file_location("mutation", ROOT / "benchmarks" / "mutation.py")
    mutation = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mutation)
    for name, (_, edits) in mutation.MUTATIONS.items():
        for path, old, _new in edits:
            assert (ROOT / path).read_text().count(old) == 1, f"{name}: text moved in {path}"
