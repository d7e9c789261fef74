"""URDF + mount specification (+ person) -> MJCF, with one bench SEA chain per mounted joint.

The model is built as an XML tree (:mod:`xml.etree.ElementTree`, helpers in :mod:`.mjcf`), one
section per module: the robot's bodies (:mod:`.tree`), the SEA chains and their equalities,
motors and sensors (:mod:`.sea_chain`), the person and the cuffs (:mod:`.person_tree`), and the
default classes (here). Names from the URDF are attribute values of tree elements, so the
serializer escapes them: they can never become markup.

The nut's zero is the actuator length at mid joint range (the nut joint's ``ref`` holds the
offset at q = 0), so x_m stays within the nut travel over the whole range.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from ..errors import check
from ..rig.model import DEFAULT_TIMESTEP, INTEGRATORS
from .anthropometry import Anthropometry
from .mjcf import comment, num, sub, to_string, vec
from .moment_arm import MomentArm
from .mount import moment_arms
from .person_tree import (
    CUFFS,
    HUMAN_SEGMENTS,
    check_layout,
    cuff_body,
    human_tree,
    person_actuators,
    person_defaults,
    person_equalities,
    person_sensors,
)
from .scene import compile_model, pose_qpos, scene_xml
from .sea_chain import sea_actuators, sea_body, sea_equalities, sea_sensors, sea_tendons
from .tree import BASES, kinematic_tree
from .urdf import Kinematics

__all__ = [
    "ExoOptions",
    "CuffParams",
    "ExoModel",
    "build",
    "scene_xml",
    "compile_model",
    "pose_qpos",
    "HUMAN_SEGMENTS",
    "CUFFS",
]


@dataclass(frozen=True)
class CuffParams:
    """Compliance of one cuff (strap + soft tissue), the same in both in-plane directions."""

    stiffness: float = 10.0e3
    """Translational stiffness, N/m. seasim assumption (README step 5), not a measured value."""
    damping: float = 100.0
    """Translational damping, N/(m/s). seasim assumption (README step 5)."""
    mass: float = 0.05
    """Strap mass, kg."""
    rot_stiffness: float = 0.0
    """Rotational stiffness of the cuff about each axis, N m/rad. 0: a point attachment (a pin: the
    segment turns freely in the cuff); > 0: the cuff is welded to the segment through three hinge
    springs of this stiffness. seasim assumption, no measured value."""
    rot_damping: float = 0.0
    """Rotational damping of the cuff about each axis, N m s/rad (with ``rot_stiffness`` > 0)."""

    def validate(self) -> "CuffParams":
        for f in ("stiffness", "damping", "mass"):
            v = getattr(self, f)
            check(isinstance(v, (int, float)) and math.isfinite(v) and v > 0, f"CuffParams.{f}", v, "a number > 0")
        for f in ("rot_stiffness", "rot_damping"):
            v = getattr(self, f)
            check(
                isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v <= 1e4,
                f"CuffParams.{f}",
                v,
                "a number in [0, 1e4]",
            )
        check(
            self.rot_stiffness > 0 or self.rot_damping == 0,
            "CuffParams.rot_damping",
            self.rot_damping,
            "0 when rot_stiffness is 0 (a pinned cuff has no rotational spring)",
        )
        return self

    @property
    def welded(self) -> bool:
        """The cuff holds the segment's rotation (rotational stiffness > 0)."""
        return self.rot_stiffness > 0


