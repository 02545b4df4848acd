"""The robot's output specification: joints, gains, standing offsets, limits.

The motor layer produces M ∈ [−1, 1]^{N_a} (the authors' GOLLUM code):
M = tanh(g ⊙ (PM·W_M / ΣPM)); the joint target is q = clip(q₀ + M, q_lo, q_hi),
with q₀ the standing offsets. So zero W_M gives the standing posture and every
target lies inside the joint limits whatever the weights.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class OutputSpec:
    """What the motor layer drives.

    Attributes:
        names: joint names, in action order.
        gains: g, slope of the tanh per joint (1.5 for TC, 1.0 for CF/FT on MORF).
        offsets: q₀, standing posture added to M (rad).
        lower: lower joint limit of each target (rad).
        upper: upper joint limit of each target (rad).
    """

    names: tuple[str, ...]
    gains: np.ndarray = field(repr=False)
    offsets: np.ndarray = field(repr=False)
    lower: np.ndarray = field(repr=False)
    upper: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        n = len(self.names)
        if n == 0:
            raise ValueError("OutputSpec.names must name at least one joint")
        for name in ("gains", "offsets", "lower", "upper"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n,):
                raise ValueError(f"OutputSpec.{name} must have shape ({n},), got {value.shape}")
            if not np.isfinite(value).all():
                raise ValueError(f"OutputSpec.{name} must be finite")
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        if not (self.lower < self.upper).all():
            raise ValueError("OutputSpec.lower must be below OutputSpec.upper for every joint")
        if not ((self.lower <= self.offsets) & (self.offsets <= self.upper)).all():
            raise ValueError("OutputSpec.offsets (standing posture) must lie inside the limits")

    @property
    def n_joints(self) -> int:
        """N_a, the number of motor outputs."""
        return len(self.names)

    def stance_targets(self, action: np.ndarray) -> np.ndarray:
        """Joint targets q = clip(q₀ + a, limits) of offsets ``a`` from the
        standing posture (a normalised action in [−1, 1]^N_a)."""
        return np.clip(self.offsets + np.asarray(action, dtype=float), self.lower, self.upper)

    @classmethod
    def uniform(
        cls, n_joints: int, gain: float = 1.0, offset: float = 0.0, limit: float = 1.5
    ) -> OutputSpec:
        """Identical joints ``j0 … j{n-1}`` with symmetric limits ±``limit``."""
        ones = np.ones(n_joints)
        return cls(
            names=tuple(f"j{i}" for i in range(n_joints)),
            gains=gain * ones,
            offsets=offset * ones,
            lower=-limit * ones,
            upper=limit * ones,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (for save files)."""
        return {
            "names": list(self.names),
            **{k: getattr(self, k).tolist() for k in ("gains", "offsets", "lower", "upper")},
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> OutputSpec:
        """Inverse of :meth:`to_dict`."""
        return cls(
            names=tuple(d["names"]),
            **{k: np.asarray(d[k], dtype=float) for k in ("gains", "offsets", "lower", "upper")},
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OutputSpec):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(self.names)


Gait = tuple[tuple[str, ...], tuple[str, ...]]
"""Two groups of legs in anti-phase (the env contract's optional ``gait``:
MORF's tripods, the amputated MORF's trot)."""
Sides = tuple[tuple[str, ...], tuple[str, ...]]
"""The left legs and the right legs (the env contract's optional ``sides``)."""


def gait_encoding(
    spec: OutputSpec, gait: Gait | None, sides: Sides | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(type per joint, whether it moves half a cycle late): the joint's
    type (``LEG_TYPE`` names, types in order of first appearance; with
    ``sides``, the left and the right legs, a type per joint type and side)
    and whether its leg is in the second group of ``gait``; without a gait
    each joint is its own type and none is late. The indirect encoding of
    the CPG-RBF (Thor & Manoonpong: one trajectory per joint type, the
    second group half a cycle behind) and GOLLUM's ``encoding="gait"`` and
    ``"sided"``."""
    if gait is None:
        return np.arange(spec.n_joints), np.zeros(spec.n_joints, dtype=bool)
    legs, types = zip(*(name.split("_", 1) for name in spec.names), strict=True)
    for groups, what in ((gait, "gait"), (sides, "sides")):
        unknown = set(legs) - set(groups[0] + groups[1]) if groups else set()
        if unknown:
            raise ValueError(f"the {what} groups {groups} leave out the legs {sorted(unknown)}")
    keys = [
        t if sides is None else (t, leg in sides[1]) for leg, t in zip(legs, types, strict=True)
    ]
    order = list(dict.fromkeys(keys))
    return np.array([order.index(k) for k in keys]), np.array([leg in gait[1] for leg in legs])
