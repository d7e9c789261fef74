"""The cuffs' interaction with the person during a run: force magnitudes and torques from the logged straps."""

from __future__ import annotations

import numpy as np

from ..model.options import ExoModel
from ..model.person import CUFFS, cuff_point

__all__ = ["cuff_forces", "cuff_torques"]


def cuff_forces(columns: dict, exo: ExoModel) -> dict:
    """Interaction force magnitude [N] of each cuff, from the logged strap deflections and rates."""
    cp = exo.options.cuff
    out = {}
    if not exo.has_person:
        return out
    for s in "lr":
        for c in CUFFS:
            f = [
                cp.stiffness * columns[f"sensor/cuff_{c}_{s}_{ax}_pos"]
                + cp.damping * columns[f"sensor/cuff_{c}_{s}_{ax}_vel"]
                for ax in "xz"
            ]
            out[f"{c}_{s}"] = np.hypot(*f)
    return out


def cuff_torques(columns: dict, exo: ExoModel) -> dict:
    """Interaction torque [N m] of each cuff on the person about its segment's proximal joint axis.

    The strap force on the person, ``-(k q + b qdot)`` along the cuff's in-plane slides (link frame
    x, z), acts at the strap's anchor p (the cuff point moved by the deflection q; link frame, the
    joint at the origin): tau = (p x F) . axis,
    signed like the joint (positive: flexion / dorsiflexion). A pinned cuff transmits no more; a
    welded one (``CuffParams.rot_stiffness`` > 0) adds its sagittal hinge spring's moment
    ``-(k_r q_ry + b_r qdot_ry)`` about the link's y axis.
    """
    cp = exo.options.cuff
    out = {}
    if not exo.has_person:
        return out
    for s in "lr":
        for c in CUFFS:
            link = f"{c}_{s}"
            axis = np.asarray(exo.kin.joint_of_child(link).axis, float)
            p0 = np.asarray(cuff_point(exo.kin, link), float)
            qx, qz = (columns[f"sensor/cuff_{c}_{s}_{ax}_pos"] for ax in "xz")
            px, py, pz = p0[0] + qx, p0[1], p0[2] + qz  # the strap's anchor, deflected
            fx, fz = (
                -(
                    cp.stiffness * columns[f"sensor/cuff_{c}_{s}_{ax}_pos"]
                    + cp.damping * columns[f"sensor/cuff_{c}_{s}_{ax}_vel"]
                )
                for ax in "xz"
            )
            # (p x F) with F = (fx, 0, fz): x = p_y fz, y = p_z fx - p_x fz, z = -p_y fx
            out[link] = axis[0] * py * fz + axis[1] * (pz * fx - px * fz) - axis[2] * py * fx
            if cp.welded:
                out[link] = out[link] - axis[1] * (
                    cp.rot_stiffness * columns[f"sensor/cuff_{c}_{s}_ry_pos"]
                    + cp.rot_damping * columns[f"sensor/cuff_{c}_{s}_ry_vel"]
                )
    return out
