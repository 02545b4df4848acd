"""The robot contract (gollum.envs.contract): capabilities declared once, read
through one accessor, and documented in docs/robots.md."""

import re
from pathlib import Path

import pytest

from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.contract import OPTIONAL, Robot, has, is_robot, optional

ROOT = Path(__file__).parents[2]


def test_a_robot_keeps_the_contract_and_names_its_capabilities():
    morf = make_env(DEFAULT_ROBOT)
    try:
        assert isinstance(morf, Robot) and is_robot(morf)
        assert has(morf, "gait") and has(morf, "sides") and has(morf, "scripted_gait")
        assert optional(morf, "shortest_cycle") == pytest.approx(13.0, abs=0.1)
        assert not has(morf, "hold") and not has(morf, "derived")  # in simulation, its own
        with pytest.raises(KeyError, match="not a declared capability"):
            optional(morf, "gait_of_the_day")
    finally:
        morf.close()


def test_a_gymnasium_body_goes_through_the_adapter_and_says_what_it_derived():
    body = make_env("Ant-v5")
    try:
        assert is_robot(body) and has(body, "derived")
        assert len(optional(body, "derived")["joints"]) == 8
    finally:
        body.close()


def test_every_capability_is_documented_and_read_only_through_the_accessor():
    guide = (ROOT / "docs" / "robots.md").read_text()
    assert not [name for name in OPTIONAL if f"`{name}" not in guide]
    names = "|".join(OPTIONAL)
    lookup = re.compile(rf"""\b(getattr|hasattr)\([^,()]+,\s*["']({names})["']""")
    package = ROOT / "src" / "gollum"
    offenders = [
        f"{p.relative_to(package)}:{n}"
        for p in sorted(package.rglob("*.py"))
        if p.name != "contract.py"
        for n, line in enumerate(p.read_text().splitlines(), 1)
        if lookup.search(line)
    ]
    assert not offenders, offenders
