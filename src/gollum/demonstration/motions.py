"""Scripted motions that move a simulated robot while it is recorded: the
teacher of the demonstration showcases (docs/demonstration.md).

A :class:`Cycle` is four key poses visited in a loop, pose to pose: each is
held for a share of its quarter period (the dwell), then the arm or leg
moves on to the next along a raised cosine. GOLLUM's bases do the same in
their own shape (each action held about 2 of 5 steps, then a cross-fade of
about 3: docs/demonstration.md), never exactly the teacher's, so the fit has
something to do (with no dwell, a pure cosine blend, the worst segment
replays at 0.042 rad on MORF and 0.029 rad on the arm instead of 0.035 and
0.032: ``benchmarks/demonstration.py``). A
:class:`Motion` plays cycles one after the other, each for a whole number of
periods, and gives the teacher's cue for each part as a one-hot context
feature (``ctx:<part>``).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from gollum.network.output import OutputSpec

Pose = dict[str, float]
"""Offsets (rad) from the robot's standing posture, by joint name (others 0)."""


@dataclass(frozen=True)
class Cycle:
    """Four key poses visited in a loop, at phases 0, ¼, ½, ¾ of a period."""

    name: str
    poses: tuple[Pose, Pose, Pose, Pose]

    def __call__(self, phase: float, spec: OutputSpec, dwell: float = 0.0) -> np.ndarray:
        """Joint targets at ``phase`` ∈ [0, 1): the key pose before it, held
        for the first ``dwell`` of its quarter, then blended into the next by
        a raised cosine; clipped to the joint limits."""
        keys = np.array([[p.get(n, 0.0) for n in spec.names] for p in self.poses])
        x = (phase % 1.0) * len(keys)
        i = int(x) % len(keys)
        f = max(0.0, (x - int(x) - dwell) / (1.0 - dwell))
        s = (1.0 - np.cos(np.pi * f)) / 2.0
        q = spec.offsets + keys[i] + s * (keys[(i + 1) % len(keys)] - keys[i])
        return np.clip(q, spec.lower, spec.upper)


@dataclass(frozen=True)
class Motion:
    """Cycles played in order: ``parts`` of (cycle, number of periods),
    each key pose held for ``dwell`` of its quarter period."""

    env_id: str
    period_s: float
    parts: tuple[tuple[Cycle, int], ...]
    dwell: float = 0.3

    def __post_init__(self) -> None:
        if not 0.0 <= self.dwell < 1.0:
            raise ValueError(f"Motion.dwell must be in [0, 1), got {self.dwell}")
        if self.period_s <= 0 or not self.parts or any(n < 1 for _, n in self.parts):
            raise ValueError("a Motion needs a positive period and parts of >= 1 period each")

    @property
    def seconds(self) -> float:
        """Duration (s)."""
        return self.period_s * sum(n for _, n in self.parts)

    @property
    def cues(self) -> tuple[str, ...]:
        """The distinct parts, in order of appearance (the context features)."""
        return tuple(dict.fromkeys(c.name for c, _ in self.parts))

    def part_at(self, t: float) -> int:
        """Index of the part playing at time ``t`` (s); the last one after the end."""
        ends = np.cumsum([n for _, n in self.parts]) * self.period_s
        return min(int(np.searchsorted(ends, t, side="right")), len(self.parts) - 1)

    def targets(self, t: float, spec: OutputSpec) -> np.ndarray:
        """Joint targets at time ``t`` (s)."""
        cycle = self.parts[self.part_at(t)][0]
        return cycle(t / self.period_s, spec, self.dwell)

    def cue(self, t: float) -> np.ndarray:
        """One-hot of the part playing at ``t`` over :attr:`cues`."""
        out = np.zeros(len(self.cues))
        out[self.cues.index(self.parts[self.part_at(t)][0].name)] = 1.0
        return out


