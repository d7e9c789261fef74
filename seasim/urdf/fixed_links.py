"""Massless or inertia-less links on fixed joints (IMU, camera and foot frames) merged into their parent.

Real URDFs are full of frame links: a ``fixed`` joint to a link with no ``<inertial>``, a zero
mass or a zero inertia. Each is folded into its parent body: its geoms move into the parent's
frame, its mass (if any) joins the parent's by the parallel-axis theorem, its own frame is kept
as a site (``<link>_origin``) and its child joints are re-attached to the parent. Chains of such
links collapse, deepest first.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from ..model import mat2quat

__all__ = ["merge_frame_links", "is_frame_link", "FRAME_INERTIA"]


def _quat2mat(q) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(q, float))
    return R.reshape(3, 3)


FRAME_INERTIA = 1e-10
"""Largest inertia entry (kg m^2) of a link still treated as a point (merged when on a fixed joint)."""


def is_frame_link(link, joint) -> bool:
    """A link on a fixed joint with no mass or no inertia (merged into its parent)."""
    return (
        joint is not None
        and joint.type == "fixed"
        and (link.mass <= 0 or float(np.abs(np.asarray(link.inertia)).max()) <= FRAME_INERTIA)
    )


def _shift(I, m, d) -> np.ndarray:
    d = np.asarray(d, float)
    return np.asarray(I, float) + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))


def _combine(parent, child, p, R):
    """Mass properties of ``parent`` plus ``child`` placed at (p, R) in the parent frame."""
    mc = max(child.mass, 0.0)
    if mc <= 0:
        return parent.mass, parent.com, parent.inertia
    com_c = p + R @ np.asarray(child.com, float)
    I_c = R @ np.asarray(child.inertia, float) @ R.T
    m = parent.mass + mc
    com = (parent.mass * np.asarray(parent.com, float) + mc * com_c) / m
    I = _shift(parent.inertia, parent.mass, np.asarray(parent.com, float) - com) + _shift(I_c, mc, com_c - com)
    return m, tuple(float(x) for x in com), I


def merge_frame_links(kin, keep=()) -> tuple:
    """``(kin', merged)``: ``kin`` with every frame link (:func:`is_frame_link`) folded into its parent.

    ``keep``: link names never merged. ``merged``: the names of the links folded away.
    """
    links = dict(kin.links)
    joints = dict(kin.joints)
    merged = []
    for jn in reversed(list(kin.joints)):  # deepest first (joints are in tree order)
        j = joints[jn]
        child = links[j.child]
        if j.child in keep or not is_frame_link(child, j):
            continue
        parent = links[j.parent]
        p, R = np.asarray(j.pos, float), np.asarray(j.rot, float)
        geoms = list(parent.geoms)
        for g in child.geoms:
            pos = p + R @ np.asarray(g.pos, float)
            quat = mat2quat(R @ _quat2mat(g.quat))
            geoms.append(dataclasses.replace(g, pos=tuple(float(x) for x in pos), quat=quat))
        frames = list(parent.frames) + [(child.name, tuple(float(x) for x in p), mat2quat(R))]
        for name, fpos, fquat in child.frames:
            frames.append(
                (name, tuple(float(x) for x in p + R @ np.asarray(fpos, float)), mat2quat(R @ _quat2mat(fquat)))
            )
        mass, com, inertia = _combine(parent, child, p, R)
        links[j.parent] = dataclasses.replace(
            parent,
            mass=mass,
            com=com,
            inertia=inertia,
            geoms=tuple(geoms),
            frames=tuple(frames),
            has_inertial=parent.has_inertial or mass > 0,
        )
        for cn, cj in list(joints.items()):
            if cj.parent == j.child:
                joints[cn] = dataclasses.replace(cj, parent=j.parent, pos=p + R @ cj.pos, rot=R @ cj.rot)
        del joints[jn]
        del links[j.child]
        merged.append(j.child)
    ordered = {n: joints[n] for n in kin.joints if n in joints}
    return dataclasses.replace(kin, links=links, joints=ordered), tuple(merged)
