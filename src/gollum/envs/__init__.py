"""Simulated robots and conditions. Importing this registers ``gollum/MORF-v0``,
``gollum/MORF-amputated-v0``, MORF with the paper's simulated servos
``gollum/MORF-papersim-v0``, ``gollum/Ant-v0``, ``gollum/HalfCheetah-v0`` and the
arm ``gollum/Pusher-v0``, and MORF over ROS ``gollum/MORF-ros-v0`` (docs/hardware.md)
once Gymnasium is imported; any other Gymnasium MuJoCo body runs by its own id
through :mod:`gollum.envs.body` (docs/robots.md)."""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import os
import sys
import threading
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any

from gollum.envs.contract import is_robot

# Headless rendering by default: EGL (Mesa llvmpipe or a GPU) unless the user chose.
os.environ.setdefault("MUJOCO_GL", "egl")

if TYPE_CHECKING:
    from gollum.envs.conditions import Condition

MAX_EPISODE_STEPS = 400
"""Truncation of ``gymnasium.make``'s env: 20 s at 20 Hz (GOLLUM's own loop
runs the unwrapped env, never reset, as the paper's protocol)."""


DEFAULT_ROBOT = "gollum/MORF-v0"
"""The paper's hexapod: the robot of every default (runs, comparisons, CLI)."""
ENVS = {
    DEFAULT_ROBOT: "gollum.envs.morf.env:MorfEnv",
    "gollum/MORF-amputated-v0": "gollum.envs.morf.amputated:AmputatedMorfEnv",
    "gollum/MORF-papersim-v0": "gollum.envs.morf.env:PaperSimMorfEnv",
    "gollum/Ant-v0": "gollum.envs.ant:AntEnv",
    "gollum/HalfCheetah-v0": "gollum.envs.cheetah:HalfCheetahEnv",
    "gollum/Pusher-v0": "gollum.envs.pusher:PusherEnv",
    "gollum/MORF-ros-v0": "gollum.envs.morf.ros:RosMorfEnv",
}
"""The robots GOLLUM registers (docs/robots.md)."""


_FIRST_IMPORT = threading.Lock()


def gymnasium() -> ModuleType:
    """Gymnasium with GOLLUM's robots registered. Its first import is made
    under a lock: Gymnasium's modules import each other, and two threads
    importing it at once for the first time get it half made (a sweep's
    threads reach their first env together)."""
    with _FIRST_IMPORT:
        import gymnasium as gym

        register_envs()
    return gym


def register_envs() -> None:
    """Register the GOLLUM environments with Gymnasium (idempotent)."""
    from gymnasium.envs.registration import register, registry

    for env_id, entry_point in ENVS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, max_episode_steps=MAX_EPISODE_STEPS)


class RegisterWithGymnasium(importlib.abc.MetaPathFinder):
    """Registers the GOLLUM environments the moment Gymnasium is imported,
    so ``import gollum`` (and the ``gollum`` command's ``--help``) does not
    pay Gymnasium's import (≈ 0.4 s) until something uses it, while
    ``import gollum, gymnasium; gymnasium.make("gollum/MORF-v0")`` works in
    either order. It wraps only the loading of the ``gymnasium`` package
    itself and leaves ``sys.meta_path`` once that ran. GOLLUM's own code
    reaches Gymnasium through :func:`gymnasium`, which is safe from
    threads."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None = None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != "gymnasium":
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None:
            return spec
        load = spec.loader.exec_module

        def exec_module(module: ModuleType) -> None:
            load(module)
            if self in sys.meta_path:  # a spec asked for and never loaded leaves it in place
                sys.meta_path.remove(self)
            register_envs()

        spec.loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


if "gymnasium" in sys.modules:
    register_envs()
else:
    sys.meta_path.insert(0, RegisterWithGymnasium())


IMPORTABLE: set[str] = set()
"""Modules the user allowed ids read from files to import (:func:`allow_import`)."""


def allow_import(module: str) -> None:
    """Let ids ``module:Name-v0`` read from files (a user's own robot in a
    run's config.json) import ``module``, which the user trusts: ``gollum
    --allow-import MODULE``, or an id ``module:Name-v0`` typed on the command
    line; API users call this or import the module themselves."""
    if not module or not all(part.isidentifier() for part in module.split(".")):
        raise ValueError(f"--allow-import: {module!r} is not a Python module name")
    IMPORTABLE.add(module)


def registered_id(env_id: str, source: str) -> str:
    """``env_id`` if it names an env already registered with Gymnasium, or
    an id ``module:Name-v0`` whose module the user allowed
    (:func:`allow_import`); a ``ValueError`` naming ``source`` otherwise.
    For ids read from files (config.json, a demonstration's ``# env:``
    line): Gymnasium imports the module of an id ``module:Name-v0``, so an id
    from a file someone sent could run code; only ids the user types (or
    passes to the API) may import a module."""
    registry = gymnasium().registry
    module, sep, _ = env_id.rpartition(":")
    if sep and module in IMPORTABLE:
        return env_id
    if sep or env_id not in registry:
        allow = f" or allow its module with `gollum --allow-import {module}`" if sep else ""
        raise ValueError(
            f"{source}: the env id {env_id!r} names no registered env; ids read from files "
            "never import a module (pass the id on the command line or to the API, after "
            f"importing the module that registers it{allow})"
        )
    return env_id


def make_env(
    env_id: str, condition: Condition | None = None, commands: bool = False, **options: Any
) -> Any:  # noqa: ANN401
    """The unwrapped env ``env_id`` set to ``condition`` (default: the level
    floor walking forward; never reset by a time limit: GOLLUM's protocol);
    ``commands`` adds the command inputs to its observation (a schedule that
    commands other directions needs them);
    ``options`` go to its constructor as they are (``render_mode``, …).

    Only the condition's fields that differ from the level floor walking
    forward are passed, so a robot without conditions takes none; one that
    lacks a field it is given is a clear error. A MuJoCo env without GOLLUM's
    contract (Gymnasium's ``Ant-v5`` …) comes through the generic adapter
    :class:`gollum.envs.body.Body`."""
    from gollum.envs.conditions import Condition

    gym = gymnasium()
    level = Condition().to_dict()
    kwargs = {k: v for k, v in (condition or Condition()).to_dict().items() if v != level[k]}
    kwargs.update({"commands": True} if commands else {})
    try:
        env = gym.make(env_id, **kwargs, **options).unwrapped
    except TypeError as e:
        if not kwargs or "argument" not in str(e):
            raise
        raise ValueError(f"{env_id} has no condition {sorted(kwargs)} ({e})") from None
    if not is_robot(env) and hasattr(env, "model"):
        from gollum.envs.body import Body  # a Gymnasium MuJoCo body by its own id

        return Body(env, env_id)
    return env


def feedback_names(structure: dict[str, Any], n: int) -> tuple[str, ...] | None:
    """The names of an observation's ``n`` signals from an env's
    ``observation_structure`` (name → index, or name → slice of several:
    ``tip_minus_object/0`` …); None unless it names each signal once."""
    names: list[str | None] = [None] * n
    for name, where in structure.items():
        indices = range(n)[where] if isinstance(where, slice) else [where]
        for k, i in enumerate(indices):
            if not (isinstance(i, int) and 0 <= i < n) or names[i] is not None:
                return None
            names[i] = name if isinstance(where, int) else f"{name}/{k}"
    named = [x for x in names if x is not None]
    return tuple(named) if len(named) == n else None
