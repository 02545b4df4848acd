"""MORF's side of a condition: its joint and leg names, and the progress a
commanded direction is rewarded for."""

from __future__ import annotations

from dataclasses import replace

from gollum.envs.conditions import Condition
from gollum.envs.morf import constants as K

TURN_RADIUS = 0.24
"""Mean horizontal distance of the six feet from the body centre in the
standing posture (m, measured in this model): a turn at yaw rate ω moves the
feet at ω · 0.24 m/s, the progress a turn command is rewarded for (10 cm/s ≙
0.42 rad/s)."""


def resolve(condition: Condition) -> Condition:
    """``condition`` with MORF's joint names (the paper's ``RF2`` is ``RF_CF``);
    a ValueError naming the known joints or legs for any other name."""
    for leg in condition.legs_lost:
        if leg not in K.LEGS:
            raise ValueError(f"unknown leg {leg!r}; choose from {list(K.LEGS)}")
    frozen = []
    for name in condition.frozen:
        if name not in K.JOINTS and name not in K.PAPER_NAMES:
            raise ValueError(f"unknown joint {name!r}; use e.g. 'RF_CF' or the paper's 'RF2'")
        frozen.append(K.PAPER_NAMES.get(name, name))
    return replace(condition, frozen=tuple(frozen))


def progress(command: str, forward: float, yaw_rate: float) -> float:
    """Progress along ``command`` (m/s): ± forward speed, or ± yaw rate times
    :data:`TURN_RADIUS` for a turn (left = counter-clockwise = positive)."""
    if command == "forward":
        return forward
    if command == "backward":
        return -forward
    return (yaw_rate if command == "left" else -yaw_rate) * TURN_RADIUS
