"""Simulated robots and conditions. Importing this registers ``gollum/MORF-v0``."""

from __future__ import annotations

import os

# Headless rendering by default: EGL (Mesa llvmpipe or a GPU) unless the user chose.
os.environ.setdefault("MUJOCO_GL", "egl")

from gymnasium.envs.registration import register, registry  # noqa: E402


def register_envs() -> None:
    """Register the GOLLUM environments with Gymnasium (idempotent)."""
    if "gollum/MORF-v0" not in registry:
        register(id="gollum/MORF-v0", entry_point="gollum.envs.morf.env:MorfEnv")


register_envs()
