"""The continual-learning field's strategies on GOLLUM's one network
(:mod:`gollum.learning.strategies.base`), one module each, by name."""

from __future__ import annotations

from typing import Any

from gollum.learning.strategies.base import Factors, Replayed, Strategy
from gollum.learning.strategies.ewc import EWC
from gollum.learning.strategies.packnet import PackNet
from gollum.learning.strategies.rehearsal import Rehearsal

STRATEGIES: dict[str, type[Strategy]] = {
    "none": Strategy,
    "ewc": EWC,
    "packnet": PackNet,
    "rehearsal": Rehearsal,
}
"""``LearnerConfig.strategy`` → its class."""


def make(config: Any, shape: tuple[int, int], seed: int) -> Strategy:  # noqa: ANN401
    """The strategy ``config`` (a LearnerConfig) names, with its constants."""
    return STRATEGIES[config.strategy].from_config(config, shape, seed)


__all__ = ["STRATEGIES", "Factors", "Replayed", "Strategy", "make"]
