"""Conditions (terrain, slope, motor dysfunction) and schedules of them.

A :class:`Condition` is what the robot faces; a :class:`Schedule` says from
which episode on each condition holds. The paper's three continual sequences
are presets (paper §Experimental Robotics Platform; the change points are
the paper's approximate episodes).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from gollum.envs.morf.constants import JOINTS, PAPER_NAMES
from gollum.envs.terrains import TERRAINS


def joint_name(name: str) -> str:
    """Accept ``RF_CF`` or the paper's ``RF2``; return the joint name."""
    if name in JOINTS:
        return name
    if name in PAPER_NAMES:
        return PAPER_NAMES[name]
    raise ValueError(f"unknown joint {name!r}; use e.g. 'RF_CF' or the paper's 'RF2'")


@dataclass(frozen=True)
class Condition:
    """What the robot walks on.

    Attributes:
        terrain: one of :data:`gollum.envs.terrains.TERRAINS`.
        slope_deg: platform slope (deg), rising in the walking direction.
        frozen: joints with a motor dysfunction (frozen at their angle).
    """

    terrain: str = "flat"
    slope_deg: float = 0.0
    frozen: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if self.terrain not in TERRAINS:
            raise ValueError(
                f"Condition.terrain {self.terrain!r} unknown; choose one of {sorted(TERRAINS)}"
            )
        if not -45.0 <= self.slope_deg <= 45.0:
            raise ValueError(f"Condition.slope_deg must be within ±45°, got {self.slope_deg}")
        object.__setattr__(self, "frozen", tuple(sorted({joint_name(j) for j in self.frozen})))

    @property
    def label(self) -> str:
        """Short text, e.g. ``flat 10° RF_CF frozen``."""
        text = self.terrain + (f" {self.slope_deg:g}°" if self.slope_deg else "")
        return text + (f" {'+'.join(self.frozen)} frozen" if self.frozen else "")


@dataclass(frozen=True)
class Schedule:
    """Episode → condition: ``changes[i] = (first episode, condition)``."""

    changes: tuple[tuple[int, Condition], ...]
    episodes: int

    def __post_init__(self) -> None:
        starts = [e for e, _ in self.changes]
        if not starts or starts[0] != 0:
            raise ValueError("Schedule.changes must start at episode 0")
        if starts != sorted(starts) or len(set(starts)) != len(starts):
            raise ValueError("Schedule.changes must have strictly increasing episodes")
        if self.episodes <= starts[-1]:
            raise ValueError("Schedule.episodes must be past the last change")

    def at(self, episode: int) -> Condition:
        """The condition during ``episode``."""
        current = self.changes[0][1]
        for start, condition in self.changes:
            if start > episode:
                break
            current = condition
        return current

    def scaled(self, factor: float) -> Schedule:
        """Every segment ``factor`` times as long (at least one episode each),
        so a short run still meets every condition in order."""
        if factor <= 0:
            raise ValueError(f"the scale must be positive, got {factor}")
        ends = [e for e, _ in self.changes[1:]] + [self.episodes]
        starts, lengths = [], [b - a for (a, _), b in zip(self.changes, ends, strict=True)]
        start = 0
        for length in lengths:
            starts.append(start)
            start += max(1, round(length * factor))
        changes = tuple((s, c) for s, (_, c) in zip(starts, self.changes, strict=True))
        return Schedule(changes, start)

    @classmethod
    def constant(cls, condition: Condition, episodes: int) -> Schedule:
        """One condition for ``episodes`` episodes."""
        return cls(((0, condition),), episodes)


_RF2 = ("RF_CF",)
PRESETS: dict[str, Schedule] = {
    "flat": Schedule.constant(Condition(), 200),
    "slopes": Schedule(
        (
            (0, Condition()),
            (160, Condition(slope_deg=10)),
            (230, Condition(slope_deg=15)),
            (300, Condition(slope_deg=25)),
            (500, Condition()),
        ),
        650,
    ),
    "slopes-dysfunction": Schedule(
        (
            (0, Condition()),
            (160, Condition(slope_deg=10)),
            (230, Condition()),
            (260, Condition(frozen=_RF2)),
            (360, Condition(slope_deg=10, frozen=_RF2)),
            (480, Condition(frozen=_RF2)),
            (500, Condition()),
        ),
        650,
    ),
    "terrains": Schedule(
        (
            (0, Condition("flat")),
            (150, Condition("thin_mat")),
            (220, Condition("thick_sponge")),
            (360, Condition("thin_mat")),
            (370, Condition("rough_paver")),
            (450, Condition("inclined_paver")),
            (510, Condition("gravel")),
        ),
        575,
    ),
}


def preset(name: str) -> Schedule:
    """The paper's schedule called ``name``."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"unknown schedule {name!r}; choose one of {sorted(PRESETS)}") from None
