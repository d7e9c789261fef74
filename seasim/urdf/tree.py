"""The robot itself in the spec: one body per URDF link, with its joint, inertia, geoms and sites.

The tree is walked with an explicit stack (no recursion), so a URDF of a thousand links in one
chain builds like a short one. Geoms keep the URDF's split: ``<visual>`` elements become class
``visual`` (no contact), ``<collision>`` elements class ``sole`` (they touch the floor). Names
from the URDF are attribute values of spec elements: they can never become markup.
"""

from __future__ import annotations

from typing import Callable

import mujoco
import numpy as np

from ..errors import check
from ..model import mat2quat, set_xyaxes
from ..model.spec import GEOM_TYPES
from .kinematics import Kinematics

__all__ = ["kinematic_tree", "add_link_geom", "MJ_JOINT_TYPES", "BASES", "MAX_CHAIN"]

MAX_CHAIN = 480
"""Most links in one chain from the root: MuJoCo's XML reader (tinyxml2) nests at most 500 elements,
and the model's text (``robot.xml``) must read back."""

MJ_JOINT_TYPES = {"revolute": mujoco.mjtJoint.mjJNT_HINGE, "continuous": mujoco.mjtJoint.mjJNT_HINGE}
MJ_JOINT_TYPES["prismatic"] = mujoco.mjtJoint.mjJNT_SLIDE
"""URDF joint type -> MuJoCo joint type (``fixed`` joints make no MuJoCo joint)."""

BASES = ("bws", "fixed", "free")
"""How the root link is held: the body-weight-support frame (rigid, at ``base_height``), welded to
the world at the URDF's own pose (``fixed``), or a free joint (``free``)."""


def _floats(xs) -> list[float]:
    return [float(x) for x in xs]


def _inertial(body, mass, com, inertia) -> None:
    I = np.asarray(inertia, float)
    if not I.any():
        I = np.eye(3) * max(mass, 1e-6) * 1e-4
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = _floats(com)
    body.fullinertia = _floats((I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))


def add_link_geom(spec: mujoco.MjSpec, body: mujoco.MjsBody, g, mesh_asset: str | None = None):
    """Add :class:`~seasim.urdf.kinematics.GeomInfo` ``g`` to ``body``; None (nothing added) for a mesh without an asset.

    Parameters
    ----------
    spec : mujoco.MjSpec
    body : mujoco.MjsBody
    g : GeomInfo
    mesh_asset : str, optional
        The mesh asset of a resolved mesh.
    """
    if g.kind == "box":
        kind, size = "box", np.asarray(g.size) / 2
    elif g.kind == "cylinder":
        kind, size = "cylinder", (g.size[0], g.size[1] / 2, 0.0)
    elif g.kind == "sphere":
        kind, size = "sphere", (g.size[0], 0.0, 0.0)
    elif g.kind == "mesh" and mesh_asset is not None:
        kind, size = "mesh", None
    else:
        return None
    geom = body.add_geom(default=spec.find_default("sole" if g.collision else "visual"), name=g.name)
    geom.type = GEOM_TYPES[kind]
    if size is not None:
        geom.size = _floats(size)
    else:
        geom.meshname = mesh_asset
    geom.pos, geom.quat = _floats(g.pos), _floats(g.quat)
    return geom


def _root_body(spec, kin, options):
    exo = spec.find_default("exo")
    pos = np.asarray(kin.root_pos, float) + np.array([0.0, 0.0, options.base_height])
    body = spec.worldbody.add_body(name=kin.root, pos=_floats(pos))
    body.childclass = "exo"
    if not np.allclose(kin.root_rot, np.eye(3)):
        body.quat = list(mat2quat(kin.root_rot))
    if options.base == "free":  # a floating base; "fixed" and "bws" have no joint
        body.add_freejoint(name=f"{kin.root}_free")
    cam = body.add_camera(default=exo, name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM, pos=[0.0, -2.6, -0.3])
    set_xyaxes(cam, (1, 0, 0, 0, 0.1, 1))  # the video camera following the exo (and the person)
    return body


def kinematic_tree(
    spec: mujoco.MjSpec,
    kin: Kinematics,
    options,
    meshes: dict,
    primitives: dict,
    extras: Callable[[mujoco.MjsBody, str, bool], None],
) -> None:
    """Add the robot's bodies to the spec's world body.

    Parameters
    ----------
    spec : mujoco.MjSpec
        With the ``exo`` classes.
    kin : Kinematics
    options : RobotOptions
        ``base``, ``base_height`` are used.
    meshes : dict
        Geom name -> mesh asset name, for resolved meshes.
    primitives : dict
        Geom name -> replacement :class:`~seasim.urdf.kinematics.GeomInfo` (a missing mesh's stand-in).
    extras : callable
        ``extras(body, link_name, is_root)``: adds what the link carries besides its own
        content (SEA pins and chains, cuffs, the person), before the child links.
    """
    exo, marker = spec.find_default("exo"), spec.find_default("marker")
    stack = [(None, kin.root, None, 1)]
    while stack:
        parent, name, joint, depth = stack.pop()
        check(
            depth <= MAX_CHAIN,
            "urdf chain",
            f"{depth} links from {kin.root!r} to {name!r}",
            f"at most {MAX_CHAIN} links in one chain (MuJoCo's XML reader nests at most 500 elements)",
        )
        link = kin.links[name]
        if joint is None:
            body = _root_body(spec, kin, options)
        else:
            body = parent.add_body(name=name, pos=_floats(joint.pos), quat=list(mat2quat(joint.rot)))
            if joint.type in MJ_JOINT_TYPES:
                j = body.add_joint(default=exo, name=joint.name, type=MJ_JOINT_TYPES[joint.type])
                j.axis = _floats(joint.axis)
                if joint.lower is not None:
                    j.range = [float(joint.lower), float(joint.upper)]
        if link.mass > 0:
            _inertial(body, link.mass, link.com, link.inertia)
        for g in link.geoms:
            add_link_geom(spec, body, primitives.get(g.name, g), meshes.get(g.name))
        body.add_site(default=marker, name=f"{name}_origin")
        for frame, pos, quat in getattr(link, "frames", ()):
            body.add_site(default=marker, name=f"{frame}_origin", pos=_floats(pos), quat=_floats(quat))
        extras(body, name, joint is None)
        for child in reversed(kin.children(name)):
            stack.append((body, child.child, child, depth + 1))
