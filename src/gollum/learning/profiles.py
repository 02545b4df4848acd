"""Named profiles: the paper's mechanism, the authors' code, and this project's.

A profile is one named set of :class:`LearnerConfig` and
:class:`gollum.network.NetworkConfig` values, chosen with one option
(``gollum learn --profile paper``, ``default_config(..., profile="paper")``)
and recorded in ``config.json``; ``--set`` overrides apply on top of it.

- ``gollum`` (the default): this project's mechanism (docs/learning.md):
  growth on novelty alone with two requests for the same novelty, reuse of
  the nearest skill that holds the feedback (I' retrained to select it),
  helpful transfer, template anchors, every ring linked with every other,
  W_M in the gait encoding and each skill's τ learned.
- ``paper``: the mechanism as the paper writes it (§Neurogenesis, §Dual
  Layer Learning): the double mismatch (value AND observation), growth at
  once (patience 1), a copy of the previously active skill, links only from
  that ring (κ reads as the paper's tree of skills), the paper's return over
  a horizon H and its off-diagonal basis shaping, no template anchors, and
  the paper's motor layer (:data:`gollum.learning.config.PAPER_MOTOR`: one W_M column per joint,
  τ fixed).
- ``authors-code``: where the authors' code differs from the paper, as
  documented per field in :class:`LearnerConfig`: the paper's growth rule,
  the paper's motor layer, returns as the mean reward to the episode's end, σ_M 0.03 in
  [0.001, 0.05], supplementary lr 0.05 with σ 0.001 in [0.0001, 0.005] and
  clip 0.1, bound lr 1. κ grows as in this project (the authors' linking
  was not checked here).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from gollum.learning.config import PAPER_GROWTH, PAPER_MOTOR, LearnerConfig
from gollum.network import NetworkConfig

DEFAULT_PROFILE = "gollum"


@dataclass(frozen=True)
class Profile:
    """One named set of learner and network values."""

    name: str
    learner: dict[str, Any] = field(default_factory=dict)
    network: dict[str, Any] = field(default_factory=dict)

    def configs(
        self, learner: dict[str, Any] | None = None, network: dict[str, Any] | None = None
    ) -> tuple[LearnerConfig, NetworkConfig]:
        """The profile's configs with ``learner`` / ``network`` values on top."""
        lc = LearnerConfig.from_dict({**self.learner, **(learner or {})})
        try:
            nc = replace(NetworkConfig(), **{**self.network, **(network or {})})
        except TypeError as e:
            raise ValueError(f"a NetworkConfig field is unknown or mistyped ({e})") from None
        return lc, nc


PAPER_RULE: dict[str, Any] = {**PAPER_GROWTH, "growth.transfer": "previous"}
"""The paper's growth rule: the double mismatch, at once, a copy of the
previously active skill (also the ``paper-growth`` ablation)."""
PROFILES: dict[str, Profile] = {
    p.name: p
    for p in (
        Profile(DEFAULT_PROFILE),
        Profile(
            "paper",
            {**PAPER_RULE, **PAPER_MOTOR, "growth.template_anchor": 0, "return_mode": "horizon"},
            {"links": "tree", "basis_inhibition": "paper"},
        ),
        Profile(
            "authors-code",
            {
                **PAPER_RULE,
                **PAPER_MOTOR,
                "growth.template_anchor": 0,
                "primary": {"sigma": 0.03, "sigma_max": 0.05},
                "supplementary": {
                    "lr": 0.05,
                    "sigma": 0.001,
                    "sigma_min": 0.0001,
                    "sigma_max": 0.005,
                    "step_clip": 0.1,
                },
                "bound_lr": 1.0,
            },
        ),
    )
}
"""Every profile by name."""


def profile(name: str) -> Profile:
    """The profile ``name`` (a clear error naming the choices)."""
    if name not in PROFILES:
        raise ValueError(f"unknown profile {name!r}; choose one of {', '.join(PROFILES)}")
    return PROFILES[name]
