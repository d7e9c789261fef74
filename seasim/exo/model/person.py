"""MJCF sections of the person inside the exo: the human tree, the cuffs and their couplings.

Human segments are a second tree under the pelvis (rigid harness: the pelvis is held by the
body-weight-support frame), with their own hinges aligned with the exo's, and each exo thigh,
shank and foot holds a cuff: a small body on slide springs (the strap and soft tissue)
pinned to the human segment by a ``connect``. Built in a :class:`mujoco.MjSpec`. The in-plane springs' deflections are the sensed
interaction forces. The third, lateral spring (along the joint axes) is the strap's lateral
compliance: without it the connect's lateral row would act on no joint (every joint of both legs
is a hinge about that axis), a redundant row carrying an arbitrary force.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...errors import check
from ...model import exact_solref, mat2quat, set_inertial
from ...model.classes import EXACT_SOLIMP
from ...model.sea_elements import add_sensor

__all__ = [
    "HUMAN_SEGMENTS",
    "CUFFS",
    "check_layout",
    "human_tree",
    "cuff_body",
    "person_equalities",
    "person_actuators",
    "person_sensors",
    "person_defaults",
    "cuff_point",
]

HUMAN_SEGMENTS = {"thigh": "thigh", "shank": "leg", "foot": "foot"}
"""Exo link stem -> Winter segment."""

CUFFS = ("thigh", "shank", "foot")
_SIDES = "lr"
_JOINTS = ("hip", "knee", "ankle")


def check_layout(kin) -> None:
    """The person needs the shipped exo's link names."""
    need = ["pelvis"] + [f"{s}_{side}" for side in _SIDES for s in CUFFS]
    missing = [n for n in need if n not in kin.links]
    check(not missing, "person", missing, "the shipped exo layout (pelvis, thigh/shank/foot _l/_r) for a person")


def cuff_point(kin, link: str) -> tuple:
    """Cuff centre in the exo link frame: mid-thigh / mid-shank on the leg axis, instep of the foot."""
    if link.startswith("foot"):
        return (0.07, 0.0, -0.03)
    j = kin.children(link)
    length = float(np.linalg.norm(j[0].pos)) if j else 0.4
    return (0.0, 0.0, -0.5 * length)


_HINGE = mujoco.mjtJoint.mjJNT_HINGE
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE


def _floats(xs) -> list[float]:
    return [float(x) for x in xs]


def human_tree(spec: mujoco.MjSpec, parent: mujoco.MjsBody, kin, person, knee_misalignment=(0.0, 0.0)) -> None:
    """The person's pelvis (rigid to the exo pelvis) and two legs of hinged Winter segments.

    The person: Winter (2009) table 4.1 scaled to the person's mass and height; the pelvis is
    strapped rigidly to the exo pelvis (harness). ``knee_misalignment`` (x, z, m, thigh frame)
    moves the person's knee axis off the exo's; the person's shank cuff site and ankle are moved
    back by as much, so that at q = 0 they sit where the exo's are (the cuffs relaxed) and only
    flexion reveals the misalignment."""
    human = spec.find_default("human")
    pelvis = parent.add_body(name="human_pelvis")
    pelvis.childclass = "human"
    set_inertial(pelvis, person.pelvis_mass, (0.1, 0.1, 0.1), (0.0, 0.0, 0.05))
    pelvis.add_geom(
        default=human,
        name="human_pelvis_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.08, 0.13, 0.07],
        pos=[0.0, 0.0, 0.05],
    )
    for side in _SIDES:
        _human_leg(spec, pelvis, kin, person, side, knee_misalignment)


def _human_leg(spec, parent, kin, P, side: str, knee_misalignment=(0.0, 0.0)) -> None:
    human = spec.find_default("human")
    body = parent
    d_thigh = np.array([knee_misalignment[0], 0.0, knee_misalignment[1]], float)
    d_shank = kin.joint_of_child(f"shank_{side}").rot.T @ d_thigh  # the same offset in the shank frame
    for stem in CUFFS:
        link = f"{stem}_{side}"
        j = kin.joint_of_child(link)
        seg = P.segment(HUMAN_SEGMENTS[stem])
        pos = np.asarray(j.pos, float) + (d_thigh if stem == "shank" else -d_shank if stem == "foot" else 0.0)
        body = body.add_body(name=f"human_{link}", pos=_floats(pos), quat=list(mat2quat(j.rot)))
        if stem == "foot":
            com = (seg.length * 0.5 - 0.06 * P.height / 1.75, 0.0, -0.6 * P.ankle_height)
            inertia = (seg.inertia[2], seg.inertia[0], seg.inertia[1])  # long axis is x for the foot
        else:
            com = (0.0, 0.0, -seg.com)
            inertia = seg.inertia
        set_inertial(body, seg.mass, inertia, com)
        body.add_joint(
            default=human, name=f"human_{j.name}", axis=_floats(j.axis), range=[j.lower - 0.2, j.upper + 0.2]
        )
        geom = body.add_geom(default=human, name=f"human_{link}_geom")
        if stem == "foot":
            geom.type = mujoco.mjtGeom.mjGEOM_BOX
            geom.size = _floats((seg.length / 2, P.foot_width / 2, P.ankle_height / 3))
            geom.pos = _floats(com)
        else:
            geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
            geom.size = [0.05, 0.0, 0.0]
            geom.fromto = [0.0, 0.0, -0.03, 0.0, 0.0, -seg.length + 0.03]
        site = np.asarray(cuff_point(kin, link), float) - (d_shank if stem == "shank" else 0.0)
        body.add_site(default=human, name=f"human_{link}_cuff", pos=_floats(site))


