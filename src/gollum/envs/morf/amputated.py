"""``gollum/MORF-amputated-v0``: MORF with its middle legs removed (paper's
supplementary robot, "by only changing the output dimension from 18 joints
to 12 joints")."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from gymnasium import spaces

from gollum.envs.conditions import Condition
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import MorfEnv
from gollum.envs.morf.gaits import Tripod

REMOVED = ("LM", "RM")
KEPT = tuple(j for j in K.JOINTS if j.split("_")[0] not in REMOVED)
"""The 12 joints driven: LF, LH, RF, RH × TC, CF, FT."""


class AmputatedMorfEnv(MorfEnv):
    """MORF without LM and RM: their lower links are gone (as
    ``Condition(legs_lost=("LM", "RM"))`` always, whatever the condition
    says), their motors hold the standing posture, and the action is the 12
    targets of :data:`KEPT` (``Box(12)``; with ``normalized_actions=True``
    offsets in [−1, 1] from the standing posture). Observation, reward, info
    and conditions as :class:`gollum.envs.morf.env.MorfEnv` (the lost legs'
    dysfunction flags read 1).
    """

    gait = (("LF", "RH"), ("LH", "RF"))
    """Diagonal pairs in anti-phase (a trot): the gait a four-legged body suggests."""
    sides = (("LF", "LH"), ("RF", "RH"))
    """The left and the right legs that are kept."""

    def __init__(
        self,
        terrain: str = "flat",
        slope_deg: float = 0.0,
        frozen: tuple[str, ...] = (),
        legs_lost: tuple[str, ...] = (),
        command: str = "forward",
        **kwargs: Any,  # noqa: ANN401 - MorfEnv's options
    ) -> None:
        super().__init__(terrain, slope_deg, frozen, _with_removed(legs_lost), command, **kwargs)
        self._kept = np.array([K.JOINTS.index(j) for j in KEPT])
        box = self.action_space
        assert isinstance(box, spaces.Box)
        self.action_space = spaces.Box(box.low[self._kept], box.high[self._kept], dtype=box.dtype)

    @property
    def output_spec(self):  # noqa: ANN201 - a gollum.network.OutputSpec
        """The 12 kept joints' spec."""
        return K.output_spec(KEPT)

    def scripted_gait(self) -> Callable[[float], np.ndarray]:
        """The 1 Hz trot of :attr:`gait`, on the 12 kept joints."""
        trot = Tripod(groups=self.gait)
        return lambda t: trot(t)[self._kept]

    def set_condition(self, condition: Condition) -> None:
        """As MORF's, the middle legs staying lost."""
        super().set_condition(replace(condition, legs_lost=_with_removed(condition.legs_lost)))

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:  # type: ignore[override]
        """The 12 targets, the middle legs' motors at the standing posture."""
        a = np.asarray(action, dtype=float)
        if a.shape != (len(KEPT),):
            raise ValueError(
                f"action must have shape ({len(KEPT)},) (one target per kept joint), got {a.shape}"
            )
        full = np.zeros(len(K.JOINTS)) if self._normalized else K.standing_pose().copy()
        full[self._kept] = a
        return super().step(full)


def _with_removed(legs: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(sorted(set(legs) | set(REMOVED)))
