"""MJCF section of the robot itself: one body per URDF link, with its joint, inertia, geoms and sites.

The tree is walked with an explicit stack (no recursion), so a URDF of a thousand links in one
chain builds like a short one. Geoms keep the URDF's split: ``<visual>`` elements become class
``visual`` (no contact), ``<collision>`` elements class ``sole`` (they touch the floor).
"""

from __future__ import annotations

import numpy as np

from ..errors import check
from .mjcf import comment, mat2quat, num, sub, vec

__all__ = ["kinematic_tree", "geom_attrs", "MJ_JOINT_TYPES", "BASES", "MAX_CHAIN"]

MAX_CHAIN = 480
"""Most links in one chain from the root: MuJoCo's XML reader (tinyxml2) nests at most 500 elements."""

MJ_JOINT_TYPES = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slide"}
"""URDF joint type -> MuJoCo joint type (``fixed`` joints make no MuJoCo joint)."""

BASES = ("bws", "fixed", "free")
"""How the root link is held: the body-weight-support frame (rigid, at ``base_height``), welded to
the world at the URDF's own pose (``fixed``), or a free joint (``free``)."""


def _inertial(parent, mass, com, inertia) -> None:
    I = np.asarray(inertia, float)
    if not I.any():
        I = np.eye(3) * max(mass, 1e-6) * 1e-4
    sub(
        parent,
        "inertial",
        pos=vec(com),
        mass=num(mass),
        fullinertia=vec((I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])),
    )


def geom_attrs(g, mesh_asset: str | None = None) -> dict | None:
    """MJCF attributes of :class:`~seasim.exo.urdf.GeomInfo` ``g`` (None: a mesh without an asset)."""
    attrs = {"name": g.name, "class": "sole" if g.collision else "visual"}
    if g.kind == "box":
        attrs.update(type="box", size=vec(np.asarray(g.size) / 2))
    elif g.kind == "cylinder":
        attrs.update(type="cylinder", size=f"{num(g.size[0])} {num(g.size[1] / 2)}")
    elif g.kind == "sphere":
        attrs.update(type="sphere", size=num(g.size[0]))
    elif g.kind == "mesh" and mesh_asset is not None:
        attrs.update(type="mesh", mesh=mesh_asset)
    else:
        return None
    attrs.update(pos=vec(g.pos), quat=vec(g.quat))
    return attrs


def _root_body(worldbody, kin, options):
    pos = np.asarray(kin.root_pos, float) + np.array([0.0, 0.0, options.base_height])
    attrs = {"name": kin.root, "pos": vec(pos), "childclass": "exo"}
    if not np.allclose(kin.root_rot, np.eye(3)):
        attrs["quat"] = vec(mat2quat(kin.root_rot))
    body = sub(worldbody, "body", attrs)
    if options.base == "free":
        comment(body, "Root link: a free joint (floating base).")
        sub(body, "freejoint", name=f"{kin.root}_free")
    elif options.base == "fixed":
        comment(body, "Root link: welded to the world (no joint).")
    else:
        comment(body, "Root link: held by the body-weight-support frame (no joint).")
    comment(body, "Video camera following the exo (and the person) from the side.")
    sub(body, "camera", name="track", mode="trackcom", pos="0 -2.6 -0.3", xyaxes="1 0 0 0 0.1 1")
    return body


def kinematic_tree(worldbody, kin, options, meshes: dict, primitives: dict, extras) -> None:
    """Append the robot's bodies to ``worldbody``.

    Parameters
    ----------
    worldbody : xml.etree.ElementTree.Element
    kin : Kinematics
    options : ExoOptions
        ``base``, ``base_height`` are used.
    meshes : dict
        Geom name -> mesh asset name, for resolved meshes.
    primitives : dict
        Geom name -> replacement :class:`~seasim.exo.urdf.GeomInfo` (a missing mesh's stand-in).
    extras : callable
        ``extras(body, link_name, is_root)``: appends what the link carries besides its own
        content (SEA pins and chains, cuffs, the person), before the child links.
    """
    stack = [(worldbody, kin.root, None, 1)]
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
            body = _root_body(parent, kin, options)
        else:
            body = sub(parent, "body", name=name, pos=vec(joint.pos), quat=vec(mat2quat(joint.rot)))
            if joint.type in MJ_JOINT_TYPES:
                rng = f"{num(joint.lower)} {num(joint.upper)}" if joint.lower is not None else None
                sub(body, "joint", name=joint.name, type=MJ_JOINT_TYPES[joint.type], axis=vec(joint.axis), range=rng)
        if link.mass > 0:
            _inertial(body, link.mass, link.com, link.inertia)
        for g in link.geoms:
            attrs = geom_attrs(primitives.get(g.name, g), meshes.get(g.name))
            if attrs:
                sub(body, "geom", attrs)
        sub(body, "site", {"name": f"{name}_origin", "class": "marker"})
        for frame, pos, quat in getattr(link, "frames", ()):
            sub(body, "site", {"name": f"{frame}_origin", "class": "marker", "pos": vec(pos), "quat": vec(quat)})
        extras(body, name, joint is None)
        for child in reversed(kin.children(name)):
            stack.append((body, child.child, child, depth + 1))
