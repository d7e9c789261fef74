"""The scene around a built exo (floor, light, cameras), compiling it, and constraint-consistent poses."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from ..errors import SeasimError
from .mjcf import comment, sub, to_string, vec
from .mount import mount_vectors

__all__ = ["scene_xml", "compile_model", "pose_qpos"]


def scene_xml(robot_file: str, width: int = 1280, height: int = 720, home_qpos=None) -> str:
    """Scene: includes the robot, adds a floor the soles touch, light, cameras, offscreen size."""
    root = ET.Element("mujoco", model="exo_scene")
    sub(root, "include", file=robot_file)
    sub(root, "statistic", center="0 0 0.6", extent="1.2")
    visual = sub(root, "visual")
    comment(visual, f"Offscreen buffer for headless video up to {width}x{height}.")
    sub(visual, "global", offwidth=str(int(width)), offheight=str(int(height)), azimuth="-90", elevation="-10")
    sub(visual, "headlight", diffuse="0.6 0.6 0.6", ambient="0.3 0.3 0.3", specular="0 0 0")
    asset = sub(root, "asset")
    sub(
        asset,
        "texture",
        name="groundplane",
        type="2d",
        builtin="checker",
        mark="edge",
        rgb1="0.2 0.3 0.4",
        rgb2="0.1 0.2 0.3",
        markrgb="0.8 0.8 0.8",
        width="300",
        height="300",
    )
    sub(
        asset,
        "material",
        name="groundplane",
        texture="groundplane",
        texuniform="true",
        texrepeat="5 5",
        reflectance="0.2",
    )
    world = sub(root, "worldbody")
    sub(world, "light", name="key", pos="0 -2 3", dir="0 1 -1.5", directional="true")
    comment(world, "The floor: contype 1 / conaffinity 2, so only the soles (2 / 1) touch it.")
    sub(
        world, "geom", name="floor", size="0 0 0.05", type="plane", material="groundplane", contype="1", conaffinity="2"
    )
    sub(world, "camera", name="side", pos="0.2 -2.6 0.7", xyaxes="1 0 0 0 0.1 1")
    sub(world, "camera", name="front", pos="2.4 0 0.8", xyaxes="0 1 0 -0.2 0 1")
    if home_qpos is not None:
        sub(sub(root, "keyframe"), "key", name="home", qpos=vec(home_qpos))
    return to_string(root)


def compile_model(exo, width: int = 640, height: int = 480, assets: dict | None = None) -> mujoco.MjModel:
    """Compile the scene of ``exo`` (``assets``: file name -> bytes of its meshes).

    MuJoCo's compile errors become :class:`SeasimError`."""
    files = {"robot.xml": exo.xml.encode(), **(assets or {})}
    try:
        return mujoco.MjModel.from_xml_string(scene_xml("robot.xml", width, height), files)
    except ValueError as exc:
        raise SeasimError("model", exo.options.name, f"a model MuJoCo compiles ({exc})") from None


def pose_qpos(model: mujoco.MjModel, exo, q: dict, data=None) -> np.ndarray:
    """A constraint-consistent qpos with the exo joints at ``q`` (name -> angle), springs relaxed.

    The SEA coordinates follow analytically (pin angle, nut x_m = L(q) - L(q_mid), rotor
    x_m / c); the person's joints copy the exo's and the cuffs are relaxed. Joints not in
    ``q`` stay at 0. Writes into ``data.qpos`` when ``data`` is given.
    """
    qpos = model.qpos0.copy()

    def adr(name):
        return model.jnt_qposadr[_jid(model, name)]

    for name, val in q.items():
        qpos[adr(name)] = val
        hid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "human_" + name)
        if hid >= 0:
            qpos[model.jnt_qposadr[hid]] = val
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
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
    return qpos


def _jid(model, name: str) -> int:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if i < 0:
        raise SeasimError("joint", name, "a joint of the exo model")
    return i
