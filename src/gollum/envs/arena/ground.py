"""Apply a terrain and a slope to the compiled MORF scene at run time.

The scene (:func:`gollum.envs.morf.model.build_xml`) holds one rigid plane,
one soft plane and one height field in a static ``ground_frame`` body. A
condition change only edits the compiled model — which geoms collide and
render, their contact parameters, the friction cone (``opt.cone``), the
frame's tilt, the height-field data and the texture — so the robot, the
controller and learning carry on.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from gollum.envs.arena.terrains import (
    ARENA_X,
    ARENA_Y,
    CELL,
    GroundCamera,
    Terrain,
    heights,
    texture,
)

HIDDEN_GROUP = 4
"""Geom group not drawn by the default visual options."""
CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
"""A terrain's friction cone → MuJoCo's ``opt.cone`` value."""
RIGID = {"solref": (0.02, 1.0), "solimp": (0.9, 0.95, 0.001, 0.5, 2.0), "friction": 1.0}


@dataclass(frozen=True)
class Ground:
    """The applied ground: its tilt, the height lookup and the ground camera.

    Attributes:
        terrain: the terrain.
        slope_deg: the slope argument (the terrain's own incline comes on top).
        tilt: total tilt about y (rad); the ground rises toward +x.
        relief: height field (rows along y) or None.
        camera: hue features of the texture under a point.
    """

    terrain: Terrain
    slope_deg: float
    tilt: float
    relief: np.ndarray | None
    camera: GroundCamera

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """World ← ground rotation matrix."""
        c, s = np.cos(self.tilt), np.sin(self.tilt)
        r = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
        r.setflags(write=False)
        return r

    def sunk(self, points: np.ndarray) -> bool:
        """Whether a point (rows of ground-frame x, y, z; a foot's centre)
        lies below the lowest corner of its cell of a rigid height field.

        Contact alone does not take a foot's centre there (the sphere
        would overlap the stones by more than its radius); it gets there
        when MuJoCo's
        height-field collision, which meets a deep penetration with the
        side faces of the field's triangular prisms instead of its top
        (MuJoCo issue #2883, "the contacts we produce for deep penetrations
        are nonsense" in mujoco_warp #831), pulls it in within one step and
        then holds it by friction from every side. Measured on the rough
        paver (terrains, ``full`` seed 4): the healthy gait's deepest foot
        stayed ≥ 2.7 mm above that corner; one step took a foot from 8.7 mm
        above to 1.3 mm below, and it kept sinking to 13 mm at 170 W, stuck
        for 139 episodes.
        """
        floor = self._cell_floor
        if floor is None:
            return False
        ny, nx = floor.shape  # cells of the samples spanning the arena, corner to corner
        (x0, x1), (y0, y1) = ARENA_X, ARENA_Y
        for x, y, z in points.tolist():  # a few feet: scalars beat array calls
            c, r = math.floor((x - x0) * nx / (x1 - x0)), math.floor((y - y0) * ny / (y1 - y0))
            if 0 <= r < ny and 0 <= c < nx and z < floor[r, c]:
                return True
        return False

    @property
    def rigid_relief(self) -> bool:
        """Whether a foot can sink through this ground (:meth:`sunk`)."""
        return self._cell_floor is not None

    @functools.cached_property
    def _cell_floor(self) -> np.ndarray | None:
        """The lowest corner of each cell of a rigid height field; None on
        other ground and on a loose layer (the gravel: meant to be sunk into)."""
        h = self.relief
        if h is None or self.terrain.layer_top > 0.0:
            return None
        return np.minimum.reduce([h[:-1, :-1], h[1:, :-1], h[:-1, 1:], h[1:, 1:]])

    def surface(self, s: float, y: float, radius: float = 0.25) -> float:
        """Highest ground point (in the ground frame) within ``radius`` of (s, y)."""
        if self.terrain.kind == "soft":
            return self.terrain.thickness
        if self.relief is None:
            return 0.0
        r = int(radius / CELL)
        row = int((y - ARENA_Y[0]) / CELL)
        col = int((s - ARENA_X[0]) / CELL)
        patch = self.relief[max(0, row - r) : row + r + 1, max(0, col - r) : col + r + 1]
        return float(patch.max()) if patch.size else 0.0


def _set_geom(m: mujoco.MjModel, name: str, active: bool, visible: bool, params: dict) -> None:
    g = m.geom(name).id
    m.geom_contype[g] = 1 if active else 0
    m.geom_conaffinity[g] = 2 if active else 0
    m.geom_group[g] = 0 if visible else HIDDEN_GROUP
    m.geom_friction[g] = (params["friction"], 0.02, 0.001)
    m.geom_solref[g] = params["solref"]
    m.geom_solimp[g] = params["solimp"]


def _write_relief(m: mujoco.MjModel, h: np.ndarray) -> float:
    """Write ``h`` into the height field; return the geom's z offset (h.min)."""
    hid = m.hfield("relief").id
    adr, n = m.hfield_adr[hid], m.hfield_nrow[hid] * m.hfield_ncol[hid]
    z_range = max(float(h.max() - h.min()), 1e-4)
    m.hfield_data[adr : adr + n] = ((h - h.min()) / z_range).ravel()
    m.hfield_size[hid, 2] = z_range
    return float(h.min())


def _write_texture(m: mujoco.MjModel, rgb: np.ndarray) -> None:
    tid = m.texture("ground").id
    adr, w, h = m.tex_adr[tid], m.tex_width[tid], m.tex_height[tid]
    if rgb.shape != (h, w, 3):
        raise ValueError(f"texture shape {rgb.shape} does not fit the model's {(h, w, 3)}")
    m.tex_data[adr : adr + w * h * 3] = rgb[::-1].ravel()  # MuJoCo stores the top row first


def apply_ground(m: mujoco.MjModel, terrain: Terrain, slope_deg: float) -> Ground:
    """Configure ``m`` for ``terrain`` on ``slope_deg``; return the :class:`Ground`."""
    if not -45.0 <= slope_deg <= 45.0:
        raise ValueError(f"slope must be within ±45°, got {slope_deg}")
    tilted = slope_deg and terrain.tilted_friction is not None
    friction = terrain.tilted_friction if tilted else terrain.friction
    params = {"solref": terrain.solref, "solimp": terrain.solimp, "friction": friction}
    kind = terrain.kind
    _set_geom(
        m,
        "ground_plane",
        kind in ("plane", "soft"),
        kind == "plane",
        params if kind == "plane" else RIGID,
    )
    _set_geom(m, "ground_soft", kind == "soft", kind == "soft", params)
    _set_geom(m, "ground_hfield", kind == "hfield", kind == "hfield", params)
    m.geom("ground_soft").pos[2] = terrain.thickness
    m.opt.cone = CONES[terrain.cone]
    relief = heights(terrain)
    if relief is not None:
        m.geom("ground_hfield").pos[2] = _write_relief(m, relief)
    rgb = texture(terrain)
    _write_texture(m, rgb)
    tilt = float(np.deg2rad(slope_deg + terrain.incline_deg))
    m.body("ground_frame").quat = (np.cos(-tilt / 2), 0.0, np.sin(-tilt / 2), 0.0)
    return Ground(terrain, slope_deg, tilt, relief, GroundCamera(rgb))
