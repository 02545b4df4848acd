"""The robot contract (docs/robots.md): what GOLLUM reads of a robot env.

A robot is a Gymnasium env with the members of :class:`Robot`. The
capabilities it may have or lack are declared once, in :data:`OPTIONAL`,
and read only through :func:`optional` and :func:`has`: a look-up of a name
not declared there is a programming error (a new capability is declared
here, with what it is), not a silent ``None``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    from gollum.network.output import OutputSpec


@runtime_checkable
class Robot(Protocol):
    """The members every robot env has (beside Gymnasium's ``reset``,
    ``step``, ``observation_space`` and ``action_space``)."""

    output_spec: OutputSpec
    """Joint names in action order, tanh gains, standing posture, joint limits."""

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> Any: ...  # noqa: ANN401

    def step(self, action: Any) -> Any: ...  # noqa: ANN401


OPTIONAL: dict[str, str] = {
    "observation_structure": "name → index or slice of the observation's parts (the FB names)",
    "shortest_cycle": "the fewest control steps a gait cycle may take (bounds a learned τ)",
    "gait": "two groups of legs in anti-phase (the gait encoding, CPG-RBF's indirect one)",
    "sides": "the left legs and the right legs (the sided encoding)",
    "derived": "what a generic adapter derived from the body (recorded in config.json)",
    "condition": "the condition the env runs now (with set_condition: no reset to change it)",
    "scripted_gait": "a fixed gait, time (s) → action (gollum sim, the terrain gallery)",
    "joint_state": "joint angles and velocities × 0.1 (the DNN baselines' proprioception)",
    "hold": "a robot in real time: answer the newest reading with the last targets at once",
}
"""The capabilities a robot may have, each with what it is for."""


def optional(env: Any, name: str, default: Any = None) -> Any:  # noqa: ANN401
    """The env's capability ``name`` (declared in :data:`OPTIONAL`), or
    ``default`` where the env lacks it."""
    if name not in OPTIONAL:
        raise KeyError(f"{name!r} is not a declared capability of a robot (envs.contract)")
    return getattr(env, name, default)


def has(env: Any, name: str) -> bool:  # noqa: ANN401
    """Whether the env has capability ``name`` (declared in :data:`OPTIONAL`)."""
    return optional(env, name) is not None


def is_robot(env: Any) -> bool:  # noqa: ANN401
    """Whether ``env`` keeps the contract itself (else a body for an adapter)."""
    return getattr(env, "output_spec", None) is not None
