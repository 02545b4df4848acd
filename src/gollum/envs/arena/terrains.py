"""The six terrains of the paper, as MuJoCo ground models with colour.

Each terrain has distinct contact physics and a distinct colour texture. The
texture is an RGB array generated here, written into the model's texture (so
it is what renders) and read back by the ground camera of
:func:`hue_features` (so sensing and pictures agree).

| name            | physics (MuJoCo)                                        | colour            |
|-----------------|---------------------------------------------------------|-------------------|
| flat            | rigid plane, friction 1.0                               | light blue-grey   |
| thin_mat        | soft half-space 20 mm above a rigid plane (≈2 mm sink), | blue              |
|                 | a resistive layer, k 1500 N/m                           |                   |
| thick_sponge    | soft half-space 40 mm above a rigid plane (≈38 mm sink, | yellow            |
|                 | friction 2); a resistive layer, k 600 N/m: feet stuck   |                   |
| rough_paver     | height field: 20×10 cm stones ±3 mm, 8 mm joints 3 mm,  | red-brown stones  |
|                 | stiff contact (:data:`STONE`)                            |                   |
| inclined_paver  | the paver tilted 15° up the walking direction, friction | grey-orange       |
|                 | 0.6 (calibrated, see below)                             |                   |
| gravel          | height field of random 1–3 cm stones, loose: friction   | mottled green-grey|
|                 | 0.2, a soft contact (≈ 1–2 cm sink) and a resistive     |                   |
|                 | 1.5 cm layer, k 2500 N/m (calibrated); pyramidal cones  |                   |

Deformable ground resists a foot inside it (:mod:`gollum.envs.arena.resistance`,
resistive force theory): MuJoCo's soft contact alone only lets the feet
sink, and they walk on what lies under the layer. Soft ground is a soft
plane with priority over a rigid one: MuJoCo gives a
contact the parameters of the geom with the higher ``priority``, and the
sink depth is set by the contact's solref (time constant, damping ratio)
and solimp (impedance, width) — MuJoCo documentation, "Contact parameters".
Height fields are MuJoCo ``hfield`` assets, elevation data scaled to the
field's size.

Calibration (``benchmarks/conditions.py``, docs/environment.md): the frozen
flat-floor gait's inverse-CoT reward on each condition ÷ on the flat floor
should match what the paper's physical robot met. The paper does not give
the inclined paver's angle; its reward fell from 2.5 to 0.6 there, more than
on the 10° board (1.8 → 1.0), so it is modelled steeper and dustier (15°,
friction 0.6: ratio 0.34 vs 0.65 at 10° and 0.9). The paper's robot found
"nearly 0" reward on the gravel field: with the rigid field and friction 0.5
the gait kept 0.80 of its reward (a lower friction alone changes nothing:
the stones' relief grips the feet); loose stones — friction 0.2 and a soft
contact that lets the feet sink between them — give 0.43 with impedance
(0.25, 0.9, 0.006) at ≈ 14× real time (deeper sinks: 0.11 with (0.3, 0.9,
0.02), but ≈ 116 contacts instead of 7 and 5.8× real time). The resistance
of the loose layer to the feet inside it (k 1500 N/m over 1.5 cm) takes it
to 0.16 at the same contact count. Its ≈ 40 contacts a step made gravel
the one condition near the 10× real-time floor (8.9–12.4× with MuJoCo's
elliptic friction cones); it uses pyramidal cones (MuJoCo's default
``cone``, documentation "Solver options": each contact's friction cone as
four edges instead of a quadratic cone), 23–26× real time, recalibrated
to k 2500 N/m: the frozen flat gait's reward ratio 0.14 (0.15 elliptic at
k 1500), the tripod gait 9.8 cm/s (9.9).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Literal

import numpy as np

CELL = 0.01
"""Height-field and texture resolution (m per cell / pixel)."""
ARENA_X = (-0.6, 2.2)
"""Ground extent along the walking direction (m, in the ground's own frame)."""
ARENA_Y = (-0.7, 0.7)
CAMERA_FOOTPRINT = 0.2
"""Side of the ground patch the body's ground camera sees (m)."""


@dataclass(frozen=True)
class Terrain:
    """A ground type.

    Attributes:
        name: the terrain's id.
        kind: ``plane`` (rigid), ``soft`` (soft layer over rigid), ``hfield``.
        friction: sliding friction of the ground (it wins over the feet's).
        thickness: soft layer thickness (m), ``soft`` only.
        solref: contact time constant and damping ratio of the ground.
        solimp: contact impedance of the ground.
        relief: height-field generator, ``paver`` or ``gravel``.
        incline_deg: built-in incline of the terrain itself (deg).
        tilted_friction: friction when the terrain is tilted by a slope (the
            paper's slope platform is another surface than its level floor);
            None keeps ``friction``.
        layer: depth of a height field's loose layer (the stones, m); a
            soft terrain's layer is its ``thickness`` (:attr:`layer_top`).
        resistance: the layer's resistance to a foot inside it, k of
            :mod:`gollum.envs.arena.resistance` (N per metre of depth).
        cone: MuJoCo's friction cone on this ground (its ``opt.cone``):
            ``elliptic``, or ``pyramidal`` where many contacts make the
            elliptic one slow (the gravel).
        hue: mean hue of the texture (0–1).
        hue_spread: standard deviation of the texture's hue.
        saturation: texture saturation.
        value: texture brightness.
    """

    name: str
    kind: Literal["plane", "soft", "hfield"]
    friction: float
    thickness: float = 0.0
    solref: tuple[float, float] = (0.02, 1.0)
    solimp: tuple[float, ...] = (0.9, 0.95, 0.001, 0.5, 2.0)
    relief: Literal["", "paver", "gravel"] = ""
    incline_deg: float = 0.0
    tilted_friction: float | None = None
    layer: float = 0.0
    resistance: float = 0.0
    cone: Literal["elliptic", "pyramidal"] = "elliptic"
    hue: float = 0.5
    hue_spread: float = 0.01
    saturation: float = 0.5
    value: float = 0.7

    @property
    def layer_top(self) -> float:
        """Height of the deformable layer's top above the ground (m): the
        soft layer's thickness, or a height field's loose ``layer``."""
        return self.thickness if self.kind == "soft" else self.layer


STONE = (0.01, 1.0)
"""The pavers' contact (time constant s, damping ratio): stone, the stiffest
contact MuJoCo integrates stably at the 5 ms step (time constant ≥ 2 steps,
MuJoCo documentation "solref"). At MuJoCo's default 0.02 s a learned gait's
feet sank through the height field's top (:meth:`gollum.envs.arena.ground.Ground.sunk`)
in up to 68 of 600 steps (the ten final networks of the terrains' ``full``
and ``ewc`` runs, 30 s each on the rough paver: 203 steps in all); at 0.01 s
in 30 (and 13 of 6 000 on the inclined paver)."""

SLOPE_BOARD_FRICTION = 0.75
"""Friction of the tilted platform of the slope conditions (the flat terrain
at a slope ≠ 0). The paper's robot could not climb 25° ("beyond the robot
capability": it slid backwards) while it walked 10° and 15°; with the level
floor's friction 1.0 the frozen flat gait still climbed 25° (0.35 m in 10 s).
Measured with that gait (5 seeds, inverse-CoT reward ratio to flat on
10° / 15° / 25°): friction 1.0 0.69 / 0.49 / 0.21; 0.8 0.65 / 0.42 / 0.04
(still +0.8 cm/s up 25°); 0.75 0.64 / 0.40 / −0.08 (slides back); 0.6
0.55 / 0.25 / −0.85. Rubber tips on a painted board, μ 0.75."""

SPONGE_RESISTANCE = 600.0
MAT_RESISTANCE = 1500.0
GRAVEL_RESISTANCE = 2500.0
GRAVEL_DEPTH = 0.015
"""Resistance k of each deformable layer (N per metre of depth,
:mod:`gollum.envs.arena.resistance`) and the loose gravel's depth (its stones are
up to 1.5 cm high). Calibrated with the frozen flat-floor gait (5 seeds,
inverse-CoT reward ratio to flat; docs/environment.md), k in N/m:
sponge (4 cm) 50 0.68, 150 0.46, 400 0.18, 600 0.09, 800 0.06; mat 2 cm
500 0.52, 1500 0.18, 1 cm 1500 0.59, 5000 0.21; gravel (1.5 cm) 200 0.43,
600 0.33, 1500 0.16 (elliptic cones); pyramidal cones 1500 0.25, 2500 0.14,
4000 0.06. In resistive force theory the coefficient grows with
the medium's density and grain contact (Li, Zhang & Goldman 2013): the dense
mat and the gravel resist 2.5× more than the open-cell sponge."""


TERRAINS: dict[str, Terrain] = {
    t.name: t
    for t in (
        Terrain(
            "flat",
            "plane",
            1.0,
            tilted_friction=SLOPE_BOARD_FRICTION,
            hue=0.58,
            hue_spread=0.008,
            saturation=0.35,
            value=0.8,
        ),
        Terrain(
            "thin_mat",
            "soft",
            1.0,
            0.020,
            (0.02, 1.0),
            (0.5, 0.9, 0.005, 0.5, 2.0),
            resistance=MAT_RESISTANCE,
            hue=0.64,
            hue_spread=0.01,
            saturation=0.7,
            value=0.7,
        ),
        Terrain(
            "thick_sponge",
            "soft",
            2.0,
            0.040,
            (0.03, 1.0),
            (0.7, 0.95, 0.04, 0.5, 2.0),
            resistance=SPONGE_RESISTANCE,
            hue=0.15,
            hue_spread=0.015,
            saturation=0.8,
            value=0.9,
        ),
        Terrain(
            "rough_paver",
            "hfield",
            0.9,
            solref=STONE,
            relief="paver",
            hue=0.06,
            hue_spread=0.012,
            saturation=0.6,
            value=0.55,
        ),
        Terrain(
            "inclined_paver",
            "hfield",
            0.6,
            solref=STONE,
            relief="paver",
            incline_deg=15.0,
            hue=0.11,
            hue_spread=0.03,
            saturation=0.35,
            value=0.6,
        ),
        Terrain(
            "gravel",
            "hfield",
            0.2,
            0.0,
            (0.05, 1.0),
            (0.25, 0.9, 0.006, 0.5, 2.0),
            relief="gravel",
            layer=GRAVEL_DEPTH,
            resistance=GRAVEL_RESISTANCE,
            cone="pyramidal",
            hue=0.3,
            hue_spread=0.06,
            saturation=0.2,
            value=0.55,
        ),
    )
}


def get_terrain(name: str) -> Terrain:
    """The terrain called ``name``; a clear error listing the known names."""
    try:
        return TERRAINS[name]
    except KeyError:
        raise ValueError(f"unknown terrain {name!r}; choose one of {sorted(TERRAINS)}") from None


def grid_shape() -> tuple[int, int]:
    """(rows along y, columns along x) of height fields and textures."""
    ny = round((ARENA_Y[1] - ARENA_Y[0]) / CELL)
    nx = round((ARENA_X[1] - ARENA_X[0]) / CELL)
    return ny, nx


def paver_heights(rng: np.random.Generator) -> np.ndarray:
    """Running-bond stones 20 × 10 cm, ±3 mm offsets, 8 mm joints 3 mm deep (m).

    Deeper joints (6 mm over a 1 cm grid) make 30° facets on which a standing
    robot creeps downhill on the inclined paver (5.7 cm in 10 s); 3 mm keeps
    it within 2 mm."""
    ny, nx = grid_shape()
    y, x = np.mgrid[0:ny, 0:nx] * CELL
    row = np.floor(y / 0.10).astype(int)
    col = np.floor((x + 0.10 * (row % 2)) / 0.20).astype(int)
    offsets = rng.uniform(-0.003, 0.003, size=(row.max() + 1, col.max() + 1))
    h = offsets[row, col]
    joint = ((y % 0.10) < 0.008) | (((x + 0.10 * (row % 2)) % 0.20) < 0.008)
    return np.where(joint, h - 0.003, h)


def gravel_heights(rng: np.random.Generator) -> np.ndarray:
    """Random stones of 1–3 cm: the maximum of many small domes (m)."""
    ny, nx = grid_shape()
    h = np.zeros((ny, nx))
    n = int(ny * nx * CELL * CELL / 0.0004)  # one stone per 2 × 2 cm
    cy, cx = rng.uniform(0, ny, n), rng.uniform(0, nx, n)
    radius = rng.uniform(0.5, 1.5, n)  # cells
    height = rng.uniform(0.004, 0.015, n)
    for yy, xx, r, z in zip(cy, cx, radius, height, strict=True):
        y0, y1 = max(0, int(yy - r)), min(ny, int(yy + r) + 2)
        x0, x1 = max(0, int(xx - r)), min(nx, int(xx + r) + 2)
        gy, gx = np.mgrid[y0:y1, x0:x1]
        d2 = ((gy - yy) ** 2 + (gx - xx) ** 2) / (r * r + 1e-9)
        dome = z * np.sqrt(np.clip(1 - d2, 0, None))
        h[y0:y1, x0:x1] = np.maximum(h[y0:y1, x0:x1], dome)
    return h


@functools.lru_cache(maxsize=16)
def heights(terrain: Terrain, seed: int = 0) -> np.ndarray | None:
    """Height field of ``terrain`` (rows along y, m), None for planes."""
    rng = np.random.default_rng(seed)
    generator = {"paver": paver_heights, "gravel": gravel_heights}.get(terrain.relief)
    if generator is None:
        return None
    h = generator(rng)
    h.setflags(write=False)
    return h


@functools.lru_cache(maxsize=16)
def texture(terrain: Terrain, seed: int = 0) -> np.ndarray:
    """RGB texture (rows along y, uint8) with the terrain's hue statistics."""
    rng = np.random.default_rng(seed + 1)
    ny, nx = grid_shape()
    coarse = rng.normal(size=(ny // 4 + 1, nx // 4 + 1))
    blotch = np.kron(coarse, np.ones((4, 4)))[:ny, :nx]
    fine = rng.normal(size=(ny, nx))
    hue = terrain.hue + terrain.hue_spread * (0.8 * blotch + 0.6 * fine)
    sat = np.clip(terrain.saturation + 0.03 * fine, 0.25, 1)  # low saturation: ill-defined hue
    val = np.clip(terrain.value + 0.06 * blotch, 0, 1)
    from matplotlib.colors import hsv_to_rgb  # on use: keeps `gollum --help` fast

    rgb = (hsv_to_rgb(np.stack([hue % 1.0, sat, val], axis=-1)) * 255).round().astype(np.uint8)
    rgb.setflags(write=False)
    return rgb


class GroundCamera:
    """Hue mean and standard deviation of the ground under the body.

    Stands for the paper's camera looking at the ground (COG): it reads the
    pixels of the terrain texture in a ``CAMERA_FOOTPRINT`` square centred
    under the body and returns the mean and standard deviation of their hue
    (from summed-area tables, so a query costs four lookups).
    """

    def __init__(self, rgb: np.ndarray) -> None:
        from matplotlib.colors import rgb_to_hsv

        hue = rgb_to_hsv(rgb.astype(float) / 255.0)[..., 0]
        self.hue = hue
        self._sum = np.pad(hue, ((1, 0), (1, 0))).cumsum(0).cumsum(1)
        self._sq = np.pad(hue**2, ((1, 0), (1, 0))).cumsum(0).cumsum(1)
        self._half = round(CAMERA_FOOTPRINT / CELL / 2)

    def features(self, s: float, y: float) -> tuple[float, float]:
        """(hue mean, hue std) at ground coordinates (s along, y across)."""
        ny, nx = self.hue.shape
        h = self._half
        c = int(min(max((s - ARENA_X[0]) / CELL, h), nx - h))
        r = int(min(max((y - ARENA_Y[0]) / CELL, h), ny - h))
        n = 4 * h * h

        def box(t: np.ndarray) -> float:
            return float(t[r + h, c + h] - t[r - h, c + h] - t[r + h, c - h] + t[r - h, c - h])

        mean = box(self._sum) / n
        return mean, float(np.sqrt(max(box(self._sq) / n - mean * mean, 0.0)))
