"""MyoLeg (``myo-sim``, Apache-2.0) as the person inside the exo: its bones measured, the exo fitted to them.

Stage one of issue 23 (``docs/person.md``). MyoLeg's legs fragment
(``myo_sim.FRAGMENT_SPEC_BUILDERS["myolegs"]``, the bare pelvis + legs, 80 muscles, loaded from the
XML files inside the installed wheel: nothing is fetched at run time) is measured in its standing
pose (every joint 0): hip joint centres, knee centre (the tibia origin, which translates with the
knee angle through MyoLeg's coupling equalities), ankle centre. :func:`fit_kinematics` moves the exo
URDF's joint origins onto those centres; the cuff points follow (mid-segment of the fitted links).

MyoLeg's frame: x left, y backward, z up; the exo's: x forward, y left, z up (``MYO_TO_EXO``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from ...errors import SeasimError
from ...urdf.kinematics import Kinematics

__all__ = [
    "PERSON_KINDS",
    "MYO_INSTALL",
    "MYO_TO_EXO",
    "KNEE_COUPLED",
    "BoneFrame",
    "MyoLegBones",
    "import_myo_sim",
    "myoleg_spec",
    "measure_bones",
    "fit_kinematics",
    "knee_centre",
    "knee_misalignment",
]

PERSON_KINDS = ("rigid", "myoleg")
"""``--person``: the rigid Winter person (:mod:`seasim.exo.model.person`) or MyoLeg."""

MYO_INSTALL = 'pip install -e ".[person]"'
"""How to install the optional ``myo-sim`` package (the ``person`` extra of pyproject.toml)."""

MYO_TO_EXO = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""Rotation from MyoLeg's frame (x left, y back, z up) to the exo's (x forward, y left, z up)."""

KNEE_COUPLED = ("knee_angle_translation2", "knee_angle_translation1", "knee_angle_rotation2", "knee_angle_rotation3")
"""MyoLeg's tibia joints driven by the knee angle (polynomial joint-coupling equalities)."""

_SIDES = "lr"


def import_myo_sim():
    """The ``myo_sim`` module, or a :class:`SeasimError` of one line naming the package and its install."""
    try:
        import myo_sim
    except ImportError:
        raise SeasimError(
            "--person", "myoleg", f"rigid, or myoleg with the myo-sim package installed: {MYO_INSTALL}"
        ) from None
    return myo_sim


def myoleg_spec() -> mujoco.MjSpec:
    """MyoLeg's legs fragment as an editable :class:`mujoco.MjSpec` (pelvis, two legs, 80 muscles)."""
    return import_myo_sim().FRAGMENT_SPEC_BUILDERS["myolegs"]()


@dataclass(frozen=True)
class BoneFrame:
    """A MyoLeg body's pose in the standing pose, MyoLeg's frame (its pelvis at the origin)."""

    pos: tuple
    """Origin, m."""
    rot: tuple
    """Rotation matrix (row-major 9), body to MyoLeg frame."""


@dataclass(frozen=True)
class MyoLegBones:
    """MyoLeg measured in the standing pose, in the exo's axes (x forward, y left, z up), its hip midpoint at 0."""

    hip: dict
    """Side -> hip joint centre (femur origin), m."""
    knee: dict
    """Side -> knee centre at 0 flexion (tibia origin), m."""
    ankle: dict
    """Side -> ankle centre (talus origin), m."""
    pelvis_offset: tuple
    """MyoLeg's pelvis origin in the exo pelvis frame once its hip midpoint is on the exo's hip axis, m."""
    bodies: dict
    """Body name -> :class:`BoneFrame` (MyoLeg's frame)."""
    mass: float
    """MyoLeg's mass (pelvis and legs), kg."""
    knee_curve: dict
    """Side -> (angles rad, knee centres (n, 3) in the exo thigh axes relative to the standing knee), over 0..120 deg."""

    @property
    def thigh_length(self) -> dict:
        """Side -> hip-to-knee distance, m."""
        return {s: float(np.linalg.norm(np.subtract(self.knee[s], self.hip[s]))) for s in _SIDES}

    @property
    def shank_length(self) -> dict:
        """Side -> knee-to-ankle distance, m."""
        return {s: float(np.linalg.norm(np.subtract(self.ankle[s], self.knee[s]))) for s in _SIDES}


def _couple(model: mujoco.MjModel, qpos: np.ndarray) -> None:
    """Set every joint-coupling equality's first joint from its second (MuJoCo's polynomial)."""
    for i in range(model.neq):
        if model.eq_type[i] != mujoco.mjtEq.mjEQ_JOINT or model.eq_obj2id[i] < 0:
            continue
        c = model.eq_data[i][:5]
        x = qpos[model.jnt_qposadr[model.eq_obj2id[i]]]
        qpos[model.jnt_qposadr[model.eq_obj1id[i]]] = c[0] + c[1] * x + c[2] * x**2 + c[3] * x**3 + c[4] * x**4


