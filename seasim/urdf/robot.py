"""URDF + mount specification (+ person) -> a :class:`mujoco.MjSpec`, with one bench SEA chain per mounted joint.

One section per module: the robot's bodies (:mod:`.tree`), the SEA chains and their equalities,
motors and sensors (:mod:`.sea_chain`, on the model layer's :mod:`seasim.model`), the person and
the cuffs (:mod:`.person_tree`), the URDF's ``<mujoco>`` block (:mod:`.mjcf`) and the
default classes (here). Names from the URDF are attribute values of spec elements: they can
never become markup; the text (``ExoModel.xml``) is MuJoCo's ``to_xml``, which escapes them.

The nut's zero is the actuator length at mid joint range (the nut joint's ``ref`` holds the
offset at q = 0), so x_m stays within the nut travel over the whole range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from ..errors import check
from ..model import add_sea_classes, new_spec, spec_text
from ..rig.model import DEFAULT_TIMESTEP, INTEGRATORS
from .anthropometry import Anthropometry
from .mjcf import add_passthrough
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
    """The built robot (a :class:`mujoco.MjSpec`) and what is needed to interpret it."""

    spec: mujoco.MjSpec
    """The robot (no floor, light or camera: see :func:`compile_model`); copy it before editing."""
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
    def xml(self) -> str:
        """The robot as MJCF text (``MjSpec.to_xml``)."""
        return spec_text(self.spec)

    @property
    def names(self) -> tuple:
        return tuple(m.name for m in self.mounts)

    @property
    def prefixes(self) -> tuple:
        return tuple(m.prefix for m in self.mounts)

    @property
    def has_person(self) -> bool:
        return self.options.person is not None


def _exo_defaults(spec: mujoco.MjSpec, options) -> None:
    exo = spec.add_default("exo", spec.default)
    exo.joint.type = mujoco.mjtJoint.mjJNT_HINGE
    exo.joint.damping = [float(options.joint_damping), 0.0, 0.0]
    visual = spec.add_default("visual", exo)
    visual.geom.contype, visual.geom.conaffinity, visual.geom.group, visual.geom.mass = 0, 0, 2, 0.0
    visual.geom.rgba = [0.6, 0.62, 0.66, 1.0]
    sole = spec.add_default("sole", exo)  # soles touch only the floor (2 / 1 against its 1 / 2)
    sole.geom.contype, sole.geom.conaffinity, sole.geom.condim = 2, 1, 3
    sole.geom.friction = [1.0, 0.005, 0.0001]
    sole.geom.group, sole.geom.mass = 3, 0.0
    sole.geom.rgba = [0.2, 0.2, 0.2, 1.0]
    marker = spec.add_default("marker", exo)
    marker.site.size, marker.site.rgba, marker.site.group = [0.006, 0.005, 0.005], [0.9, 0.2, 0.2, 1.0], 4
    add_sea_classes(spec, options.timestep, hard_spring_stop=True)


def _assets(spec: mujoco.MjSpec, assets: dict) -> None:
    for name, (fname, scale) in sorted(assets.items()):
        mesh = spec.add_mesh(name=name, file=fname)
        if scale is not None:
            mesh.scale = [float(x) for x in scale]


def _urdf_equalities(spec: mujoco.MjSpec, kin) -> None:
    """Joint locks for the physics checks (inactive; q = polycoef[0] when active), and URDF mimics."""
    sea = spec.find_default("sea")
    for jn in kin.movable():
        eq = spec.add_equality(default=sea, name=f"lock_{jn}", type=mujoco.mjtEq.mjEQ_JOINT, name1=jn)
        eq.data = [0.0] * 10 + [1.0, 0.0]
        eq.active = False
    for mj in kin.mimics:
        eq = spec.add_equality(name=f"mimic_{mj.joint}", type=mujoco.mjtEq.mjEQ_JOINT, name1=mj.joint, name2=mj.target)
        data = [float(x) for x in eq.data]
        data[:5] = [float(mj.offset), float(mj.multiplier), 0.0, 0.0, 0.0]
        eq.data = data


def build(
    kin: Kinematics,
    mounts,
    options: ExoOptions = ExoOptions(),
    meshes: dict | None = None,
    assets: dict | None = None,
    primitives: dict | None = None,
    files: dict | None = None,
) -> ExoModel:
    """Build the spec of ``kin`` with an SEA on each mount.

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
    files : dict, optional
        File name (as in ``assets``) -> bytes of the mesh files (the spec's assets).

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
    L0 = arms.length(zero)
    nut_ref = L0 - arms.length(q_mid)
    person = options.person
    if person is not None:
        check_layout(kin)
    by_parent: dict[str, list] = {}
    by_child: dict[str, list] = {}
    for i, m in enumerate(mounts):
        by_parent.setdefault(kin.joints[m.joint].parent, []).append(i)
        by_child.setdefault(kin.joints[m.joint].child, []).append(i)

    spec = new_spec(options.name, options.timestep, options.integrator)
    spec.assets = dict(files or {})
    _assets(spec, dict(assets or {}))
    _exo_defaults(spec, options)
    if person is not None:
        person_defaults(spec, options)
    marker = spec.find_default("marker")

    def extras(body, name: str, is_root: bool) -> None:
        for i in by_child.get(name, []):
            body.add_site(default=marker, name=f"{mounts[i].prefix}distal_pin", pos=list(map(float, mounts[i].distal)))
        for i in by_parent.get(name, []):
            body.add_site(
                default=marker, name=f"{mounts[i].prefix}proximal_pin", pos=list(map(float, mounts[i].proximal))
            )
            sea_body(spec, body, kin, mounts[i], float(L0[i]), float(nut_ref[i]))
        if person is not None and name.rsplit("_", 1)[0] in CUFFS:
            cuff_body(spec, body, kin, name, options.cuff)
        if person is not None and is_root:
            human_tree(spec, body, kin, person, options.knee_misalignment)

    kinematic_tree(spec, kin, options, dict(meshes or {}), dict(primitives or {}), extras)
    sea_equalities(spec, mounts)
    _urdf_equalities(spec, kin)
    if person is not None:
        person_equalities(spec, options.cuff)
    sea_tendons(spec, mounts)
    sea_actuators(spec, mounts)
    if person is not None:
        person_actuators(spec)
    sea_sensors(spec, mounts)
    if person is not None:
        person_sensors(spec, options.cuff)
    for extra in kin.mujoco_extra:
        add_passthrough(spec, extra)
    return ExoModel(spec, kin, mounts, arms, options, nut_ref, q_mid)
