"""What others send, turned against gollum (used by the tests and
``benchmarks/faults.py``): run directories, controllers, demonstrations,
results files and settings received from someone else, and robot topics
anyone on the network may publish on.

Each attack class is one function ``(work folder, cases) → Tally``: how many
cases were tried, how many got through (a payload ran, a file outside the
run directory changed, a module was imported, results were dropped, a bad
value was silently taken, a traceback instead of one clear error), and a few
examples of what got through. The goal of every class is 0.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from gollum.attacks.files import (
    LINKED_FOLDERS,
    LINKED_OUTPUTS,
    VICTIM,
    controller_payloads,
    crafted_controller,
    imports_from_files,
    linked_writes,
    misread_runs,
    non_finite_json,
    second_budgets,
)
from gollum.attacks.fuzz import demonstration_fuzz, results_fuzz, settings_fuzz
from gollum.attacks.ros import INTRUDER, ros_messages
from gollum.attacks.tally import Tally

__all__ = [
    "ATTACKS",
    "INTRUDER",
    "LINKED_FOLDERS",
    "LINKED_OUTPUTS",
    "VICTIM",
    "Tally",
    "crafted_controller",
    "imports_from_files",
    "misread_runs",
]

ATTACKS: dict[str, Callable[[Path, int], Tally]] = {
    "crafted controllers that ran code": controller_payloads,
    "writes outside the run directory through links": linked_writes,
    "imports from ids in files": imports_from_files,
    "results lost to a second budget": second_budgets,
    "non-finite numbers in written JSON": non_finite_json,
    "ROS messages that killed the node or passed the joint limits": ros_messages,
    "fuzz: damaged demonstrations": demonstration_fuzz,
    "fuzz: damaged results files": results_fuzz,
    "fuzz: settings": settings_fuzz,
}
"""Every attack class but :func:`misread_runs` (which needs a finished run)."""
