"""URDF + SEA mounts -> a :class:`mujoco.MjSpec`: one body per link, one bench SEA chain per mounted joint.

One section per module: the robot's bodies (:mod:`.tree`), the SEA chains and their equalities,
motors and sensors (:mod:`.sea_chain`, on the model layer's :mod:`seasim.model`), the URDF's
``<mujoco>`` block (:mod:`.mjcf`), the URDF's joint locks and mimics and the default classes
(here). Names from the URDF are attribute values of spec elements: they can never become markup;
the text (``RobotModel.xml``) is MuJoCo's ``to_xml``, which escapes them.

What a caller adds to the robot (the exo's person and cuffs, :mod:`seasim.exo.model.build`) comes
through :class:`RobotHooks`, called at fixed places of the build, so the element order is the same
whatever is added.

The nut's zero is the actuator length at mid joint range (the nut joint's ``ref`` holds the
offset at q = 0), so x_m stays within the nut travel over the whole range.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import check
from ..model import DEFAULT_ACTUATOR, actuator_kind, add_sea_classes, new_spec, spec_text
from ..model import names as N
from ..rig.model import DEFAULT_TIMESTEP, INTEGRATORS
from .kinematics import Kinematics
from .mjcf import add_passthrough
from .moment_arm import MomentArm
from .mount import SEAMount, moment_arms
from .sea_chain import sea_actuators, sea_body, sea_equalities, sea_sensors, sea_tendons
from .tree import BASES, kinematic_tree

__all__ = ["RobotOptions", "RobotModel", "RobotHooks", "build_robot"]


@dataclass(frozen=True)
class RobotOptions:
    """How a URDF robot is built and simulated."""

    timestep: float = DEFAULT_TIMESTEP
    """Physics timestep, s (the bench's 1e-4 s)."""
    integrator: str = "implicitfast"
    """MuJoCo integrator."""
    base_height: float = 1.0
    """Height of the root link (pelvis) above the floor, m (added to the URDF's own root pose)."""
    base: str = "bws"
    """How the root link is held: ``bws`` (the body-weight-support frame, rigid), ``fixed`` (welded
    to the world) or ``free`` (a free joint); see :data:`seasim.urdf.tree.BASES`."""
    joint_damping: float = 0.1
    """Viscous friction of each robot joint bearing, N m s/rad (seasim assumption)."""
    name: str = "exo"
    """MJCF model name."""
    actuator: str = DEFAULT_ACTUATOR
    """What drives each nut: a kind of :data:`seasim.model.ACTUATOR_KINDS` (default: the paper's ideal motor force)."""

    def validate(self) -> "RobotOptions":
        actuator_kind(self.actuator, "actuator")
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
        return self


@dataclass(frozen=True)
class RobotModel:
    """The built robot (a :class:`mujoco.MjSpec`) and what is needed to interpret it."""

    spec: mujoco.MjSpec
    """The robot (no floor, light or camera: see :func:`seasim.urdf.scene.compile_model`); copy it before editing."""
    kin: Kinematics
    """The URDF it came from."""
    mounts: tuple
    """The :class:`~seasim.urdf.mount.SEAMount` of each SEA, in actuator order."""
    arms: MomentArm
    """r(q) of the SEAs, in the same order."""
    options: RobotOptions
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


class RobotHooks:
    """What a caller adds to the robot, each at its fixed place in the build (here: nothing)."""

    def defaults(self, spec: mujoco.MjSpec) -> None:
        """After the robot's and the SEAs' default classes."""

    def body(self, spec: mujoco.MjSpec, body: mujoco.MjsBody, link: str, is_root: bool) -> None:
        """In each link's body, after its SEA pins and chains, before its child links."""

    def equalities(self, spec: mujoco.MjSpec) -> None:
        """After the SEAs' equalities and the URDF's locks and mimics."""

    def actuators(self, spec: mujoco.MjSpec) -> None:
        """After the SEAs' motors and disturbances."""

    def sensors(self, spec: mujoco.MjSpec) -> None:
        """After the SEAs' sensors, before the URDF's ``<mujoco>`` sections."""


def _robot_defaults(spec: mujoco.MjSpec, options: RobotOptions) -> None:
    """Classes ``exo`` (the robot's joints; the name is kept from the exo, every compiled model carries it),
    ``visual``, ``sole``, ``marker`` and the SEA classes."""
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


def _urdf_equalities(spec: mujoco.MjSpec, kin: Kinematics) -> None:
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


def build_robot(
    kin: Kinematics,
    mounts: Iterable[SEAMount],
    options: RobotOptions = RobotOptions(),
    meshes: dict | None = None,
    assets: dict | None = None,
    primitives: dict | None = None,
    files: dict | None = None,
    hooks: RobotHooks | None = None,
) -> RobotModel:
    """Build the spec of ``kin`` with an SEA on each mount.

    Parameters
    ----------
    kin : Kinematics
        From :func:`seasim.urdf.reader.load_urdf`.
    mounts : sequence of SEAMount
        One per actuated joint (validated against ``kin``).
    options : RobotOptions
    meshes : dict, optional
        Geom name -> mesh asset name, for meshes that were resolved.
    assets : dict, optional
        Mesh asset name -> (file name relative to the MJCF, scale (3,) or None).
    primitives : dict, optional
        Geom name -> replacement :class:`~seasim.urdf.kinematics.GeomInfo` for meshes that were not.
    files : dict, optional
        File name (as in ``assets``) -> bytes of the mesh files (the spec's assets).
    hooks : RobotHooks, optional
        What the caller adds (e.g. the exo's person and cuffs).

    Raises
    ------
    SeasimError
        Naming the mount, joint or link at fault.
    """
    options.validate()
    hooks = hooks or RobotHooks()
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
    by_parent: dict[str, list[int]] = {}
    by_child: dict[str, list[int]] = {}
    for i, m in enumerate(mounts):
        by_parent.setdefault(kin.joints[m.joint].parent, []).append(i)
        by_child.setdefault(kin.joints[m.joint].child, []).append(i)

    spec = new_spec(options.name, options.timestep, options.integrator)
    spec.assets = dict(files or {})
    _assets(spec, dict(assets or {}))
    _robot_defaults(spec, options)
    hooks.defaults(spec)
    marker = spec.find_default("marker")

    def extras(body: mujoco.MjsBody, name: str, is_root: bool) -> None:
        for i in by_child.get(name, []):
            body.add_site(
                default=marker, name=mounts[i].prefix + N.DISTAL_PIN_SITE, pos=list(map(float, mounts[i].distal))
            )
        for i in by_parent.get(name, []):
            body.add_site(
                default=marker, name=mounts[i].prefix + N.PROXIMAL_PIN_SITE, pos=list(map(float, mounts[i].proximal))
            )
            sea_body(spec, body, kin, mounts[i], float(L0[i]), float(nut_ref[i]))
        hooks.body(spec, body, name, is_root)

    kinematic_tree(spec, kin, options, dict(meshes or {}), dict(primitives or {}), extras)
    sea_equalities(spec, mounts)
    _urdf_equalities(spec, kin)
    hooks.equalities(spec)
    sea_tendons(spec, mounts)
    sea_actuators(spec, mounts, options.actuator)
    hooks.actuators(spec)
    sea_sensors(spec, mounts)
    hooks.sensors(spec)
    for extra in kin.mujoco_extra:
        add_passthrough(spec, extra)
    return RobotModel(spec, kin, mounts, arms, options, nut_ref, q_mid)
