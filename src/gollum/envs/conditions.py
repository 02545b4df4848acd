"""Conditions (terrain, slope, motor dysfunction, lost legs, commanded
direction) and schedules of them.

A :class:`Condition` is what the robot faces; a :class:`Schedule` says from
which episode on each condition holds. The paper's three continual sequences
are presets (paper §Experimental Robotics Platform; the change points are
the paper's approximate episodes), with two sequences of skills that conflict
by construction: ``directions`` (walking forward, backward and turning on the
spot, which no single gait does at once; the authors' public code shows
GOLLUM on a forward/backward switch) and ``leg-loss`` (the intact hexapod and
the paper's amputated one, middle legs lost, in turn).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from gollum.envs.arena.terrains import TERRAINS

COMMANDS = ("forward", "backward", "left", "right")
"""Commanded directions: walk forward or backward along the heading, or turn
on the spot to the left (counter-clockwise seen from above) or right."""


def _names(values: tuple[str, ...], field_name: str) -> tuple[str, ...]:
    """Distinct names, sorted; which names a robot has is its env's to check."""
    if any(not isinstance(v, str) or not v for v in values):
        raise ValueError(f"Condition.{field_name} holds names (non-empty strings), got {values!r}")
    return tuple(sorted(set(values)))


@dataclass(frozen=True)
class Condition:
    """What the robot walks on.

    Attributes:
        terrain: one of :data:`gollum.envs.arena.terrains.TERRAINS`.
        slope_deg: platform slope (deg), rising in the walking direction.
        frozen: joints with a motor dysfunction (frozen at their angle), by
            the robot's joint names (the env checks them: MORF also takes
            the paper's names, ``RF2`` = ``RF_CF``).
        legs_lost: legs amputated (the paper's supplementary robot lost its
            middle legs, ``("LM", "RM")``): their lower links leave the
            ground and their mass is gone; their motors still take commands.
            Names, sets and labels are sorted.
        command: the commanded direction, one of :data:`COMMANDS`; the
            reward is the progress along it.
    """

    terrain: str = "flat"
    slope_deg: float = 0.0
    frozen: tuple[str, ...] = field(default=())
    legs_lost: tuple[str, ...] = field(default=())
    command: str = "forward"

    def __post_init__(self) -> None:
        if self.terrain not in TERRAINS:
            raise ValueError(
                f"Condition.terrain {self.terrain!r} unknown; choose one of {sorted(TERRAINS)}"
            )
        if not -45.0 <= self.slope_deg <= 45.0:
            raise ValueError(f"Condition.slope_deg must be within ±45°, got {self.slope_deg}")
        if self.command not in COMMANDS:
            raise ValueError(
                f"Condition.command {self.command!r} unknown; choose one of {COMMANDS}"
            )
        object.__setattr__(self, "frozen", _names(tuple(self.frozen), "frozen"))
        object.__setattr__(self, "legs_lost", _names(tuple(self.legs_lost), "legs_lost"))

    @property
    def label(self) -> str:
        """Short text, e.g. ``flat 10° RF_CF frozen``, ``flat LM+RM lost backward``."""
        text = self.terrain + (f" {self.slope_deg:g}°" if self.slope_deg else "")
        text += f" {'+'.join(self.frozen)} frozen" if self.frozen else ""
        text += f" {'+'.join(self.legs_lost)} lost" if self.legs_lost else ""
        return text + (f" {self.command}" if self.command != "forward" else "")

    def record(self) -> dict[str, Any]:
        """The columns an episode's record carries for this condition (beside
        its :attr:`label`): the terrain, the slope and the frozen joints."""
        return {
            "terrain": self.terrain,
            "slope_deg": self.slope_deg,
            "frozen": "+".join(self.frozen),
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (also the env's constructor arguments)."""
        d = asdict(self)
        return {**d, "frozen": list(self.frozen), "legs_lost": list(self.legs_lost)}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Condition:
        """Inverse of :meth:`to_dict`; fields a config of an older version
        lacks take their defaults."""
        return cls(
            d["terrain"],
            d["slope_deg"],
            tuple(d["frozen"]),
            tuple(d.get("legs_lost", ())),
            d.get("command", "forward"),
        )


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

    @property
    def commanded(self) -> bool:
        """Whether some condition commands another direction than forward
        (the robot then needs its command inputs)."""
        return any(c.command != "forward" for _, c in self.changes)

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


def sequence(conditions: tuple[Condition, ...], episodes_each: int) -> Schedule:
    """``conditions`` one after another, ``episodes_each`` episodes each."""
    starts = range(0, episodes_each * len(conditions), episodes_each)
    return Schedule(tuple(zip(starts, conditions, strict=True)), episodes_each * len(conditions))


_RF2 = ("RF_CF",)
_MIDDLE = ("LM", "RM")
PAPER_CONDITIONS: dict[str, Condition] = {
    "slope_10": Condition(slope_deg=10),
    "slope_15": Condition(slope_deg=15),
    "slope_25": Condition(slope_deg=25),
    "rf2_frozen": Condition(frozen=_RF2),
    "slope_10_rf2": Condition(slope_deg=10, frozen=_RF2),
    "thin_mat": Condition("thin_mat"),
    "thick_sponge": Condition("thick_sponge"),
    "rough_paver": Condition("rough_paver"),
    "inclined_paver": Condition("inclined_paver"),
    "gravel": Condition("gravel"),
}
"""Every condition the paper's physical robot met beside the flat floor, by
key (Srisuchinnawong & Manoonpong, IJRR 2025, Results): the slopes, the RF2
dysfunction alone and on 10°, and the five terrains. The calibration
(``benchmarks/conditions.py``) and the simulator's speed
(``benchmarks/sim_speed.py``) are measured on these."""
_DIRECTIONS = ("forward", "backward", "forward", "left", "right", "backward", "forward")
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
    "directions": sequence(tuple(Condition(command=c) for c in _DIRECTIONS), 150),
    "leg-loss": sequence(
        (Condition(), Condition(legs_lost=_MIDDLE), Condition(), Condition(legs_lost=_MIDDLE)), 150
    ),
    # chosen after GOLLUM's defaults, on no setting: commands, grounds and
    # faults mixed, in an order and with segment lengths no other sequence has
    "held-out": Schedule(
        (
            (0, Condition("rough_paver")),
            (110, Condition("thin_mat", command="backward")),
            (230, Condition(slope_deg=15, frozen=_RF2)),
            (320, Condition(legs_lost=_MIDDLE, command="right")),
            (430, Condition("rough_paver")),
        ),
        540,
    ),
}


def preset(name: str) -> Schedule:
    """The paper's schedule called ``name``."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"unknown schedule {name!r}; choose one of {sorted(PRESETS)}") from None
