"""The kinematic description of a robot read from a URDF: frozen, validated dataclasses.

:func:`~seasim.urdf.reader.load_urdf` fills them; the builder (:mod:`seasim.urdf.robot`) only
ever sees these, never yourdfpy's objects.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["GeomInfo", "LinkInfo", "MimicInfo", "JointInfo", "Kinematics"]


@dataclass(frozen=True)
class GeomInfo:
    """One visual or collision shape of a link, in the link frame."""

    name: str
    """Element name (generated when the URDF has none)."""
    kind: str
    """``box``, ``cylinder``, ``sphere`` or ``mesh``."""
    size: tuple
    """Box full sizes [m]; cylinder (radius, length) [m]; sphere (radius,) [m]; mesh scale."""
    pos: tuple
    """Position in the link frame, m."""
    quat: tuple
    """Orientation in the link frame (w, x, y, z)."""
    collision: bool
    """True for a ``<collision>`` element (touches the floor), False for a visual."""
    mesh_file: str | None = None
    """Mesh file as written in the URDF (``mesh`` only)."""


@dataclass(frozen=True)
class LinkInfo:
    """A URDF link: mass properties in its own frame."""

    name: str
    """Link name."""
    mass: float
    """Mass, kg (0 when the URDF gives no ``<inertial>``)."""
    com: tuple
    """Centre of mass in the link frame, m."""
    inertia: np.ndarray
    """3x3 inertia about the COM in the link frame axes, kg m^2."""
    geoms: tuple
    """Its :class:`GeomInfo` shapes."""
    has_inertial: bool
    """Whether the URDF gives an ``<inertial>``."""
    frames: tuple = ()
    """(name, pos (m), quat) of the frame links merged into this one (kept as sites)."""


@dataclass(frozen=True)
class MimicInfo:
    """A URDF ``<mimic>``: ``joint = offset + multiplier * target``."""

    joint: str
    """The mimicking joint."""
    target: str
    """The joint it follows."""
    multiplier: float
    """Gain (rad/rad, m/m)."""
    offset: float
    """Offset, rad or m."""


@dataclass(frozen=True)
class JointInfo:
    """A URDF joint: the child frame's pose in the parent frame and the motion axis."""

    name: str
    """Joint name."""
    type: str
    """URDF type (a key of :data:`JOINT_TYPES`)."""
    parent: str
    """Parent link name."""
    child: str
    """Child link name."""
    pos: np.ndarray
    """Joint origin in the parent link frame, m."""
    rot: np.ndarray
    """3x3 rotation of the child (joint) frame in the parent frame."""
    axis: np.ndarray
    """Unit axis in the child (joint) frame."""
    lower: float | None
    """Lower limit, rad or m (None: unlimited)."""
    upper: float | None
    """Upper limit, rad or m (None: unlimited)."""

    @property
    def axis_parent(self) -> np.ndarray:
        """The joint axis in the parent link frame."""
        return self.rot @ self.axis


@dataclass(frozen=True)
class Kinematics:
    """A validated tree of links and joints, root first."""

    name: str
    """Robot name."""
    root: str
    """Root link (attached to the body-weight-support frame / world)."""
    links: dict
    """Link name -> :class:`LinkInfo`."""
    joints: dict
    """Joint name -> :class:`JointInfo`, in tree order (parents before children)."""
    source_dir: str | None
    """Folder of the URDF file (to resolve relative mesh paths), or None."""
    root_pos: tuple = (0.0, 0.0, 0.0)
    """Pose of the root link in the world, m (from a stripped ``world`` link's joint)."""
    root_rot: np.ndarray = field(default_factory=lambda: np.eye(3))
    """Orientation (3x3) of the root link in the world."""
    mimics: tuple = ()
    """:class:`MimicInfo` couplings (``<mimic>`` joints)."""
    mujoco_extra: tuple = ()
    """MJCF sections (XML text) passed through from the URDF's ``<mujoco>`` block."""
    base_hint: str | None = None
    """``fixed`` or ``free`` when a ``world`` root link said how the robot is held, else None."""
    notes: tuple = ()
    """What the loader did that a user should know (merged links, a stripped world link), one line each."""
    source_file: str | None = None
    """The URDF file, or None."""

    def joint_of_child(self, link: str) -> JointInfo | None:
        """The joint whose child is ``link`` (None for the root)."""
        for j in self.joints.values():
            if j.child == link:
                return j
        return None

    def children(self, link: str) -> list:
        """Joints whose parent is ``link``, in file order."""
        return [j for j in self.joints.values() if j.parent == link]

    def movable(self) -> list:
        """Names of the joints that move (not ``fixed``)."""
        return [n for n, j in self.joints.items() if j.type != "fixed"]