@dataclass(frozen=True)
class ExoOptions:
    """How the exo model is built and simulated."""

    timestep: float = DEFAULT_TIMESTEP
    """Physics timestep, s (the bench's 1e-4 s)."""
    integrator: str = "implicitfast"
    """MuJoCo integrator."""
    base_height: float = 1.0
    """Height of the root link (pelvis) above the floor, m (added to the URDF's own root pose)."""
    base: str = "bws"
    """How the root link is held: ``bws`` (the body-weight-support frame, rigid), ``fixed`` (welded
    to the world) or ``free`` (a free joint); see :data:`seasim.exo.tree.BASES`."""
    person: Anthropometry | None = None
    """The person inside (None: exo alone)."""
    cuff: CuffParams = field(default_factory=CuffParams)
    """Cuff compliance."""
    knee_misalignment: tuple = (0.0, 0.0)
    """Offset of the person's knee axis from the exo's, both knees, m, in the thigh frame (x forward, z
    up); the person's shank cuff and ankle keep their places at q = 0 (the cuffs are relaxed there)."""
    joint_damping: float = 0.1
    """Viscous friction of each exo joint bearing, N m s/rad (seasim assumption)."""
    human_joint_damping: float = 1.0
    """Passive damping of each human joint, N m s/rad (seasim assumption, README step 4)."""
    human_servo: tuple = (300.0, 15.0)
    """Human joint "muscle" servo (stiffness N m/rad, damping N m s/rad) used by exo_transparency."""
    name: str = "exo"
    """MJCF model name."""

    def validate(self) -> "ExoOptions":
        check(self.integrator in INTEGRATORS, "integrator", self.integrator, "one of " + ", ".join(INTEGRATORS))
        check(
            isinstance(self.timestep, float) and 1e-6 <= self.timestep <= 1e-3,
            "timestep",
            self.timestep,
            "a number of seconds in [1e-6, 1e-3]",
        )
        check(
            isinstance(self.base_height, (int, float)) and -3.0 <= self.base_height <= 3.0,
            "base_height",
            self.base_height,
            "metres in [-3, 3]",
        )
        check(self.base in BASES, "base", self.base, "one of " + ", ".join(BASES))
        if self.person is not None:
            self.person.validate()
        self.cuff.validate()
        km = self.knee_misalignment
        check(
            isinstance(km, tuple)
            and len(km) == 2
            and all(isinstance(v, (int, float)) and math.isfinite(v) and abs(v) <= 0.05 for v in km),
            "knee_misalignment",
            km,
            "two offsets (x, z) in metres, each within +-0.05",
        )
        return self


@dataclass(frozen=True)
class ExoModel:
    """The generated MJCF and what is needed to interpret it."""

    xml: str
    """The robot MJCF (no floor, light or camera: see :func:`scene_xml`)."""
    kin: Kinematics
    """The URDF it came from."""
    mounts: tuple
    """The :class:`SEAMount` of each SEA, in actuator order."""
    arms: MomentArm
    """r(q) of the SEAs, in the same order."""
    options: ExoOptions
    """Build options."""
    nut_ref: np.ndarray
    """Nut position at q = 0 (x_m = L(q) - L(q_mid) with the springs relaxed), m."""
    q_mid: np.ndarray
    """Mid-range joint angle of each SEA's joint (where x_m = 0), rad."""

    @property
    def names(self) -> tuple:
        return tuple(m.name for m in self.mounts)

    @property
    def prefixes(self) -> tuple:
        return tuple(m.prefix for m in self.mounts)

    @property
    def has_person(self) -> bool:
        return self.options.person is not None


