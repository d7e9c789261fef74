"""Reading a URDF with yourdfpy into seasim's own, validated kinematic description.

Everything the builder needs is copied out of yourdfpy's objects into frozen dataclasses
(:mod:`.kinematics`) so that the builder never sees a
half-valid robot. Every problem becomes a :class:`~seasim.errors.SeasimError` naming the
element: malformed XML, unexpanded xacro, a link or joint that is referenced but missing, a
moving link without a positive mass, an unsupported joint type, a number that is not finite or
not physical (raw checks: :mod:`.raw`).

What real URDFs contain is handled, not refused: a ``world`` root link (its one ``fixed`` or
``floating`` joint becomes the root pose and the base), massless or inertia-less links on fixed
joints (merged into the parent, :mod:`.fixed_links`), ``<mimic>`` joints (joint equalities),
the limit of a continuous joint, a ``<mujoco>`` block (passed through or refused).
"""

from __future__ import annotations

import dataclasses
import io
import os
import warnings
from pathlib import Path

import numpy as np

from ..errors import SeasimError, check
from ..model import mat2quat
from .fixed_links import merge_frame_links
from .kinematics import GeomInfo, JointInfo, Kinematics, LinkInfo, MimicInfo
from .raw import check_raw, expand_xacro, ignored_tags, mujoco_block, xacro_marker

__all__ = ["load_urdf", "MAX_LINKS", "MIN_MOMENT_RATIO"]

MAX_LINKS = 5000
"""Most links a URDF may have (a bound on the work; a 1000-link chain builds)."""


def _read(source, text, xacro: bool):
    label = str(source)
    if text is not None:
        return label, text, None
    path = Path(source)
    check(path.is_file(), "urdf", label, "an existing URDF file")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise SeasimError("urdf", label, f"a readable UTF-8 URDF file ({exc})") from None
    if xacro and xacro_marker(text):
        text = expand_xacro(path)
    return label, text, str(path.resolve().parent)


def _geoms(link, used: set) -> list:
    geoms = []
    for kind_list, is_col in ((link.visuals, False), (link.collisions, True)):
        for i, item in enumerate(kind_list):
            g = item.geometry
            if g is None:
                continue
            origin = item.origin if item.origin is not None else np.eye(4)
            gname = item.name or f"{link.name}_{'collision' if is_col else 'visual'}{i}"
            if gname in used:
                base = f"{link.name}_{gname}"
                gname, k = base, 1
                while gname in used:
                    gname, k = f"{base}{k}", k + 1
            used.add(gname)
            if g.box is not None:
                kind, size, mesh = "box", tuple(float(x) for x in g.box.size), None
            elif g.cylinder is not None:
                kind, size, mesh = "cylinder", (float(g.cylinder.radius), float(g.cylinder.length)), None
            elif g.sphere is not None:
                kind, size, mesh = "sphere", (float(g.sphere.radius),), None
            elif g.mesh is not None:
                sc = g.mesh.scale if g.mesh.scale is not None else 1.0
                kind, size, mesh = (
                    "mesh",
                    tuple(float(x) for x in np.broadcast_to(np.asarray(sc, float), (3,))),
                    g.mesh.filename,
                )
            else:
                continue
            geoms.append(
                GeomInfo(
                    gname, kind, size, tuple(float(x) for x in origin[:3, 3]), mat2quat(origin[:3, :3]), is_col, mesh
                )
            )
    return geoms


def _link(link, used: set) -> LinkInfo:
    geoms = tuple(_geoms(link, used))
    inertial = link.inertial
    if inertial is not None and inertial.mass is not None:
        origin = inertial.origin if inertial.origin is not None else np.eye(4)
        Rin = origin[:3, :3]
        I = np.asarray(inertial.inertia if inertial.inertia is not None else np.zeros((3, 3)), float)
        return LinkInfo(
            link.name, float(inertial.mass), tuple(float(x) for x in origin[:3, 3]), Rin @ I @ Rin.T, geoms, True
        )
    return LinkInfo(link.name, 0.0, (0.0, 0.0, 0.0), np.zeros((3, 3)), geoms, False)


