"""A scripted open-loop tripod gait (no learning), for tests and benchmarks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gollum.envs.morf import constants as K


@dataclass(frozen=True)
class Tripod:
    """Two groups of legs in anti-phase: by default the tripods (LF, LH, RM)
    and (LM, RF, RH).

    Attributes:
        frequency: gait cycles per second.
        swing: TC amplitude (rad); + is backward, so stance drives TC up.
        lift: CF raise during the forward swing (rad).
        groups: the two groups (legs of neither stand still).
    """

    frequency: float = 1.0
    swing: float = 0.3
    lift: float = 0.35
    groups: tuple[tuple[str, ...], tuple[str, ...]] = K.TRIPODS

    def __call__(self, t: float) -> np.ndarray:
        """Joint targets (rad, action order) at time ``t`` (s)."""
        q = K.standing_pose().copy()
        for i, leg in enumerate(K.LEGS):
            if leg not in self.groups[0] + self.groups[1]:
                continue
            phase = 2 * np.pi * self.frequency * t + (0.0 if leg in self.groups[0] else np.pi)
            q[3 * i] += self.swing * np.sin(phase)
            q[3 * i + 1] += self.lift * max(0.0, -np.cos(phase))
        return q
