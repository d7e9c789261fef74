"""MJCF sections of the person inside the exo: the human tree, the cuffs and their couplings.

Human segments are a second tree under the pelvis (rigid harness: the pelvis is held by the
body-weight-support frame), with their own hinges aligned with the exo's, and each exo thigh,
shank and foot holds a cuff: a small body on slide springs (the strap and soft tissue)
pinned to the human segment by a ``connect``. The in-plane springs' deflections are the sensed
interaction forces. The third, lateral spring (along the joint axes) is the strap's lateral
compliance: without it the connect's lateral row would act on no joint (every joint of both legs
is a hinge about that axis), a redundant row carrying an arbitrary force.
"""

from __future__ import annotations

import numpy as np

from ..errors import check
from .mjcf import comment, mat2quat, num, sub, vec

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


def human_tree(parent, kin, person, knee_misalignment=(0.0, 0.0)) -> None:
    """The person's pelvis (rigid to the exo pelvis) and two legs of hinged Winter segments.

    ``knee_misalignment`` (x, z, m, thigh frame) moves the person's knee axis off the exo's; the
    person's shank cuff site and ankle are moved back by as much, so that at q = 0 they sit where
    the exo's are (the cuffs relaxed) and only flexion reveals the misalignment."""
    P = person
    comment(
        parent,
        f"The person: Winter (2009) table 4.1 scaled to {P.mass} kg, {P.height} m. The pelvis "
        f"({P.pelvis_mass:.2f} kg) is strapped rigidly to the exo pelvis (harness).",
    )
    pelvis = sub(parent, "body", name="human_pelvis", childclass="human")
    sub(pelvis, "inertial", pos="0 0 0.05", mass=num(P.pelvis_mass), diaginertia="0.1 0.1 0.1")
    sub(
        pelvis,
        "geom",
        {"name": "human_pelvis_geom", "class": "human", "type": "box", "size": "0.08 0.13 0.07", "pos": "0 0 0.05"},
    )
    for side in _SIDES:
        _human_leg(pelvis, kin, P, side, knee_misalignment)


def _human_leg(parent, kin, P, side: str, knee_misalignment=(0.0, 0.0)) -> None:
    body = parent
    d_thigh = np.array([knee_misalignment[0], 0.0, knee_misalignment[1]], float)
    d_shank = kin.joint_of_child(f"shank_{side}").rot.T @ d_thigh  # the same offset in the shank frame
    for stem in CUFFS:
        link = f"{stem}_{side}"
        j = kin.joint_of_child(link)
        seg = P.segment(HUMAN_SEGMENTS[stem])
        pos = np.asarray(j.pos, float) + (d_thigh if stem == "shank" else -d_shank if stem == "foot" else 0.0)
        if stem == "shank" and d_thigh.any():
            comment(
                body, f"Knee axis misaligned by ({num(d_thigh[0])}, {num(d_thigh[2])}) m from the exo's (thigh frame)."
            )
        body = sub(body, "body", name=f"human_{link}", pos=vec(pos), quat=vec(mat2quat(j.rot)))
        if stem == "foot":
            com = (seg.length * 0.5 - 0.06 * P.height / 1.75, 0.0, -0.6 * P.ankle_height)
            geom = {"type": "box", "size": vec((seg.length / 2, P.foot_width / 2, P.ankle_height / 3)), "pos": vec(com)}
            inertia = (seg.inertia[2], seg.inertia[0], seg.inertia[1])  # long axis is x for the foot
        else:
            com = (0.0, 0.0, -seg.com)
            geom = {"type": "capsule", "size": "0.05", "fromto": f"0 0 -0.03 0 0 {num(-seg.length + 0.03)}"}
            inertia = seg.inertia
        sub(body, "inertial", pos=vec(com), mass=num(seg.mass), diaginertia=vec(inertia))
        sub(
            body,
            "joint",
            {
                "name": f"human_{j.name}",
                "class": "human",
                "axis": vec(j.axis),
                "range": f"{num(j.lower - 0.2)} {num(j.upper + 0.2)}",
            },
        )
        sub(body, "geom", {"name": f"human_{link}_geom", "class": "human", **geom})
        site = np.asarray(cuff_point(kin, link), float) - (d_shank if stem == "shank" else 0.0)
        sub(body, "site", name=f"human_{link}_cuff", pos=vec(site))


