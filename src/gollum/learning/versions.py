"""Learner configs of earlier versions, read as what they meant: the one place.

A run's ``config.json`` holds every field of the :class:`LearnerConfig` of
the version that wrote it (it is the dataclass as a dict), so a field is
missing only from files older than the field. Version 1 (before 2026-12-25)
wrote every field flat (``primary_lr``, ``growth_patience``); version 2
nests the optimisers and growth (``primary.lr``, ``growth.patience``), and
each flat name of version 1 reads as its place now (:data:`RENAMED`). A
file of version 1 is read with each missing field at :data:`BEFORE`'s
value (what a run meant before the field existed) or today's default where
that meant the same; a field it holds that this version retired is dropped
if it holds the one value at which the old run means what a run means now
(:data:`RETIRED`), else it is an error naming it.
"""

from __future__ import annotations

from typing import Any

RENAMED: dict[str, str] = {
    **{
        f"{group}_{x}": f"{group}.{x}"
        for group in ("primary", "supplementary")
        for x in ("lr", "sigma", "sigma_min", "sigma_max")
    },
    "step_clip": "primary.step_clip",
    "supplementary_step_clip": "supplementary.step_clip",
    "supplementary": "supplementary.on",
    "supplementary_links": "supplementary.links",
    **{f"tau_{x}": f"tau.{x}" for x in ("sigma", "sigma_min", "lr", "min", "max")},
    "growth": "growth.rule",
    "growth_patience": "growth.patience",
    "growth_memory": "growth.memory",
    **{
        x: f"growth.{x}"
        for x in ("template_anchor", "transfer", "max_subnetworks", "mismatch_floor")
    },
}
"""Each flat name of version 1 → its dotted place in version 2 (read by
:meth:`gollum.learning.config.LearnerConfig.from_dict`, so ``--set
tau_sigma=0`` and ``--set tau.sigma=0`` are one setting)."""

BEFORE: dict[str, Any] = {
    "supplementary_step_clip": 0.1,  # 9a55b41: the primary's step clip, 0.1, clipped both
    "growth": "paper",  # 25d63d7: the paper's double mismatch …
    "growth_patience": 1,  # … grew at once
    "tau_sigma": 0.0,  # 949cebf: τ fixed
    "encoding": "joint",  # 3463b5b: one W_M column per joint
    "growth_memory": 1,  # 1456d2a: requests for growth counted only in a row
    "template_anchor": 0,  # 50960fe: templates never anchored
}
"""Each field added since the first config format whose absence meant
something other than its default now, with that value (the commit that
added it)."""

RETIRED = {"reset_each_episode": False}
"""Fields that configs of older versions hold and this one does not, each
with the only value at which the old run means what a run means now
(``reset_each_episode``: the network was never reset between episodes
unless asked to, and no profile or preset asked)."""


def current(values: dict[str, Any]) -> dict[str, Any]:
    """``values`` (a learner config's mapping) without its :data:`RETIRED`
    fields; a retired field at another value is an error naming it."""
    for name, kept in RETIRED.items():
        if name in values and values[name] != kept:
            raise ValueError(
                f"LearnerConfig.{name}={values[name]!r} is no longer supported "
                f"(it was retired; only {kept!r} can be read)"
            )
    return {k: v for k, v in values.items() if k not in RETIRED}


def upgraded(values: dict[str, Any]) -> dict[str, Any]:
    """A learner config read from a file of any version: :func:`current`,
    and a file of version 1 (flat: no group is a mapping) with each field it
    lacks at :data:`BEFORE`."""
    flat = not isinstance(values.get("primary"), dict)
    return {**BEFORE, **current(values)} if flat else current(values)
