"""The exo fitted to MyoLeg with MyoLeg inside: the robot builder's path with MyoLeg in place of the rigid person.

:class:`MyoLegHooks` is :class:`~seasim.exo.model.build.PersonHooks` with MyoLeg attached
(``MjSpec.attach``, prefix ``myo_``) under the exo pelvis instead of the Winter tree: MyoLeg's
pelvis rigid to the exo's (the harness, as the rigid person's), its hip midpoint on the exo's hip
axis. Its three sagittal joints per leg are renamed ``human_hip_l`` ... (``hip_flexion``,
``knee_angle``, ``ankle_angle``), so that the cuffs, the person's joint servos, sensors, poses and
the gravity feed-forward of the rigid person apply unchanged; each cuff's person site sits on
MyoLeg's femur, tibia or calcaneus where the exo's cuff is in the standing pose (relaxed there).
MyoLeg's other joints (hip adduction and rotation, subtalar, toes) are held at 0 by position
servos ``myo_hold_*``; its geoms do not collide; its 80 muscles are left unactivated (stage one).
"""

from __future__ import annotations

import dataclasses
from dataclasses import fields

import mujoco
import numpy as np

from ...model import mat2quat
from ...params import SEAParams
from ...urdf.kinematics import Kinematics
from ...urdf.reader import load_urdf
from ...urdf.robot import build_robot
from ...urdf.scene import compile_model, set_pose
from .anthropometry import DEFAULT_PERSON
from .build import PersonHooks
from .myoleg import MYO_TO_EXO, MyoLegBones, _couple, fit_kinematics, measure_bones, myoleg_spec
from .options import ExoModel, ExoOptions
from .person import CUFFS, check_layout, cuff_point
from .poses import pose_qpos
from .shipped import EXO_MOUNTS, EXO_URDF, lowest_sole

__all__ = [
    "MYO_PREFIX",
    "RENAMED",
    "HELD",
    "MyoLegHooks",
    "fitted_mounts",
    "myoleg_exo",
    "load_myoleg_exo",
    "build_myoleg_exo",
    "myoleg_pose",
]

MYO_PREFIX = "myo_"
"""Prefix of every element attached from MyoLeg."""

RENAMED = {"hip": "hip_flexion", "knee": "knee_angle", "ankle": "ankle_angle"}
"""Exo joint stem -> MyoLeg joint stem: MyoLeg's ``<stem>_<side>`` becomes ``human_<exo stem>_<side>``."""

HELD = ("hip_adduction", "hip_rotation", "subtalar_angle", "mtp_angle")
"""MyoLeg joints held at 0 by the servos ``myo_hold_<joint>_<side>`` (stage one)."""

_BONE = {"thigh": "femur", "shank": "tibia", "foot": "calcn"}
_FRAME = {"thigh": "hip", "shank": "knee", "foot": "ankle"}
_SIDES = "lr"


def _quat(R: np.ndarray) -> list[float]:
    return [float(v) for v in mat2quat(np.asarray(R, float))]


class MyoLegHooks(PersonHooks):
    """The cuffs of :class:`PersonHooks` and MyoLeg (``bones``: its measurement) in place of the rigid person."""

    def __init__(self, kin: Kinematics, options: ExoOptions, bones: MyoLegBones) -> None:
        super().__init__(kin, options)
        self.bones = bones

    def body(self, spec: mujoco.MjSpec, body: mujoco.MjsBody, link: str, is_root: bool) -> None:
        if is_root:
            attach_myoleg(spec, body, self.kin, self.bones, self.options)
        else:
            super().body(spec, body, link, is_root)

    def actuators(self, spec: mujoco.MjSpec) -> None:
        super().actuators(spec)
        kp, kv = self.options.human_servo
        for side in _SIDES:
            for j in HELD:
                a = spec.add_actuator(
                    name=f"{MYO_PREFIX}hold_{j}_{side}",
                    target=f"{MYO_PREFIX}{j}_{side}",
                    trntype=mujoco.mjtTrn.mjTRN_JOINT,
                )
                a.set_to_position(kp=float(kp), kv=float(kv))
                a.ctrlrange, a.forcerange = [-1.0, 1.0], [-200.0, 200.0]