def _joint(j) -> JointInfo:
    origin = j.origin if j.origin is not None else np.eye(4)
    axis = np.asarray(j.axis if j.axis is not None else (1.0, 0.0, 0.0), float)
    if j.type not in ("fixed", "floating"):
        norm = float(np.linalg.norm(axis))
        check(norm > 1e-9, f"urdf joint {j.name!r} axis", tuple(axis), "a non-zero vector")
        axis = axis / norm
    lower = upper = None
    lim = j.limit
    if j.type in ("revolute", "prismatic"):
        check(
            lim is not None and lim.lower is not None and lim.upper is not None,
            f"urdf joint {j.name!r} limit",
            None,
            "<limit lower=... upper=...> (revolute/prismatic)",
        )
    if (
        j.type in ("revolute", "prismatic", "continuous")
        and lim is not None
        and lim.lower is not None
        and lim.upper is not None
        and (j.type != "continuous" or lim.lower < lim.upper)
    ):
        lower, upper = float(lim.lower), float(lim.upper)
        check(lower < upper, f"urdf joint {j.name!r} limit", (lower, upper), "lower < upper")
    return JointInfo(
        j.name,
        j.type,
        j.parent,
        j.child,
        np.asarray(origin[:3, 3], float),
        np.asarray(origin[:3, :3], float),
        axis,
        lower,
        upper,
    )


def _strip_world(root_name, links, joints, notes):
    """A ``world`` root (the ROS/Gazebo convention): its one joint gives the robot's pose and base."""
    world = links[root_name]
    out = [j for j in joints.values() if j.parent == root_name]
    check(
        len(out) == 1 and out[0].type in ("fixed", "floating") and not world.geoms and world.mass == 0,
        "urdf link 'world'",
        [f"{j.name} ({j.type})" for j in out],
        "a massless 'world' root without geoms and with one fixed or floating joint to the robot",
    )
    j = out[0]
    del links[root_name], joints[j.name]
    notes.append(
        f"root link 'world' is the world: the robot's root {j.child!r} is "
        f"{'welded to it' if j.type == 'fixed' else 'free (floating joint)'} at the joint's origin"
    )
    return j.child, tuple(float(x) for x in j.pos), j.rot, ("fixed" if j.type == "fixed" else "free")


def load_urdf(
    source: os.PathLike | str, text: str | None = None, xacro: bool = False, merge_frames: bool = True
) -> Kinematics:
    """Load and validate a URDF file (or URDF ``text``, ``source`` then only names it).

    Parameters
    ----------
    source : path
    text : str, optional
    xacro : bool
        Expand an unexpanded xacro file with the ``xacro`` package (else it is refused, named).
    merge_frames : bool
        Merge massless / inertia-less links on fixed joints into their parents.

    Raises
    ------
    SeasimError
        Naming the file or the element for: unreadable or malformed XML, unexpanded xacro, a
        joint whose parent or child link does not exist, a link claimed by two joints, a loop, an
        unsupported joint type, a non-unit axis, a number that is not finite or not physical, a
        moving link without a positive mass or with a non-physical inertia.
    """
    import xml.etree.ElementTree as ET

    import yourdfpy

    label, text, source_dir = _read(source, text, xacro)
    marker = xacro_marker(text)
    check(
        marker is None,
        "urdf",
        label,
        f"a plain URDF: this file has unexpanded xacro ({marker}); expand it with "
        "`xacro FILE > robot.urdf` or pass --xacro (needs the xacro package)",
    )
    try:
        root = ET.fromstring(text.encode() if isinstance(text, str) else text)
    except ET.ParseError as exc:
        raise SeasimError("urdf", label, f"well-formed XML ({exc})") from None
    check(len(root.findall("link")) <= MAX_LINKS, "urdf links", len(root.findall("link")), f"at most {MAX_LINKS} links")
    check_raw(root, label)
    extra, notes = mujoco_block(root)
    notes = list(notes)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            urdf = yourdfpy.URDF.load(
                io.BytesIO(text.encode() if isinstance(text, str) else text),
                build_scene_graph=False,
                build_collision_scene_graph=False,
                load_meshes=False,
                load_collision_meshes=False,
            )
    except RecursionError:
        raise SeasimError("urdf", label, "a URDF yourdfpy can read (it recursed too deep)") from None
    except Exception as exc:  # yourdfpy raises many types (lxml, ValueError, its URDFError)
        raise SeasimError("urdf", label, f"a URDF yourdfpy can read ({type(exc).__name__}: {exc})") from None
    robot = urdf.robot
    used: set = set()
    links = {link.name: _link(link, used) for link in robot.links}
    joints, children = {}, {}
    for j in robot.joints:
        check(
            j.child not in children,
            f"urdf link {j.child!r}",
            f"child of {children.get(j.child)!r} and {j.name!r}",
            "a link with exactly one parent joint (a tree)",
        )
        children[j.child] = j.name
        joints[j.name] = _joint(j)
    roots = [n for n in links if n not in children]
    check(len(roots) == 1, "urdf root link", roots, "exactly one link that is no joint's child (a single tree)")
    root_name, root_pos, root_rot, base_hint = roots[0], (0.0, 0.0, 0.0), np.eye(3), None
    if root_name == "world":
        root_name, root_pos, root_rot, base_hint = _strip_world(root_name, links, joints, notes)
    for j in joints.values():
        check(
            j.type != "floating",
            f"urdf joint {j.name!r} type",
            j.type,
            "floating only as the one joint from a 'world' root link (use --base free for a floating base)",
        )
    # tree order (parents before children), without recursion
    by_parent: dict = {}
    for j in joints.values():
        by_parent.setdefault(j.parent, []).append(j.name)
    ordered, frontier, k = {}, [root_name], 0
    while k < len(frontier):
        for jn in by_parent.get(frontier[k], []):
            ordered[jn] = joints[jn]
            frontier.append(joints[jn].child)
        k += 1
    check(
        len(ordered) == len(joints),
        "urdf joints",
        sorted(set(joints) - set(ordered)),
        "joints reachable from the root link (no loops)",
    )
    mimics, idle = [], []
    for j in robot.joints:
        if j.mimic is not None and j.name in ordered:
            check(
                ordered.get(j.mimic.joint) is not None,
                f"urdf joint {j.name!r} mimic",
                j.mimic.joint,
                "a joint of the tree",
            )
            if ordered[j.name].type == "fixed" or ordered[j.mimic.joint].type == "fixed":
                idle.append(f"{j.name} -> {j.mimic.joint}")
                continue
            mimics.append(
                MimicInfo(
                    j.name,
                    j.mimic.joint,
                    float(j.mimic.multiplier if j.mimic.multiplier is not None else 1.0),
                    float(j.mimic.offset if j.mimic.offset is not None else 0.0),
                )
            )
    if idle:
        notes.append(
            f"<mimic> with a fixed joint on either side ignored (a fixed joint does not move): {', '.join(idle[:8])}"
        )
    ignored = ignored_tags(root)
    if ignored:
        notes.append(ignored)
    kin = Kinematics(
        robot.name or "robot",
        root_name,
        links,
        ordered,
        source_dir,
        root_pos,
        root_rot,
        tuple(mimics),
        extra,
        base_hint,
        (),
        None if source_dir is None else str(Path(source).resolve()),
    )
    if merge_frames:
        kin, merged = merge_frame_links(kin)
        if merged:
            notes.append(
                f"{len(merged)} massless frame link(s) on fixed joints merged into their parents "
                f"(sites kept): {', '.join(merged[:8])}{' ...' if len(merged) > 8 else ''}"
            )
    _check_masses(kin)
    kin = _positive_inertias(kin, notes)
    return dataclasses.replace(kin, notes=tuple(notes))