def cuff_body(spec: mujoco.MjSpec, parent: mujoco.MjsBody, kin, link: str, cuff) -> None:
    """The cuff on exo link ``link``: a strap body on two in-plane slide springs and a lateral one.

    The lateral spring (along the joint axes) is held by the bind's lateral row; with rotational
    stiffness the bind is a weld and each of its rotation rows holds one of three hinges
    (no redundant row)."""
    d_cuff = spec.find_default("cuff")
    cn = f"cuff_{link}"
    body = parent.add_body(name=cn, pos=_floats(cuff_point(kin, link)))
    body.childclass = "cuff"
    set_inertial(body, cuff.mass, (1e-5, 1e-5, 1e-5))
    for ax, axis in (("x", (1, 0, 0)), ("z", (0, 0, 1)), ("y", (0, 1, 0))):
        body.add_joint(default=d_cuff, name=f"{cn}_{ax}", axis=_floats(axis))
    if cuff.welded:
        d_rot = spec.find_default("cuff_rot")
        for ax, axis in (("ry", (0, 1, 0)), ("rx", (1, 0, 0)), ("rz", (0, 0, 1))):
            body.add_joint(default=d_rot, name=f"{cn}_{ax}", axis=_floats(axis))
    geom = body.add_geom(default=d_cuff, name=f"{cn}_strap")
    geom.size = [0.06, 0.012, 0.0]
    body.add_site(default=d_cuff, name=f"{cn}_pin")


def person_defaults(spec: mujoco.MjSpec, options) -> None:
    """Default classes ``human`` (joints, the person's "muscle" servos for exo_transparency) and
    ``cuff`` (strap + soft tissue: assumptions, README step 5)."""
    cp, ts = options.cuff, options.timestep
    kp, kv = options.human_servo
    human = spec.add_default("human", spec.default)
    human.joint.type = _HINGE
    human.joint.damping = [float(options.human_joint_damping), 0.0, 0.0]
    human.geom.contype, human.geom.conaffinity, human.geom.group, human.geom.mass = 0, 0, 0, 0.0
    human.geom.rgba = [0.85, 0.70, 0.60, 0.6]
    human.site.size, human.site.rgba, human.site.group = [0.005] * 3, [0.2, 0.8, 0.8, 1.0], 4
    human.actuator.set_to_position(kp=float(kp), kv=float(kv))
    human.actuator.ctrlrange = [-3.0, 3.0]
    human.actuator.forcerange = [-200.0, 200.0]
    cuff = spec.add_default("cuff", spec.default)
    cuff.joint.type = _SLIDE
    cuff.joint.stiffness = [float(cp.stiffness), 0.0, 0.0]
    cuff.joint.damping = [float(cp.damping), 0.0, 0.0]
    cuff.geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
    cuff.geom.contype, cuff.geom.conaffinity, cuff.geom.group, cuff.geom.mass = 0, 0, 1, 0.0
    cuff.geom.rgba = [0.1, 0.3, 0.7, 0.5]
    cuff.site.size, cuff.site.rgba, cuff.site.group = [0.005] * 3, [0.2, 0.2, 0.9, 1.0], 4
    cuff.equality.solref = exact_solref(ts)
    cuff.equality.solimp = EXACT_SOLIMP
    if cp.welded:
        rot = spec.add_default("cuff_rot", cuff)
        rot.joint.type = _HINGE
        rot.joint.stiffness = [float(cp.rot_stiffness), 0.0, 0.0]
        rot.joint.damping = [float(cp.rot_damping), 0.0, 0.0]


def person_equalities(spec: mujoco.MjSpec, cuff=None) -> None:
    """Each cuff pinned (``connect``) or, with rotational stiffness, welded to its human segment."""
    kind = mujoco.mjtEq.mjEQ_WELD if cuff is not None and cuff.welded else mujoco.mjtEq.mjEQ_CONNECT
    d_cuff = spec.find_default("cuff")
    for side in _SIDES:
        for stem in CUFFS:
            eq = spec.add_equality(default=d_cuff, name=f"cuff_{stem}_{side}_bind", type=kind)
            eq.objtype = mujoco.mjtObj.mjOBJ_SITE
            eq.name1, eq.name2 = f"cuff_{stem}_{side}_pin", f"human_{stem}_{side}_cuff"
            eq.data = [0.0] * 10 + [1.0, 0.0]


def person_actuators(spec: mujoco.MjSpec) -> None:
    """The person's joint servos (off unless exo_transparency drives them)."""
    human = spec.find_default("human")
    for side in _SIDES:
        for jt in _JOINTS:
            spec.add_actuator(
                default=human, name=f"human_{jt}_{side}", target=f"human_{jt}_{side}", trntype=mujoco.mjtTrn.mjTRN_JOINT
            )


def person_sensors(spec: mujoco.MjSpec, cuff=None) -> None:
    """Cuff load cells (strap deflection, force = -k * deflection, and rate; with rotational stiffness
    the sagittal rotation ``ry`` too) and the person's joint angles."""
    axes = ("x", "z", "ry") if cuff is not None and cuff.welded else ("x", "z")
    for side in _SIDES:
        for stem in CUFFS:
            for ax in axes:
                add_sensor(spec, f"cuff_{stem}_{side}_{ax}_pos", "jointpos", f"cuff_{stem}_{side}_{ax}")
                add_sensor(spec, f"cuff_{stem}_{side}_{ax}_vel", "jointvel", f"cuff_{stem}_{side}_{ax}")
    for side in _SIDES:
        for jt in _JOINTS:
            add_sensor(spec, f"human_{jt}_{side}_pos", "jointpos", f"human_{jt}_{side}")