def knee_centre(model: mujoco.MjModel, data: mujoco.MjData, knee: str, tibia: str, femur: str, angle: float):
    """The tibia origin in the femur frame at knee ``angle`` (the coupled tibia joints set from it), m."""
    qpos = model.qpos0.copy()
    qpos[model.jnt_qposadr[model.joint(knee).id]] = angle
    _couple(model, qpos)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    f, t = model.body(femur).id, model.body(tibia).id
    return data.xmat[f].reshape(3, 3).T @ (data.xpos[t] - data.xpos[f])


def measure_bones(spec: mujoco.MjSpec | None = None, n_knee: int = 121) -> MyoLegBones:
    """MyoLeg's joint centres in its standing pose and its knee centre's path over 0..120 deg of flexion."""
    model = (spec or myoleg_spec()).compile()
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_kinematics(model, data)
    p0 = data.xpos[model.body("pelvis").id].copy()
    bodies = {
        model.body(i).name: BoneFrame(tuple(map(float, data.xpos[i] - p0)), tuple(map(float, data.xmat[i])))
        for i in range(1, model.nbody)
    }

    def at(name):
        return MYO_TO_EXO @ (data.xpos[model.body(name).id] - p0)

    hips = {s: at(f"femur_{s}") for s in _SIDES}
    mid = 0.5 * (hips["l"] + hips["r"])
    hip = {s: tuple(map(float, hips[s] - mid)) for s in _SIDES}
    knee = {s: tuple(map(float, at(f"tibia_{s}") - mid)) for s in _SIDES}
    ankle = {s: tuple(map(float, at(f"talus_{s}") - mid)) for s in _SIDES}
    curve = {}
    angles = np.linspace(0.0, np.radians(120.0), n_knee)
    for s in _SIDES:
        f = model.body(f"femur_{s}").id
        R = MYO_TO_EXO @ data.xmat[f].reshape(
            3, 3
        )  # femur -> exo thigh axes (standing: the thigh frame is the pelvis's)
        c0 = knee_centre(model, data, f"knee_angle_{s}", f"tibia_{s}", f"femur_{s}", 0.0)
        pts = np.array(
            [R @ (knee_centre(model, data, f"knee_angle_{s}", f"tibia_{s}", f"femur_{s}", a) - c0) for a in angles]
        )
        curve[s] = (angles, pts)
    mass = float(model.body_subtreemass[model.body("pelvis").id])
    return MyoLegBones(hip, knee, ankle, tuple(map(float, -mid)), bodies, mass, curve)


def fit_kinematics(kin: Kinematics, bones: MyoLegBones) -> Kinematics:
    """The exo's kinematics with its hip, knee and ankle origins on MyoLeg's standing joint centres.

    The exo's pelvis origin is the hip midpoint; each hip goes to MyoLeg's hip centre, each knee to
    MyoLeg's standing knee centre and each ankle to its ankle centre, in the sagittal plane of the
    exo leg (x, z; the exo's legs stay straight in y, the lateral residual is reported by
    :func:`fit_errors`). Joint axes, limits and links are the URDF's."""
    joints = dict(kin.joints)
    for s in _SIDES:
        hip, knee, ankle = (np.asarray(getattr(bones, n)[s], float) for n in ("hip", "knee", "ankle"))
        for name, pos in (
            (f"hip_{s}", hip),
            (f"knee_{s}", np.array([knee[0] - hip[0], 0.0, knee[2] - hip[2]])),
            (f"ankle_{s}", np.array([ankle[0] - knee[0], 0.0, ankle[2] - knee[2]])),
        ):
            joints[name] = dataclasses.replace(joints[name], pos=tuple(float(v) for v in pos))
    return dataclasses.replace(kin, joints=joints)


def knee_misalignment(bones: MyoLegBones, knee_angles, side: str = "l") -> np.ndarray:
    """Distance [m] of MyoLeg's moving knee centre from the exo's fixed knee hinge axis at each knee angle.

    The exo hinge passes through the standing knee centre along the thigh's lateral axis (y); the
    femur is held on the exo thigh (hip centres coincide, the hip angles equal). Interpolated on
    :attr:`MyoLegBones.knee_curve` (0..120 deg, 1 deg)."""
    angles, pts = bones.knee_curve[side]
    q = np.clip(np.asarray(knee_angles, float), angles[0], angles[-1])
    dx, dz = (np.interp(q, angles, pts[:, i]) for i in (0, 2))
    return np.hypot(dx, dz)