def cuff_body(parent, kin, link: str, cuff) -> None:
    """The cuff on exo link ``link``: a strap body on two in-plane slide springs and a lateral one."""
    cn = f"cuff_{link}"
    body = sub(parent, "body", name=cn, pos=vec(cuff_point(kin, link)), childclass="cuff")
    sub(body, "inertial", pos="0 0 0", mass=num(cuff.mass), diaginertia="1e-5 1e-5 1e-5")
    sub(body, "joint", {"name": f"{cn}_x", "class": "cuff", "axis": "1 0 0"})
    sub(body, "joint", {"name": f"{cn}_z", "class": "cuff", "axis": "0 0 1"})
    comment(body, "Lateral strap compliance (along the joint axes): the bind's lateral row holds this joint.")
    sub(body, "joint", {"name": f"{cn}_y", "class": "cuff", "axis": "0 1 0"})
    if cuff.welded:
        comment(
            body,
            f"Rotational compliance, {cuff.rot_stiffness} N m/rad about each axis: the bind is a weld, and "
            "each of its rotation rows holds one of these hinges (no redundant row).",
        )
        for ax, vec_ in (("ry", "0 1 0"), ("rx", "1 0 0"), ("rz", "0 0 1")):
            sub(body, "joint", {"name": f"{cn}_{ax}", "class": "cuff_rot", "axis": vec_})
    sub(body, "geom", {"name": f"{cn}_strap", "class": "cuff", "size": "0.06 0.012"})
    sub(body, "site", name=f"{cn}_pin", pos="0 0 0")


def person_defaults(default, options) -> None:
    """Default classes ``human`` and ``cuff``."""
    cp, ts = options.cuff, options.timestep
    kp, kv = options.human_servo
    human = sub(default, "default", {"class": "human"})
    sub(human, "joint", type="hinge", damping=num(options.human_joint_damping))
    sub(human, "geom", contype="0", conaffinity="0", group="0", rgba="0.85 0.70 0.60 0.6", mass="0")
    sub(human, "site", size="0.005", rgba="0.2 0.8 0.8 1", group="4")
    comment(human, f'The person\'s "muscles" for exo_transparency: a joint servo, {kp} N m/rad, {kv} N m s/rad.')
    sub(human, "position", kp=num(kp), kv=num(kv), ctrlrange="-3 3", forcerange="-200 200")
    cuff = sub(default, "default", {"class": "cuff"})
    comment(cuff, f"Strap + soft tissue: {cp.stiffness} N/m, {cp.damping} N s/m (assumptions, README step 5).")
    sub(cuff, "joint", type="slide", stiffness=num(cp.stiffness), damping=num(cp.damping))
    sub(cuff, "geom", type="cylinder", contype="0", conaffinity="0", group="1", rgba="0.1 0.3 0.7 0.5", mass="0")
    sub(cuff, "site", size="0.005", rgba="0.2 0.2 0.9 1", group="4")
    sub(cuff, "equality", solref=f"{num(2 * ts)} 1", solimp="0.9999 0.9999 0.001 0.5 2")
    if cp.welded:
        sub(
            sub(cuff, "default", {"class": "cuff_rot"}),
            "joint",
            type="hinge",
            stiffness=num(cp.rot_stiffness),
            damping=num(cp.rot_damping),
        )


def person_equalities(equality, cuff=None) -> None:
    """Each cuff pinned (``connect``) or, with rotational stiffness, welded to its human segment."""
    kind = "weld" if cuff is not None and cuff.welded else "connect"
    for side in _SIDES:
        for stem in CUFFS:
            sub(
                equality,
                kind,
                {
                    "name": f"cuff_{stem}_{side}_bind",
                    "class": "cuff",
                    "site1": f"cuff_{stem}_{side}_pin",
                    "site2": f"human_{stem}_{side}_cuff",
                },
            )


def person_actuators(actuator) -> None:
    """The person's joint servos (off unless exo_transparency drives them)."""
    for side in _SIDES:
        for jt in _JOINTS:
            sub(actuator, "position", {"name": f"human_{jt}_{side}", "class": "human", "joint": f"human_{jt}_{side}"})


def person_sensors(sensor, cuff=None) -> None:
    """Cuff load cells (strap deflection and rate; with rotational stiffness the sagittal rotation ``ry``
    too) and the person's joint angles."""
    comment(sensor, "Cuff load cells: strap deflection (force = -k * deflection) and its rate.")
    axes = ("x", "z", "ry") if cuff is not None and cuff.welded else ("x", "z")
    for side in _SIDES:
        for stem in CUFFS:
            for ax in axes:
                sub(sensor, "jointpos", name=f"cuff_{stem}_{side}_{ax}_pos", joint=f"cuff_{stem}_{side}_{ax}")
                sub(sensor, "jointvel", name=f"cuff_{stem}_{side}_{ax}_vel", joint=f"cuff_{stem}_{side}_{ax}")
    for side in _SIDES:
        for jt in _JOINTS:
            sub(sensor, "jointpos", name=f"human_{jt}_{side}_pos", joint=f"human_{jt}_{side}")
