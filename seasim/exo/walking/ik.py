"""Sagittal-plane leg geometry of the exo and its inverse kinematics (hip, knee, ankle).

Angles follow the exo's signs (:mod:`seasim.exo.control.gait`): hip and knee positive = flexion, ankle
positive = dorsiflexion; the pelvis pitch (``pelvis_pitch``, about +y) positive = forward lean.
An absolute segment angle ``a`` (about +y, 0 = pointing straight down) gives the segment
direction ``(-sin a, -cos a)`` in (x, z); thigh ``a_t = pitch - q_hip``, shank ``a_s = a_t + q_knee``,
foot ``a_f = a_s - q_ankle`` (0 = sole level).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import check

__all__ = ["LegGeometry", "leg_geometry", "leg_ik"]


@dataclass(frozen=True)
class LegGeometry:
    """Lengths of one exo leg from its URDF (derived)."""

    thigh: float
    """Hip to knee, m."""
    shank: float
    """Knee to ankle, m."""
    ankle_height: float
    """Ankle joint above the sole's underside with the foot level, m."""
    heel: float
    """Heel (rear edge of the sole) ahead of the ankle, m (negative: behind)."""
    toe: float
    """Toe (front edge of the sole) ahead of the ankle, m."""

    @property
    def reach(self) -> float:
        """Hip to ankle with the knee straight, m."""
        return self.thigh + self.shank


def leg_geometry(model, exo, side: str = "l") -> LegGeometry:
    """The leg lengths from ``exo.kin`` and the sole box of the compiled ``model``."""
    kin = exo.kin
    knee, ankle = kin.joints[f"knee_{side}"], kin.joints[f"ankle_{side}"]
    g = model.geom(f"foot_{side}_sole")
    cx, cz = float(model.geom_pos[g.id][0]), float(model.geom_pos[g.id][2])
    hx, hz = float(model.geom_size[g.id][0]), float(model.geom_size[g.id][2])
    return LegGeometry(float(np.linalg.norm(knee.pos)), float(np.linalg.norm(ankle.pos)), -(cz - hz), cx - hx, cx + hx)


def leg_ik(geom: LegGeometry, hip_x, hip_z, pitch, ankle_x, ankle_z, foot_angle=0.0, clamp: bool = False):
    """Joint angles (q_hip, q_knee, q_ankle) that put the ankle at (ankle_x, ankle_z) with the foot at ``foot_angle``.

    The knee bends forward (q_knee >= 0). Arrays broadcast; positions in m, angles in rad.
    ``foot_angle`` is about +y (positive: toe down). With ``clamp`` a target beyond reach is pulled
    in along the hip-ankle line to 1 mm inside it (for references computed online).

    Raises
    ------
    SeasimError
        Without ``clamp``, when a target lies beyond the straight leg's reach (names the worst distance).
    """
    dx = np.asarray(ankle_x, float) - np.asarray(hip_x, float)
    dz = np.asarray(ankle_z, float) - np.asarray(hip_z, float)
    D = np.hypot(dx, dz)
    l1, l2 = geom.thigh, geom.shank
    if clamp:
        D = np.minimum(D, l1 + l2 - 1e-3)
    check(
        bool(np.all(D < l1 + l2 - 1e-6)),
        "gait plan",
        f"hip-ankle distance up to {float(D.max()):.4f} m",
        f"targets within the leg's reach {l1 + l2:.4f} m (lower the pelvis or shorten the steps)",
    )
    beta = np.arctan2(-dx, -dz)
    cos_k = (l1 * l1 + l2 * l2 - D * D) / (2 * l1 * l2)
    q_knee = np.pi - np.arccos(np.clip(cos_k, -1.0, 1.0))
    alpha1 = np.arccos(np.clip((l1 * l1 + D * D - l2 * l2) / (2 * l1 * D), -1.0, 1.0))
    a_t = beta - alpha1
    a_s = a_t + q_knee
    q_hip = np.asarray(pitch, float) - a_t
    q_ankle = a_s - np.asarray(foot_angle, float)
    return q_hip, q_knee, q_ankle