def attach_myoleg(spec: mujoco.MjSpec, pelvis: mujoco.MjsBody, kin: Kinematics, bones: MyoLegBones, options) -> None:
    """MyoLeg on the exo pelvis body ``pelvis``: attached, sagittal joints renamed, cuff sites added."""
    myo = myoleg_spec()
    for g in myo.geoms:
        g.contype, g.conaffinity = 0, 0
    frame = pelvis.add_frame(pos=list(bones.pelvis_offset), quat=_quat(MYO_TO_EXO))
    spec.attach(myo, prefix=MYO_PREFIX, frame=frame)
    renames = {
        f"{MYO_PREFIX}{m}_{s}": f"human_{e}_{s}" for s in _SIDES for e, m in RENAMED.items()
    }  # MyoLeg name -> human_ name
    for j in spec.joints:
        if j.name in renames:
            j.name = renames[j.name]
    for eq in spec.equalities:
        eq.name1, eq.name2 = renames.get(eq.name1, eq.name1), renames.get(eq.name2, eq.name2)
    off = np.asarray(bones.pelvis_offset, float)
    d_human = spec.find_default("human")
    for side in _SIDES:
        for stem in CUFFS:
            link = f"{stem}_{side}"
            origin = np.asarray(getattr(bones, _FRAME[stem])[side], float)
            origin[1] = bones.hip[side][1]  # the exo link's origin standing: the exo's legs are straight in y
            p_exo = origin + np.asarray(cuff_point(kin, link), float)
            p_myo = MYO_TO_EXO.T @ (p_exo - off)
            bone = bones.bodies[f"{_BONE[stem]}_{side}"]
            R = np.asarray(bone.rot, float).reshape(3, 3)
            local = R.T @ (p_myo - np.asarray(bone.pos, float))
            b = spec.body(f"{MYO_PREFIX}{_BONE[stem]}_{side}")
            b.add_site(default=d_human, name=f"human_{link}_cuff", pos=[float(v) for v in local])


def fitted_mounts(kin: Kinematics, fitted: Kinematics, mounts=EXO_MOUNTS) -> tuple:
    """The shipped SEA mounts moved with the fitted joints: each housing pin keeps its offset from the
    joint it drives (hip: the lateral hip offset; knee, ankle: the joint's origin in the proximal link)."""
    out = []
    for m in mounts:
        d = np.asarray(fitted.joints[m.joint].pos, float) - np.asarray(kin.joints[m.joint].pos, float)
        out.append(dataclasses.replace(m, proximal=tuple(float(v) for v in np.asarray(m.proximal, float) + d)))
    return tuple(out)


def myoleg_exo(sea: SEAParams | None = None, bones: MyoLegBones | None = None, **options) -> ExoModel:
    """The shipped exo fitted to MyoLeg (:func:`~seasim.exo.model.myoleg.fit_kinematics`) with MyoLeg inside.

    ``options`` are further :class:`~seasim.exo.model.options.ExoOptions` fields. ``ExoOptions.person``
    is the default adult only as the marker that a person is inside: MyoLeg's own segments are used."""
    bones = bones or measure_bones()
    kin = load_urdf(EXO_URDF)
    fitted = fit_kinematics(kin, bones)
    mounts = fitted_mounts(kin, fitted)
    if sea is not None:
        mounts = tuple(dataclasses.replace(m, params=sea) for m in mounts)
    opts = ExoOptions(person=DEFAULT_PERSON, **options).validate()
    check_layout(fitted)
    robot = build_robot(fitted, mounts, opts, hooks=MyoLegHooks(fitted, opts, bones))
    return ExoModel(**{f.name: getattr(robot, f.name) for f in fields(robot)})


def load_myoleg_exo(sea: SEAParams | None = None, bones: MyoLegBones | None = None, **options):
    """(MjModel, ExoModel) of :func:`myoleg_exo`, compiled with the exo scene."""
    exo = myoleg_exo(sea, bones, **options)
    return compile_model(exo), exo


def build_myoleg_exo(q_poses, clearance: float, sea: SEAParams | None = None, **options):
    """:func:`~seasim.exo.model.shipped.build_exo` with MyoLeg: the pelvis where the lowest exo sole over
    ``q_poses`` is ``clearance`` above the floor."""
    bones = measure_bones()
    m, exo = load_myoleg_exo(sea, bones, **options)
    low = lowest_sole(m, exo, q_poses)
    options = {**options, "base_height": float(exo.options.base_height - low + clearance)}
    return load_myoleg_exo(sea, bones, **options)


def myoleg_pose(model: mujoco.MjModel, exo: ExoModel, q: dict, data: mujoco.MjData | None = None) -> np.ndarray:
    """:func:`~seasim.exo.model.poses.pose_qpos` with MyoLeg's knee-coupled joints set from its knee angles."""
    qpos = pose_qpos(model, exo, q)
    _couple(model, qpos)
    if data is not None:
        set_pose(model, data, qpos)
    return qpos