MIN_MOMENT_RATIO = 1e-4
"""A principal moment of inertia below this fraction of the largest is raised to it (MuJoCo needs them > 0)."""


def _positive_inertias(kin: Kinematics, notes: list) -> Kinematics:
    """Raise zero principal moments (thin-rod inertias such as izz = 0) so that MuJoCo accepts them."""
    links, fixed = dict(kin.links), []
    for name, link in kin.links.items():
        if link.mass <= 0 or not link.inertia.any():
            continue
        ev, V = np.linalg.eigh(0.5 * (link.inertia + link.inertia.T))
        floor = MIN_MOMENT_RATIO * ev.max()
        if ev.min() < floor:
            links[name] = dataclasses.replace(link, inertia=V @ np.diag(np.maximum(ev, floor)) @ V.T)
            fixed.append(name)
    if fixed:
        notes.append(
            f"{len(fixed)} link(s) with a zero principal moment of inertia raised to {MIN_MOMENT_RATIO:g} of "
            f"their largest (MuJoCo needs positive moments): {', '.join(fixed[:8])}"
        )
    return dataclasses.replace(kin, links=links)


def _check_masses(kin: Kinematics) -> None:
    """Every body that carries a joint (or declares an <inertial>) needs a mass and a physical inertia."""
    for name, link in kin.links.items():
        j = kin.joint_of_child(name)
        moving = j is not None and j.type != "fixed"
        if link.has_inertial or moving:
            check(
                link.mass > 0 and np.isfinite(link.mass),
                f"urdf link {name!r} mass",
                link.mass,
                "a mass > 0 kg (every link that moves, or that declares an <inertial>, needs one)",
            )
            if not moving and not link.inertia.any():
                continue  # a point mass welded to its parent: MuJoCo accepts it
            ev = np.linalg.eigvalsh(0.5 * (link.inertia + link.inertia.T))
            check(
                np.all(np.isfinite(ev))
                and ev.min() >= -1e-12 * max(ev.max(), 1e-30)
                and ev.max() > 0
                and ev.max() <= ev.sum() - ev.max() + 1e-9 * ev.max() + 1e-12,
                f"urdf link {name!r} inertia",
                tuple(float(x) for x in ev),
                "a positive semi-definite inertia whose principal moments satisfy the triangle inequality",
            )
