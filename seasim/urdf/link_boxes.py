"""Where a link has material: oriented boxes around its geoms, for placing SEA pins on it.

The boxes of a link are those of its ``<collision>`` geoms, else of its ``<visual>`` geoms, else
its inertia-equivalent box at the centre of mass (the box of the link's mass with its principal
moments, capped by the span of its frames), else a 5 cm box at the link origin. A cylinder's
or a sphere's box is the one inscribed in it. A mesh's box is the bounding box of the converted
(scaled) mesh; a mesh that was not found is its stand-in box (:mod:`.meshes`).
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .kinematics import Kinematics

__all__ = ["Box", "link_boxes", "distance_outside"]

_FALLBACK_HALF = 0.025
"""Half size of the box of a link with neither geoms nor inertia, m."""


@dataclass(frozen=True)
class Box:
    """An oriented box in a link frame."""

    center: np.ndarray
    """Centre, m."""
    rot: np.ndarray
    """3x3 orientation (columns: the box axes)."""
    half: np.ndarray
    """Half sizes along the box axes, m."""

    def moved(self, pos: np.ndarray, rot: np.ndarray) -> "Box":
        """This box expressed in a frame where the link frame sits at ``pos`` with orientation ``rot``."""
        return Box(pos + rot @ self.center, rot @ self.rot, self.half)

    def corners(self) -> np.ndarray:
        """(8, 3) corners."""
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        return self.center + (signs * self.half) @ self.rot.T


def _quat_mat(quat) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(quat, float))
    return m.reshape(3, 3)


def _mesh_bounds(data: bytes) -> tuple:
    import trimesh

    mesh = trimesh.load(io.BytesIO(data), file_type="stl", force="mesh", process=False)
    lo, hi = np.asarray(mesh.bounds, float)
    return 0.5 * (lo + hi), 0.5 * (hi - lo)


def _geom_box(g, plan) -> Box | None:
    R = _quat_mat(g.quat)
    pos = np.asarray(g.pos, float)
    if g.kind == "mesh":
        if plan is not None and g.name in plan.primitives:
            return _geom_box(plan.primitives[g.name], None)
        if plan is None or g.name not in plan.meshes:
            return None
        c, half = _mesh_bounds(plan.files[plan.assets[plan.meshes[g.name]][0]])
        return Box(pos + R @ c, R, np.maximum(half, 1e-4))
    size = np.asarray(g.size, float)
    half = (  # inscribed in a cylinder or a sphere: a pin inside the box is on the shape
        size / 2
        if g.kind == "box"
        else np.array([size[0] / math.sqrt(2), size[0] / math.sqrt(2), size[1] / 2])
        if g.kind == "cylinder"
        else np.full(3, size[0] / math.sqrt(3))
    )
    return Box(pos, R, np.maximum(half, 1e-4))


def _inertia_box(kin: Kinematics, link: str) -> Box | None:
    """The box of the link's mass with its principal moments, at its COM, no larger than the link's frames span.

    A placeholder inertia (1 kg m^2 on a 2 kg link) would give a box metres wide: each half size is
    capped at half the span of the link origin, COM and child joints, plus :data:`_FALLBACK_HALF`.
    """
    L = kin.links[link]
    I = np.asarray(L.inertia, float)
    if L.mass <= 0 or not I.any():
        return None
    ev, V = np.linalg.eigh(0.5 * (I + I.T))
    sq = 6.0 / L.mass * np.array([ev[1] + ev[2] - ev[0], ev[0] + ev[2] - ev[1], ev[0] + ev[1] - ev[2]])
    pts = np.array([np.zeros(3), np.asarray(L.com, float)] + [np.asarray(j.pos, float) for j in kin.children(link)])
    cap = 0.5 * float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) + _FALLBACK_HALF
    half = np.minimum(0.5 * np.clip(np.sqrt(np.clip(sq, 0.0, None)), 0.01, 2.0), cap)
    return Box(np.asarray(L.com, float), V, half)


def link_boxes(kin: Kinematics, link: str, plan=None) -> tuple:
    """(boxes, source): the :class:`Box` es of ``link`` (link frame) and what they came from.

    ``plan``: the :class:`~seasim.urdf.meshes.MeshPlan` (mesh bounds); None: meshes are skipped.
    ``source`` is ``collision``, ``visual``, ``inertia`` or ``none``.
    """
    L = kin.links[link]
    for source, collision in (("collision", True), ("visual", False)):
        boxes = [b for g in L.geoms if g.collision == collision for b in [_geom_box(g, plan)] if b is not None]
        if boxes:
            return tuple(boxes), source
    box = _inertia_box(kin, link)
    if box is not None:
        return (box,), "inertia"
    return (Box(np.zeros(3), np.eye(3), np.full(3, _FALLBACK_HALF)),), "none"


def distance_outside(boxes, pts: np.ndarray) -> np.ndarray:
    """Distance (m) of each of the (k, 3) points ``pts`` from the union of ``boxes`` (0 inside)."""
    pts = np.atleast_2d(pts)
    best = np.full(len(pts), np.inf)
    for b in boxes:
        local = (pts - b.center) @ b.rot
        excess = np.clip(np.abs(local) - b.half, 0.0, None)
        best = np.minimum(best, np.linalg.norm(excess, axis=1))
    return best
