"""GOLLUM: growable, interpretable neural control with online continual
locomotion learning (Srisuchinnawong & Manoonpong, IJRR 2025).

Importing ``gollum`` registers its Gymnasium environments, so
``gym.register_envs(gollum); gym.make("gollum/MORF-v0")`` works (the
Gymnasium 1.x convention). The names a user meets first are exported here;
docs/api.md is the guide.
"""

from __future__ import annotations

from gollum import envs  # noqa: F401 - registers gollum/MORF-v0
from gollum.envs.conditions import Condition, Schedule
from gollum.learning import (
    GollumLearner,
    LearnerConfig,
    RunConfig,
    frozen,
    learn,
    resume,
)
from gollum.network import GollumNetwork, NetworkConfig, OutputSpec, load, save
from gollum.version import __version__

__all__ = [
    "Condition",
    "GollumLearner",
    "GollumNetwork",
    "LearnerConfig",
    "NetworkConfig",
    "OutputSpec",
    "RunConfig",
    "Schedule",
    "__version__",
    "frozen",
    "learn",
    "load",
    "resume",
    "save",
]
