"""GOLLUM: growable, interpretable neural control with online continual
locomotion learning (Srisuchinnawong & Manoonpong, IJRR 2025).

Importing ``gollum`` registers its Gymnasium environments, so
``gym.register_envs(gollum); gym.make("gollum/MORF-v0")`` works (the
Gymnasium 1.x convention). The names a user meets first are exported here;
docs/api.md is the guide.
"""

from __future__ import annotations

import importlib
from typing import Any

from gollum import envs  # noqa: F401 - registers gollum/MORF-v0 once Gymnasium is imported
from gollum.version import __version__ as __version__

EXPORTS = {
    "Condition": "gollum.envs.conditions",
    "Schedule": "gollum.envs.conditions",
    "GollumLearner": "gollum.learning",
    "LearnerConfig": "gollum.learning",
    "RunConfig": "gollum.learning",
    "frozen": "gollum.learning",
    "learn": "gollum.learning",
    "resume": "gollum.learning",
    "GollumNetwork": "gollum.network",
    "NetworkConfig": "gollum.network",
    "OutputSpec": "gollum.network",
    "Policy": "gollum.network",
    "load": "gollum.network",
    "save": "gollum.network",
}
"""The names a user meets first, each imported from its module when first
used (PEP 562), so ``import gollum`` and the ``gollum`` command start fast."""

__all__ = sorted([*EXPORTS, "__version__"])


def __getattr__(name: str) -> Any:  # noqa: ANN401 - whichever object is exported
    if name not in EXPORTS:
        raise AttributeError(f"module 'gollum' has no attribute {name!r}")
    return getattr(importlib.import_module(EXPORTS[name]), name)
