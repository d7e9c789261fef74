"""Constraint-consistent poses of the exo: the robot's (:func:`seasim.urdf.scene.pose_qpos`), the person following."""

from __future__ import annotations

import mujoco
import numpy as np

from ...urdf.robot import RobotModel
from ...urdf.scene import pose_qpos as robot_qpos
from ...urdf.scene import set_pose

__all__ = ["pose_qpos", "HUMAN_PREFIX"]

HUMAN_PREFIX = "human_"
"""The person's joint of the exo joint ``J`` is ``human_J``."""


def pose_qpos(model: mujoco.MjModel, exo: RobotModel, q: dict, data: mujoco.MjData | None = None) -> np.ndarray:
    """A constraint-consistent qpos with the exo joints at ``q`` (name -> angle), springs relaxed.

    The SEA coordinates follow analytically (pin angle, nut x_m = L(q) - L(q_mid), rotor
    x_m / c); the person's joints copy the exo's and the cuffs are relaxed. Joints not in
    ``q`` stay at 0. Writes into ``data.qpos`` when ``data`` is given.
    """
    qpos = robot_qpos(model, exo, q)
    for name, val in q.items():
        hid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, HUMAN_PREFIX + name)
        if hid >= 0:
            qpos[model.jnt_qposadr[hid]] = val
    if data is not None:
        set_pose(model, data, qpos)
    return qpos
