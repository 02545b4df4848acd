"""The layer contract (pyproject.toml, docs/developer.md): every import
points down, checked by import-linter on the package's real import graph."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_every_arrow_points_down():
    linter = Path(sys.executable).parent / "lint-imports"
    done = subprocess.run([str(linter)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "Arrows point down KEPT" in done.stdout


PACKAGE = ROOT / "src" / "gollum"


def offending(packages, found, skip=lambda relative: False):
    """Each ``file:line: text`` of the ``packages`` where ``found(line)``."""
    out = []
    for name in packages:
        for path in sorted((PACKAGE / name).rglob("*.py")):
            relative = path.relative_to(PACKAGE)
            if skip(relative):
                continue
            for number, line in enumerate(path.read_text().splitlines(), 1):
                if found(line):
                    out.append(f"{relative}:{number}: {line.strip()}")
    return out


GENERIC = ("network", "learning", "experiments", "interpret", "viz", "envs")
"""Packages that hold no method's name and (but for envs/morf itself) no
MORF import: a method is one module and one registry entry, a robot one env."""
REGISTRY = Path("experiments") / "methods.py"
METHOD_NAME = re.compile(r"""["'](ppo|droq|cpg-rbf|cpg_rbf)["']|==\s*["']gollum["']""")
MORF_IMPORT = re.compile(r"^\s*(from|import) gollum\.envs\.morf")


def test_no_method_name_or_morf_import_in_generic_code():
    offenders = offending(
        GENERIC,
        lambda line: bool(METHOD_NAME.search(line) or MORF_IMPORT.match(line)),
        skip=lambda relative: relative == REGISTRY or relative.parts[:2] == ("envs", "morf"),
    )
    assert not offenders, "\n".join(offenders)


CONDITION_FIELD = re.compile(r"\.(terrain|slope_deg|frozen|legs_lost)\b(?!\s*\()")
"""A read of a MORF condition's own fields (a frozen *evaluation* is a call)."""
ABOVE_THE_ROBOTS = ("network", "learning", "experiments", "interpret", "viz", "demonstration")


def test_the_learner_sees_a_condition_only_by_its_label_and_its_own_record():
    """The layers above the robots take a condition as its label, its dict and
    the record columns it names (``Condition.record``), never MORF's fields."""
    offenders = offending(
        ABOVE_THE_ROBOTS, lambda line: bool(CONDITION_FIELD.search(line.split("#")[0]))
    )
    assert not offenders, "\n".join(offenders)


LONGEST_MODULE = 500
"""Lines a module of the package may hold (docs/developer.md: one concern a module)."""


def test_no_module_is_longer_than_the_house_allows():
    long = {
        str(p.relative_to(PACKAGE)): n
        for p in sorted(PACKAGE.rglob("*.py"))
        if (n := len(p.read_text().splitlines())) > LONGEST_MODULE
    }
    assert not long, long


def test_the_tests_mirror_the_package():
    """Every folder of tests/ is named after a package of src/gollum, so the
    test of a module is where a newcomer looks (docs/developer.md); ``data``
    holds files of earlier versions."""
    packages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    packages.add("data")
    folders = {p.name for p in (ROOT / "tests").iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert folders <= packages, sorted(folders - packages)


def test_no_two_test_files_share_a_name():
    """The test folders are not packages, so pytest imports each file by its
    basename: two files of one name collide ("import file mismatch")."""
    names = [p.name for p in (ROOT / "tests").rglob("test_*.py")]
    assert len(names) == len(set(names)), sorted({n for n in names if names.count(n) > 1})
