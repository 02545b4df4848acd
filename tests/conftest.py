"""Test-suite settings: property tests draw the same cases on every run, so a
case that passes here passes in CI (the fuzzing benchmark draws fresh ones)."""

from hypothesis import settings

settings.register_profile("gollum", derandomize=True, deadline=None)
settings.load_profile("gollum")


LONGEST_FIRST = ("test_ros.py", "test_faults.py", "test_sweeps.py", "test_cli.py")
"""Files handed to the workers before the rest (pytest-xdist's ``loadfile``
runs a file on one worker; the longest started first finish first). The
ROS tests run in real time and mostly wait, so the Makefile starts one
worker more than the machine has cores."""


def pytest_collection_modifyitems(items):
    """Order the collection so that :data:`LONGEST_FIRST` comes first (a
    stable sort: within a file the order is the file's own)."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
