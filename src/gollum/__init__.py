"""GOLLUM: growable, interpretable neural control with online continual
locomotion learning (Srisuchinnawong & Manoonpong, IJRR 2025).

Importing ``gollum`` registers its Gymnasium environments, so
``gym.register_envs(gollum); gym.make("gollum/MORF-v0")`` works (the
Gymnasium 1.x convention).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from gollum import envs  # noqa: F401 - registers gollum/MORF-v0

try:
    __version__ = version("gollum-locomotion")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "0+unknown"
