"""Model-based feed-forward of the exo's joint loop: the torques that hold the exo (and the person) against gravity."""

from __future__ import annotations

import mujoco
import numpy as np

from ..model.options import ExoModel
from ..model.poses import pose_qpos

__all__ = ["gravity_torque"]


def gravity_torque(model: mujoco.MjModel, exo: ExoModel, q: np.ndarray, person: bool = True) -> np.ndarray:
    """Joint torques [N m] that hold the exo and the person still against gravity at poses ``q``.

    ``q`` is (n_samples, n) exo joint angles (the person's joints follow, as in
    :func:`~seasim.exo.model.poses.pose_qpos`). The torque at joint j balances the weight of everything
    distal of it: the exo subtree of j's child link (SEAs and cuffs mounted on it included) and
    the person's segments below the matching human joint, whose axis coincides with the exo's.
    A model-based feed-forward (what a designer with the exo's CAD and the wearer's anthropometry
    would compute), evaluated offline for a reference trajectory. ``person=False``: the exo's own
    weight only (exo weight compensation, ``exo_transparency --weight-comp``).
    """
    q = np.atleast_2d(np.asarray(q, float))
    data = mujoco.MjData(model)
    jids = [model.joint(j.name if hasattr(j, "name") else j).id for j in exo.names]
    child = [model.jnt_bodyid[j] for j in jids]
    human = []
    for name in exo.names:
        h = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "human_" + name)
        human.append(model.jnt_bodyid[h] if h >= 0 and person else -1)
    g = model.opt.gravity.copy()
    out = np.zeros_like(q)
    for k, qk in enumerate(q):
        pose_qpos(model, exo, dict(zip(exo.names, qk)), data)
        for i, j in enumerate(jids):
            p, a = data.xanchor[j], data.xaxis[j]
            tau = 0.0
            for b in (child[i], human[i]):
                if b >= 0:
                    M = model.body_subtreemass[b]
                    tau += float(np.dot(np.cross(data.subtree_com[b] - p, M * g), a))
            out[k, i] = -tau
    return out