def _exo_defaults(default, options, screw_ratio: float) -> None:
    ts = options.timestep
    exo = sub(default, "default", {"class": "exo"})
    sub(exo, "joint", type="hinge", damping=num(options.joint_damping))
    sub(
        sub(exo, "default", {"class": "visual"}),
        "geom",
        contype="0",
        conaffinity="0",
        group="2",
        rgba="0.6 0.62 0.66 1",
        mass="0",
    )
    comment(exo, "Soles touch only the floor (contype 2 / conaffinity 1 vs the floor's 1 / 2).")
    sub(
        sub(exo, "default", {"class": "sole"}),
        "geom",
        contype="2",
        conaffinity="1",
        condim="3",
        friction="1 0.005 0.0001",
        group="3",
        rgba="0.2 0.2 0.2 1",
        mass="0",
    )
    sub(sub(exo, "default", {"class": "marker"}), "site", size="0.006", rgba="0.9 0.2 0.2 1", group="4")
    sea = sub(default, "default", {"class": "sea"})
    comment(sea, "Exact constraints (facts measured for the bench): time constant 2*timestep, impedance 0.9999.")
    sub(sea, "equality", solref=f"{num(2 * ts)} 1", solimp="0.9999 0.9999 0.001 0.5 2")
    sub(sea, "geom", contype="0", conaffinity="0", group="1", mass="0")
    sub(sea, "site", size="0.004", rgba="0.9 0.9 0.2 1", group="4")
    sub(sub(sea, "default", {"class": "pin"}), "joint", type="hinge", damping="0")
    sub(sub(sea, "default", {"class": "housing"}), "geom", type="cylinder", rgba="0.35 0.37 0.40 1")
    comment(sea, f"Rotor + screw: J = (m_m - m_nut) c^2, damping b_m c^2, c = lead / 2 pi = {screw_ratio:.6e} m/rad.")
    rotor = sub(sea, "default", {"class": "rotor"})
    sub(rotor, "joint", type="hinge", axis="1 0 0")
    sub(rotor, "geom", type="cylinder", rgba="0.80 0.45 0.10 1")
    nut = sub(sea, "default", {"class": "nut"})
    sub(nut, "joint", type="slide", axis="1 0 0")
    sub(nut, "geom", type="box", rgba="0.20 0.45 0.80 1")
    comment(
        sea,
        "The spring pair as one slide of stiffness K_s, limited to the spring travel: the springs bottom out "
        "on a hard stop (the exact-constraint settings, not MuJoCo's soft default) at K_s x travel, "
        "which can be below F_max (the paper's SEA: 2367 N < 2600 N).",
    )
    sub(
        sub(sea, "default", {"class": "spring"}),
        "joint",
        type="slide",
        axis="1 0 0",
        limited="true",
        solreflimit=f"{num(2 * ts)} 1",
        solimplimit="0.9999 0.9999 0.001 0.5 2",
    )
    sub(sub(sea, "default", {"class": "end_effector"}), "geom", type="cylinder", rgba="0.20 0.65 0.35 1")
    comment(sea, "The rod eye's axial freedom along pin B (no stiffness: the rod pin's out-of-plane row holds it).")
    sub(sub(sea, "default", {"class": "rod_eye"}), "joint", type="slide", damping="0")
    sub(sub(sea, "default", {"class": "motor"}), "motor")


def _header(root, kin, options) -> None:
    comment(
        root,
        f'Generated by seasim.exo.builder.build from the URDF "{kin.name}" and a mount specification: '
        "edit those, not this file. Derivation of every number: models/exo/README.md.",
    )
    sub(root, "compiler", angle="radian", autolimits="true")
    comment(
        root,
        "The bench's settings: implicitfast, 1e-4 s (resolves K_s on the 0.3 kg end-effector), and "
        "diagexact, without which the screw coupling is ~109 dB wrong.",
    )
    opt = sub(root, "option", timestep=num(options.timestep), integrator=options.integrator)
    sub(opt, "flag", diagexact="enable")


def _assets(root, assets: dict) -> None:
    if assets:
        asset = sub(root, "asset")
        for name, (fname, scale) in sorted(assets.items()):
            sub(asset, "mesh", name=name, file=fname, scale=None if scale is None else vec(scale))


def _urdf_equalities(equality, kin) -> None:
    comment(equality, "Joint locks for the physics checks (inactive; q = polycoef[0] when active).")
    for jn in kin.movable():
        sub(
            equality,
            "joint",
            {"name": f"lock_{jn}", "class": "sea", "joint1": jn, "polycoef": "0 0 0 0 0", "active": "false"},
        )
    for mj in kin.mimics:
        comment(equality, f"URDF mimic: {mj.joint} = {mj.offset} + {mj.multiplier} * {mj.target}.")
        sub(
            equality,
            "joint",
            {
                "name": f"mimic_{mj.joint}",
                "joint1": mj.joint,
                "joint2": mj.target,
                "polycoef": f"{num(mj.offset)} {num(mj.multiplier)} 0 0 0",
            },
        )


