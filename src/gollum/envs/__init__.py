"""Simulated robots and conditions. Importing this registers ``gollum/MORF-v0``."""

from __future__ import annotations

import os

# Headless rendering by default: EGL (Mesa llvmpipe or a GPU) unless the user chose.
os.environ.setdefault("MUJOCO_GL", "egl")

from gymnasium.envs.registration import register, registry  # noqa: E402

MAX_EPISODE_STEPS = 400
"""Truncation of ``gymnasium.make``'s env: 20 s at 20 Hz (GOLLUM's own loop
runs the unwrapped env, never reset, as the paper's protocol)."""


def register_envs() -> None:
    """Register the GOLLUM environments with Gymnasium (idempotent)."""
    if "gollum/MORF-v0" not in registry:
        register(
            id="gollum/MORF-v0",
            entry_point="gollum.envs.morf.env:MorfEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
        )


register_envs()
