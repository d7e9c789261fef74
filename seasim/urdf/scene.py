"""The scene around a built robot (the model layer's :data:`~seasim.model.EXO_SCENE`), compiling it,
and constraint-consistent poses."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..errors import SeasimError
from ..model import EXO_SCENE, add_home_key, add_scene, compile_spec, scene_text
from .mount import mount_vectors
from .robot import RobotModel

__all__ = ["scene_spec", "scene_xml", "compile_model", "pose_qpos", "set_pose"]


def scene_spec(
    exo: RobotModel, width: int = 640, height: int = 480, home_qpos=None, assets: dict | None = None
) -> mujoco.MjSpec:
    """A copy of ``exo``'s robot with the exo scene (floor the soles touch, light, cameras, offscreen size).

    Parameters
    ----------
    exo : RobotModel
        The robot (or the exo, :class:`~seasim.exo.model.options.ExoModel`).
    width, height : int
        Offscreen buffer, pixels.
    home_qpos : array_like, optional
        Keyframe ``home``.
    assets : dict, optional
        File name -> bytes of mesh files (added to those the robot's spec holds).

    Returns
    -------
    mujoco.MjSpec
    """
    spec = exo.spec.copy()
    if assets:
        spec.assets = {**spec.assets, **assets}
    if home_qpos is not None:
        add_home_key(spec, home_qpos)
    return add_scene(spec, EXO_SCENE, width, height)


def scene_xml(robot_file: str, width: int = 1280, height: int = 720) -> str:
    """``scene.xml``: includes the robot's file, adds a floor the soles touch, light, cameras, offscreen size."""
    return scene_text(EXO_SCENE, robot_file, width, height)


def compile_model(exo: RobotModel, width: int = 640, height: int = 480, assets: dict | None = None) -> mujoco.MjModel:
    """Compile the scene of ``exo`` (``assets``: file name -> bytes of its meshes).

    MuJoCo's compile errors become :class:`SeasimError`."""
    return compile_spec(scene_spec(exo, width, height, assets=assets), exo.options.name)


def pose_qpos(model: mujoco.MjModel, exo: RobotModel, q: dict, data: mujoco.MjData | None = None) -> np.ndarray:
    """A constraint-consistent qpos with the robot's joints at ``q`` (name -> angle), springs relaxed.

    The SEA coordinates follow analytically (pin angle, nut x_m = L(q) - L(q_mid), rotor
    x_m / c). Joints not in ``q`` stay at 0. Writes into ``data.qpos`` when ``data`` is given.
    The exo's (with the person): :func:`seasim.exo.model.poses.pose_qpos`.
    """
    qpos = model.qpos0.copy()

    def adr(name):
        return model.jnt_qposadr[_jid(model, name)]

    for name, val in q.items():
        qpos[adr(name)] = val
    qj = np.array([qpos[adr(m.joint)] for m in exo.mounts])
    L = exo.arms.length(qj)
    for i, m in enumerate(exo.mounts):
        a, b, n = (np.asarray(v, float) for v in mount_vectors(exo.kin, m))
        cq, sq = math.cos(qj[i]), math.sin(qj[i])
        bq = b * cq + np.cross(n, b) * sq + n * np.dot(n, b) * (1 - cq)
        u0 = (b - a) / np.linalg.norm(b - a)
        u = (bq - a) / np.linalg.norm(bq - a)
        qpos[adr(m.prefix + "pin")] = math.atan2(float(np.dot(n, np.cross(u0, u))), float(np.dot(u0, u)))
        x_m = L[i] - exo.arms.length(exo.q_mid)[i]
        qpos[adr(m.prefix + "nut")] = x_m
        qpos[adr(m.prefix + "motor")] = x_m / m.params.screw_ratio
        qpos[adr(m.prefix + "spring")] = 0.0
    if data is not None:
        set_pose(model, data, qpos)
    return qpos


def set_pose(model: mujoco.MjModel, data: mujoco.MjData, qpos: np.ndarray) -> None:
    """``data`` at rest at ``qpos``, forward kinematics done."""
    data.qpos[:] = qpos
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)


def _jid(model, name: str) -> int:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if i < 0:
        raise SeasimError("joint", name, "a joint of the exo model")
    return i