def build(
    kin: Kinematics,
    mounts,
    options: ExoOptions = ExoOptions(),
    meshes: dict | None = None,
    assets: dict | None = None,
    primitives: dict | None = None,
) -> ExoModel:
    """Generate the MJCF of ``kin`` with an SEA on each mount.

    Parameters
    ----------
    kin : Kinematics
        From :func:`seasim.exo.urdf.load_urdf`.
    mounts : sequence of SEAMount
        One per actuated joint (validated against ``kin``).
    options : ExoOptions
    meshes : dict, optional
        Geom name -> mesh asset name, for meshes that were resolved.
    assets : dict, optional
        Mesh asset name -> (file name relative to the MJCF, scale (3,) or None).
    primitives : dict, optional
        Geom name -> replacement :class:`~seasim.exo.urdf.GeomInfo` for meshes that were not.

    Raises
    ------
    SeasimError
        Naming the mount, joint or link at fault.
    """
    options.validate()
    mounts = tuple(mounts)
    check(len(mounts) >= 1, "mounts", mounts, "at least one SEA mount")
    names = [m.joint for m in mounts]
    check(len(set(names)) == len(names), "mounts", names, "one SEA per joint")
    for m in mounts:
        m.validate(kin)
    arms = moment_arms(kin, mounts)
    lims = [(kin.joints[m.joint].lower, kin.joints[m.joint].upper) for m in mounts]
    q_mid = np.array([0.5 * (lo + hi) if lo is not None else 0.0 for lo, hi in lims])
    zero = np.zeros(len(mounts))
    L0, r0 = arms.length(zero), arms.r(zero)
    nut_ref = L0 - arms.length(q_mid)
    person = options.person
    if person is not None:
        check_layout(kin)
    by_parent: dict[str, list] = {}
    by_child: dict[str, list] = {}
    for i, m in enumerate(mounts):
        by_parent.setdefault(kin.joints[m.joint].parent, []).append(i)
        by_child.setdefault(kin.joints[m.joint].child, []).append(i)

    def extras(body, name: str, is_root: bool) -> None:
        for i in by_child.get(name, []):
            sub(
                body, "site", {"name": f"{mounts[i].prefix}distal_pin", "class": "marker", "pos": vec(mounts[i].distal)}
            )
        for i in by_parent.get(name, []):
            sub(
                body,
                "site",
                {"name": f"{mounts[i].prefix}proximal_pin", "class": "marker", "pos": vec(mounts[i].proximal)},
            )
            sea_body(body, kin, mounts[i], float(L0[i]), float(r0[i]), float(nut_ref[i]))
        if person is not None and name.rsplit("_", 1)[0] in CUFFS:
            cuff_body(body, kin, name, options.cuff)
        if person is not None and is_root:
            human_tree(body, kin, person, options.knee_misalignment)

    root = ET.Element("mujoco", model=options.name)
    _header(root, kin, options)
    _assets(root, dict(assets or {}))
    default = sub(root, "default")
    _exo_defaults(default, options, mounts[0].params.screw_ratio)
    if person is not None:
        person_defaults(default, options)
    kinematic_tree(sub(root, "worldbody"), kin, options, dict(meshes or {}), dict(primitives or {}), extras)
    equality = sub(root, "equality")
    sea_equalities(equality, mounts)
    _urdf_equalities(equality, kin)
    if person is not None:
        person_equalities(equality, options.cuff)
    sea_tendons(sub(root, "tendon"), mounts)
    actuator = sub(root, "actuator")
    sea_actuators(actuator, mounts)
    if person is not None:
        person_actuators(actuator)
    sensor = sub(root, "sensor")
    sea_sensors(sensor, mounts)
    if person is not None:
        person_sensors(sensor, options.cuff)
    for extra in kin.mujoco_extra:
        comment(root, "Passed through from the URDF's <mujoco> block.")
        root.append(ET.fromstring(extra))
    return ExoModel(to_string(root), kin, mounts, arms, options, nut_ref, q_mid)
