"""The exo + person freed from the world for walking: an MjSpec edit of the built exo.

:func:`walking_model` takes an :class:`~seasim.exo.model.options.ExoModel` (the robot spec the builder
made, pelvis welded to the world) and edits a copy of it with the scene, never touching the
builder:

- the pelvis gets three joints, ``pelvis_x`` (forward slide), ``pelvis_z`` (vertical slide) and
  ``pelvis_pitch`` (hinge about the lateral axis, positive = forward lean), i.e. it is free in the
  sagittal plane. Lateral translation, roll and yaw have no joint: the support frame holds them,
  as on a gait trainer (the exo has no frontal-plane joints, so it could not balance them);
- the head-arms-trunk less the pelvis (:mod:`.hat`, Winter 2009) rides on the person's pelvis;
- body-weight support (BWS): a vertical force on the pelvis slide, ``F = f W - k (z - z_0) - b z'``
  (an affine ``general`` actuator, no control input), W the weight of everything (person + exo):
  with ``k = b = 0`` an ideal force servo, with ``k > 0`` an elastic harness preloaded to f W at
  the planned pelvis height;
- the floor contact of the soles (condim, friction, solref, solimp) and the solver settings that
  keep a stance foot from creeping (elliptic cones, impratio, noslip iterations);
- the exo's ``track`` camera (mode ``trackcom`` on the pelvis: it follows the walker) moved out to
  3.8 m so that the whole person is in view;
- an orientation sensor (IMU) on each exo foot plate, ``foot_<l|r>_imu_quat``;
- every other geom of the person and the exo may touch the floor (contype 4): such a contact is a
  fall, reported by the scenario. Geoms of the foot bodies (exo foot plate, human foot, foot cuff)
  do not collide at all: the exo's sole is the foot's only contact with the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from ...errors import SeasimError, check
from ...urdf.scene import scene_spec
from .hat import hat_remainder

__all__ = ["ContactParams", "BWSParams", "WalkModel", "walking_model", "PELVIS_JOINTS"]

PELVIS_JOINTS = ("pelvis_x", "pelvis_z", "pelvis_pitch")
"""The pelvis joints added for walking, in qpos order."""

FALL_CONTYPE = 4
"""contype of the geoms whose floor contact counts as a fall (the floor's conaffinity gets this bit)."""


@dataclass(frozen=True)
class ContactParams:
    """Sole-floor contact (MuJoCo contact parameters; seasim choices, tuned against creep in stance)."""

    friction: float = 1.0
    """Sliding friction coefficient (rubber sole on a floor: about 1)."""
    condim: int = 3
    """Contact dimensionality: 3 = normal + two tangential directions."""
    timeconst: float = 0.005
    """solref time constant, s (stiffer than MuJoCo's 0.02 s default)."""
    dampratio: float = 1.0
    """solref damping ratio."""
    solimp: tuple = (0.95, 0.99, 0.001, 0.5, 2.0)
    """solimp (d0, d_width, width m, midpoint, power)."""
    cone: str = "elliptic"
    """Friction cone: ``elliptic`` or ``pyramidal``."""
    impratio: float = 10.0
    """Ratio of frictional to normal constraint impedance (> 1 lets friction hold harder)."""
    noslip_iterations: int = 5
    """Iterations of MuJoCo's no-slip post-solver, which removes the soft model's tangential creep."""

    def validate(self) -> "ContactParams":
        check(
            isinstance(self.friction, (int, float)) and 0.05 <= self.friction <= 3,
            "ContactParams.friction",
            self.friction,
            "a friction coefficient in [0.05, 3]",
        )
        check(self.condim in (3, 4, 6), "ContactParams.condim", self.condim, "3, 4 or 6")
        check(
            isinstance(self.timeconst, (int, float)) and 0 < self.timeconst <= 0.1,
            "ContactParams.timeconst",
            self.timeconst,
            "seconds in (0, 0.1]",
        )
        check(
            isinstance(self.dampratio, (int, float)) and 0 < self.dampratio <= 10,
            "ContactParams.dampratio",
            self.dampratio,
            "a ratio in (0, 10]",
        )
        check(
            len(self.solimp) == 5 and 0 < self.solimp[0] <= self.solimp[1] < 1,
            "ContactParams.solimp",
            self.solimp,
            "(d0, d_width, width, midpoint, power) with 0 < d0 <= d_width < 1",
        )
        check(self.cone in ("elliptic", "pyramidal"), "ContactParams.cone", self.cone, "elliptic or pyramidal")
        check(
            isinstance(self.impratio, (int, float)) and 1 <= self.impratio <= 100,
            "ContactParams.impratio",
            self.impratio,
            "a ratio in [1, 100]",
        )
        check(
            isinstance(self.noslip_iterations, int) and 0 <= self.noslip_iterations <= 100,
            "ContactParams.noslip_iterations",
            self.noslip_iterations,
            "an integer in [0, 100]",
        )
        return self


@dataclass(frozen=True)
class BWSParams:
    """Body-weight support: a vertical force on the pelvis, a fraction of the total weight."""

    fraction: float = 0.3
    """Supported fraction f of the weight W of person + exo, in [0, 1]."""
    stiffness: float = 0.0
    """Harness stiffness k about the planned pelvis height, N/m (0: ideal force servo)."""
    damping: float = 0.0
    """Harness damping b, N s/m."""

    def validate(self) -> "BWSParams":
        check(
            isinstance(self.fraction, (int, float)) and 0.0 <= self.fraction <= 1.0,
            "--bws",
            self.fraction,
            "a fraction of body weight in [0, 1]",
        )
        check(
            isinstance(self.stiffness, (int, float)) and 0 <= self.stiffness <= 1e6,
            "--bws-stiffness",
            self.stiffness,
            "N/m in [0, 1e6]",
        )
        check(
            isinstance(self.damping, (int, float)) and 0 <= self.damping <= 1e5,
            "--bws-damping",
            self.damping,
            "N s/m in [0, 1e5]",
        )
        return self


@dataclass(frozen=True)
class WalkModel:
    """Where the walking elements are in the compiled model (derived)."""

    pelvis_qadr: np.ndarray
    """qpos addresses of ``pelvis_x``, ``pelvis_z``, ``pelvis_pitch``."""
    pelvis_dofadr: np.ndarray
    """qvel addresses of the same joints."""
    bws_actuator: int
    """Id of the BWS actuator (its force is ``actuator_force``)."""
    floor: int
    """Geom id of the floor."""
    soles: tuple
    """Geom ids of the left and right soles."""
    feet: tuple
    """Body ids of the exo feet (left, right)."""
    foot_geoms: frozenset
    """Geoms that belong to a foot (their floor contact is not a fall)."""
    mass: float
    """Total mass of person + exo, kg."""
    weight: float
    """Total weight W, N."""
    base_height: float
    """Pelvis (hip joint centre) height at pelvis_z = 0, m."""
    bws: BWSParams = field(default_factory=BWSParams)
    """The BWS settings of the model."""
    contact: ContactParams = field(default_factory=ContactParams)
    """The sole contact settings of the model."""
    foot_imu_adr: np.ndarray = field(default_factory=lambda: np.zeros(2, np.intp))
    """sensordata address of each foot IMU's orientation quaternion (w, x, y, z)."""

    @property
    def bws_force(self) -> float:
        """Nominal support force f W, N."""
        return self.bws.fraction * self.weight


def _subtree(spec_body) -> list:
    out, stack = [], [spec_body]
    while stack:
        b = stack.pop()
        out.append(b)
        stack.extend(b.bodies)
    return out


def walking_model(
    exo, bws: BWSParams = BWSParams(), contact: ContactParams = ContactParams(), width: int = 640, height: int = 480
):
    """``(MjModel, WalkModel, MjSpec)``: the scene of ``exo`` with the pelvis freed for walking (module docstring).

    ``exo`` must carry a person (the HAT rides on ``human_pelvis``). The BWS spring's rest height
    is the pelvis height the exo was built with (``exo.options.base_height``).
    """
    bws, contact = bws.validate(), contact.validate()
    check(exo.has_person, "person", None, "an exo built with a person (the trunk rides on the person's pelvis)")
    spec = scene_spec(exo, width, height)  # a copy: the exo's own spec is not edited
    pelvis = spec.body(exo.kin.root)
    check(pelvis is not None and not pelvis.joints, "exo root", exo.kin.root, "a root link without joints")
    for name, kind, axis in (
        ("pelvis_x", mujoco.mjtJoint.mjJNT_SLIDE, (1, 0, 0)),
        ("pelvis_z", mujoco.mjtJoint.mjJNT_SLIDE, (0, 0, 1)),
        ("pelvis_pitch", mujoco.mjtJoint.mjJNT_HINGE, (0, 1, 0)),
    ):
        j = pelvis.add_joint(name=name, type=kind, axis=axis)
        j.armature = 0.0
    # head, arms, trunk on the person's pelvis
    hp = spec.body("human_pelvis")
    hat = hat_remainder(exo.options.person)
    trunk = hp.add_body(name="human_trunk", pos=(0.0, 0.0, 0.0))
    trunk.mass = hat.mass
    trunk.ipos = (0.0, 0.0, hat.com_height)
    trunk.inertia = hat.inertia
    trunk.explicitinertial = True
    trunk.add_geom(
        name="human_trunk_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=(0.10, 0.17, hat.length / 2),
        pos=(0.0, 0.0, 0.07 + hat.length / 2),
        rgba=(0.85, 0.70, 0.60, 0.6),
        contype=0,
        conaffinity=0,
        group=0,
        mass=0.0,
    )
    trunk.add_geom(
        name="human_head_geom",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=(0.10, 0, 0),
        pos=(0.0, 0.0, 0.07 + hat.length + 0.16),
        rgba=(0.85, 0.70, 0.60, 0.6),
        contype=0,
        conaffinity=0,
        group=0,
        mass=0.0,
    )
    # the video camera that follows the walker: further out, to show the whole person with the trunk
    cam = spec.camera("track")
    if cam is not None:
        cam.pos = (0.0, -3.8, -0.1)
    # floor and sole contact
    floor = spec.geom("floor")
    floor.conaffinity = 2 | FALL_CONTYPE
    foot_bodies = set()
    for side in "lr":
        for root in (spec.body(f"foot_{side}"), spec.body(f"human_foot_{side}")):
            foot_bodies.update(b.name for b in _subtree(root))
    solref = (contact.timeconst, contact.dampratio)
    for side in "lr":
        g = spec.geom(f"foot_{side}_sole")
        g.condim, g.friction = contact.condim, (contact.friction, 0.005, 0.0001)
        g.solref, g.solimp = solref, tuple(contact.solimp)
    for g in spec.geoms:
        if g.name == "floor" or g.name.endswith("_sole"):
            continue
        if g.parent.name in foot_bodies:
            g.contype, g.conaffinity = 0, 0  # part of the foot: only its sole touches the floor
        else:
            g.contype, g.conaffinity = FALL_CONTYPE, 0
    opt = spec.option
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if contact.cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
    opt.impratio = contact.impratio
    opt.noslip_iterations = contact.noslip_iterations
    # body-weight support on the vertical slide: F = f W - k z - b z' (z from the build height)
    try:
        probe = spec.compile()
    except ValueError as exc:
        raise SeasimError("model", exo.options.name, f"a model MuJoCo compiles ({exc})") from None
    mass = float(probe.body_subtreemass[0])
    weight = mass * float(np.linalg.norm(probe.opt.gravity))
    act = spec.add_actuator(name="bws", target="pelvis_z", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm[0] = 0.0
    act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    act.biasprm[:3] = (bws.fraction * weight, -bws.stiffness, -bws.damping)
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    spec.add_sensor(
        name="bws_force", type=mujoco.mjtSensor.mjSENS_ACTUATORFRC, objtype=mujoco.mjtObj.mjOBJ_ACTUATOR, objname="bws"
    )
    for side in "lr":  # an IMU on each foot plate: its orientation (for odometry)
        spec.add_sensor(
            name=f"foot_{side}_imu_quat",
            type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
            objtype=mujoco.mjtObj.mjOBJ_XBODY,
            objname=f"foot_{side}",
        )
    for name in PELVIS_JOINTS:
        spec.add_sensor(
            name=f"{name}_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=name
        )
    try:
        model = spec.compile()
    except ValueError as exc:
        raise SeasimError("model", exo.options.name, f"a model MuJoCo compiles ({exc})") from None
    jid = [model.joint(n).id for n in PELVIS_JOINTS]
    imu = np.array([model.sensor_adr[model.sensor(f"foot_{s}_imu_quat").id] for s in "lr"], dtype=np.intp)
    foot_geoms = frozenset(g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name in foot_bodies)
    info = WalkModel(
        pelvis_qadr=model.jnt_qposadr[jid].astype(np.intp),
        pelvis_dofadr=model.jnt_dofadr[jid].astype(np.intp),
        bws_actuator=model.actuator("bws").id,
        floor=model.geom("floor").id,
        soles=(model.geom("foot_l_sole").id, model.geom("foot_r_sole").id),
        feet=(model.body("foot_l").id, model.body("foot_r").id),
        foot_geoms=foot_geoms,
        mass=mass,
        weight=weight,
        base_height=float(exo.options.base_height),
        bws=bws,
        contact=contact,
        foot_imu_adr=imu,
    )
    return model, info, spec


assert math.isclose(FALL_CONTYPE & 2, 0)
