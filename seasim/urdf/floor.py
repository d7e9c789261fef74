"""The robot and the floor: the lowest geom point, the starting height that clears it, a loud check.

A model whose feet start under the floor is not a bad start, it is a wrong experiment: MuJoCo
pushes the penetrating geoms out with large contact forces (an exo 22.5 cm underground gained
448 J in 0.1 s unpowered). So the import computes the base height from the geometry, and checks
every geom of the robot against the floor at the starting pose.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..errors import check

__all__ = ["lowest_point", "check_above_floor", "auto_height", "FLOOR_TOLERANCE"]

FLOOR_TOLERANCE = 1e-4
"""How far a geom may start below z = 0 before the check fails, m."""
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


def lowest_point(model: mujoco.MjModel, data: mujoco.MjData) -> tuple:
    """(z [m], geom name) of the lowest bounding-box corner of the robot's geoms (the world's own excluded)."""
    low, name = np.inf, None
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == 0:
            continue
        c, h = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        pts = data.geom_xpos[g] + (c + _CORNERS * h) @ data.geom_xmat[g].reshape(3, 3).T
        z = float(pts[:, 2].min())
        if z < low:
            low, name = z, mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
    return low, name


def check_above_floor(model: mujoco.MjModel, data: mujoco.MjData, field: str = "--base-height") -> float:
    """Fail loudly (naming the geom and its depth) if any geom starts below the floor; returns the lowest z."""
    low, name = lowest_point(model, data)
    check(
        low >= -FLOOR_TOLERANCE,
        field,
        round(float(data.xpos[1, 2]), 4) if model.nbody > 1 else None,
        f"a base height at which every geom starts above the floor (geom {name!r} starts at z = {low:.4f} m); "
        "give a larger --base-height, or leave it out to have it computed",
    )
    return low


def auto_height(low: float, clearance: float, placed: bool) -> float:
    """``--base-height auto``: the root height (m) that puts the lowest geom point ``low`` (at height 0)
    ``clearance`` above the floor; 0 when a ``world`` root link ``placed`` the robot with every geom above it.
    """
    if not math.isfinite(low):
        return 1.0
    if placed and low >= 0.0:
        return 0.0
    height = float(-low + clearance)
    check(-3 <= height <= 3, "--base-height", round(height, 4), "metres in [-3, 3] (computed from the geoms)")
    return height