def _tripod(turn: bool) -> Cycle:
    """MORF's tripod gait in four key poses (stance pushes TC backward, +;
    the swing lifts CF), from mid-stance of (LF, LH, RM) with the other
    tripod lifted mid-swing (:data:`MORF_ONSET`); ``turn`` reverses the right
    legs (a left turn on the spot)."""
    first = ("LF", "LH", "RM")
    poses = []
    for k in range(4):
        pose: Pose = {}
        for leg in ("LF", "LM", "LH", "RF", "RM", "RH"):
            j = (k + (1 if leg in first else 3)) % 4
            side = -1.0 if turn and leg.startswith("R") else 1.0
            pose[f"{leg}_TC"] = side * 0.3 * (-1.0, 0.0, 1.0, 0.0)[j]
            pose[f"{leg}_CF"] = 0.35 * (j == 3)
        poses.append(pose)
    return Cycle("turn" if turn else "walk", (poses[0], poses[1], poses[2], poses[3]))


MORF_ONSET: Pose = {"LM_CF": 0.35, "RF_CF": 0.35, "RH_CF": 0.35}
"""The first key pose of every MORF part: one tripod standing, the other
lifted. The ring switches skills only at a subnetwork's first neuron, so
parts that share their first action switch seamlessly; parts that do not
replay the old part's first pose for a quarter period (worst segment 0.044
instead of 0.035 rad on MORF, 0.065 instead of 0.032 on the arm:
``benchmarks/demonstration.py``, variant ``own-onset``)."""

MORF_WAVE = Cycle(
    "wave",
    (
        MORF_ONSET,
        {"RF_CF": 1.0, "RF_TC": -0.5},
        {"RF_CF": 0.9, "RF_TC": 0.5, "RF_FT": -0.4},
        {"RF_CF": 1.0},
    ),
)
"""From the onset pose, the right front leg rises high and waves (TC swings,
the tibia flicks) while the other five stand."""

PUSH = Cycle(
    "push",
    (
        {},
        {"r_shoulder_pan_joint": -0.3, "r_shoulder_lift_joint": 0.2, "r_elbow_flex_joint": 0.3},
        {
            "r_shoulder_pan_joint": -0.3,
            "r_shoulder_lift_joint": 0.3,
            "r_elbow_flex_joint": 0.7,
            "r_wrist_flex_joint": -0.2,
        },
        {"r_shoulder_pan_joint": -0.2, "r_shoulder_lift_joint": 0.1, "r_elbow_flex_joint": 0.2},
    ),
)
"""Rest → reach over the object → push (the elbow extends) → return (every
arm part starts at rest, its shared first action)."""

SWEEP = Cycle(
    "sweep",
    (
        {},
        {"r_shoulder_pan_joint": 0.3, "r_shoulder_lift_joint": 0.1, "r_upper_arm_roll_joint": 0.4},
        {
            "r_shoulder_pan_joint": 0.3,
            "r_shoulder_lift_joint": 0.3,
            "r_upper_arm_roll_joint": 0.6,
            "r_elbow_flex_joint": 0.4,
            "r_forearm_roll_joint": 0.6,
        },
        {"r_shoulder_pan_joint": 0.1, "r_upper_arm_roll_joint": 0.3, "r_forearm_roll_joint": 0.3},
    ),
)
"""Rest → reach to the left → lower and roll the forearm (a sweep) → lift back."""

WALK, TURN = _tripod(False), _tripod(True)

MOTIONS = MappingProxyType(
    {
        "morf-showcase": Motion(
            "gollum/MORF-v0", 1.0, ((WALK, 4), (TURN, 4), (MORF_WAVE, 4), (WALK, 4))
        ),
        "pusher-showcase": Motion("gollum/Pusher-v0", 3.0, ((PUSH, 3), (SWEEP, 3), (PUSH, 3))),
    }
)
"""The showcases: MORF walks, turns, waves a leg and walks again (three
distinct parts, the walk repeated); the arm pushes, sweeps and pushes again."""
