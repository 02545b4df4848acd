"""Lost legs (the paper's amputated MORF): which links a leg loses, and the
model's values as built, restored when it comes back."""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

import numpy as np

LOST_MASS_FACTOR = 1e-4
"""A lost leg's femur and tibia keep this share of their mass and inertia
(the dynamics stay well posed; 4.7 kg robot, ≈ 30 mg left per leg)."""


def lower_links(model: Any, leg: str) -> tuple[list[int], list[int]]:
    """Body ids of ``leg``'s femur and tibia, and the ids of their geoms."""
    bodies = [model.body(f"{leg}_{part}").id for part in ("femur", "tibia")]
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] in bodies]
    return bodies, geoms


LINK_FIELDS = ("body_mass", "body_inertia", "geom_contype", "geom_conaffinity", "geom_rgba")


def link_properties(model: Any) -> dict[str, np.ndarray]:
    """The model's masses, inertias, contact and colour flags as built (only
    the lower links' rows are ever restored from them)."""
    return {name: getattr(model, name).copy() for name in LINK_FIELDS}


def apply(
    model: Any,  # noqa: ANN401 - a mujoco.MjModel
    links: dict[str, tuple[list[int], list[int]]],
    intact: dict[str, np.ndarray],
    lost: Collection[str],
) -> float:
    """Every leg's lower links as built (``intact``), then the ``lost`` ones'
    without contact, mass or colour; the mass (kg) the lost links had."""
    for bodies, geoms in links.values():
        for name, values in intact.items():
            rows = bodies if name.startswith("body_") else geoms
            getattr(model, name)[rows] = values[rows]
    for leg in lost:
        bodies, geoms = links[leg]
        model.body_mass[bodies] *= LOST_MASS_FACTOR
        model.body_inertia[bodies] *= LOST_MASS_FACTOR
        model.geom_contype[geoms] = model.geom_conaffinity[geoms] = 0
        model.geom_rgba[geoms, 3] = 0.0
    return sum(float(intact["body_mass"][links[leg][0]].sum()) for leg in set(lost))
