"""What closes and drives an SEA besides its bodies: equalities, the ee tendon, actuators, sensors.

Each function adds the elements of one SEA (names from :mod:`.names`, prefixed); a model with
several SEAs calls them in the order it wants its arrays (the exo: every motor, then every
disturbance).
"""

from __future__ import annotations

import mujoco

from ..params import SEAParams
from .names import (
    DISTAL_PIN_SITE,
    DISTURBANCE,
    EE_FORCE,
    EE_POS,
    EE_SITE,
    EE_TENDON,
    EE_VEL,
    END_EFFECTOR,
    FIXTURE,
    JOINT_POS,
    JOINT_SENSORS,
    JOINT_VEL,
    LOAD_FORCE,
    MOTOR,
    MOTOR_FORCE,
    MOTOR_JOINT,
    NUT_JOINT,
    ROD_END_SITE,
    ROD_PIN,
    SCREW,
    SPRING_JOINT,
)

__all__ = [
    "add_screw",
    "add_rod_pin",
    "add_fixture",
    "add_ee_tendon",
    "add_disturbance",
    "add_load_force",
    "add_sea_sensors",
    "add_sensor",
]

_SENSORS = {
    "jointpos": (mujoco.mjtSensor.mjSENS_JOINTPOS, mujoco.mjtObj.mjOBJ_JOINT),
    "jointvel": (mujoco.mjtSensor.mjSENS_JOINTVEL, mujoco.mjtObj.mjOBJ_JOINT),
    "tendonpos": (mujoco.mjtSensor.mjSENS_TENDONPOS, mujoco.mjtObj.mjOBJ_TENDON),
    "tendonvel": (mujoco.mjtSensor.mjSENS_TENDONVEL, mujoco.mjtObj.mjOBJ_TENDON),
    "force": (mujoco.mjtSensor.mjSENS_FORCE, mujoco.mjtObj.mjOBJ_SITE),
    "actuatorfrc": (mujoco.mjtSensor.mjSENS_ACTUATORFRC, mujoco.mjtObj.mjOBJ_ACTUATOR),
}

_POSE_DATA = [0.0] * 10 + [1.0, 0.0]
"""Connect / weld data as MJCF writes it without attributes: anchor 0, relpose 0 (computed), torquescale 1."""


def add_screw(spec: mujoco.MjSpec, p: SEAParams, prefix: str = "") -> mujoco.MjsEquality:
    """The ball screw x_m = c theta: joint equality nut = polycoef[1] * motor (class ``sea``).

    Parameters
    ----------
    spec : mujoco.MjSpec
    p : SEAParams
    prefix : str
    """
    eq = spec.add_equality(default=spec.find_default("sea"), name=prefix + SCREW)
    eq.type = mujoco.mjtEq.mjEQ_JOINT  # objtype stays unknown, as MJCF's <joint> leaves it
    eq.name1, eq.name2 = prefix + NUT_JOINT, prefix + MOTOR_JOINT
    data = [float(x) for x in eq.data]
    data[:5] = [0.0, float(p.screw_ratio), 0.0, 0.0, 0.0]
    eq.data = data
    return eq


def add_rod_pin(spec: mujoco.MjSpec, prefix: str = "") -> mujoco.MjsEquality:
    """The rod end pinned on the distal link: connect ``rod_end`` to ``distal_pin`` (class ``sea``).

    Parameters
    ----------
    spec : mujoco.MjSpec
    prefix : str
    """
    eq = spec.add_equality(default=spec.find_default("sea"), name=prefix + ROD_PIN)
    eq.type, eq.objtype = mujoco.mjtEq.mjEQ_CONNECT, mujoco.mjtObj.mjOBJ_SITE
    eq.name1, eq.name2 = prefix + ROD_END_SITE, prefix + DISTAL_PIN_SITE
    eq.data = _POSE_DATA
    return eq


def add_fixture(spec: mujoco.MjSpec, active: bool, prefix: str = "") -> mujoco.MjsEquality:
    """The bench's load fixture: the end-effector welded to the world (x_l = 0) while ``active``.

    Parameters
    ----------
    spec : mujoco.MjSpec
    active : bool
    prefix : str
    """
    eq = spec.add_equality(default=spec.find_default("sea"), name=prefix + FIXTURE)
    eq.type, eq.objtype = mujoco.mjtEq.mjEQ_WELD, mujoco.mjtObj.mjOBJ_BODY
    eq.name1 = prefix + END_EFFECTOR
    eq.data = _POSE_DATA
    eq.active = bool(active)
    return eq


def add_ee_tendon(
    spec: mujoco.MjSpec, prefix: str = "", stiffness: float = 0.0, damping: float = 0.0
) -> mujoco.MjsTendon:
    """The chain extension x_m + q_s (fixed tendon ``ee``); its stiffness/damping is an environment.

    Parameters
    ----------
    spec : mujoco.MjSpec
    prefix : str
    stiffness : float
        N/m (the bench's free-load environment; 0 on the exo).
    damping : float
        N s/m.
    """
    t = spec.add_tendon(name=prefix + EE_TENDON)
    if stiffness:
        t.stiffness = [float(stiffness), 0.0, 0.0]
    if damping:
        t.damping = [float(damping), 0.0, 0.0]
    t.wrap_joint(prefix + NUT_JOINT, 1.0)
    t.wrap_joint(prefix + SPRING_JOINT, 1.0)
    return t


def _motor(
    spec: mujoco.MjSpec,
    name: str,
    target: str,
    trn: mujoco.mjtTrn,
    gear: float,
    default: mujoco.MjsDefault | None = None,
) -> mujoco.MjsActuator:
    act = spec.add_actuator(default=default, name=name, target=target, trntype=trn)
    act.set_to_motor()
    act.gear = [float(gear), 0.0, 0.0, 0.0, 0.0, 0.0]
    return act


def add_disturbance(spec: mujoco.MjSpec, prefix: str = "") -> mujoco.MjsActuator:
    """Disturbance w at the plant input, a force on the nut, N (unlimited, written by no controller).

    Parameters
    ----------
    spec : mujoco.MjSpec
    prefix : str
    """
    return _motor(spec, prefix + DISTURBANCE, prefix + NUT_JOINT, mujoco.mjtTrn.mjTRN_JOINT, 1.0)


def add_load_force(spec: mujoco.MjSpec, prefix: str = "") -> mujoco.MjsActuator:
    """External force on the load through the tendon ``ee``, N (the bench's impedance tests).

    Parameters
    ----------
    spec : mujoco.MjSpec
    prefix : str
    """
    return _motor(spec, prefix + LOAD_FORCE, prefix + EE_TENDON, mujoco.mjtTrn.mjTRN_TENDON, 1.0)


def add_sensor(spec: mujoco.MjSpec, name: str, kind: str, target: str) -> mujoco.MjsSensor:
    """A sensor of ``kind`` (``jointpos``, ``jointvel``, ``tendonpos``, ``tendonvel``, ``force``,
    ``actuatorfrc``) named ``name`` on the element ``target``.

    Parameters
    ----------
    spec : mujoco.MjSpec
    name, kind, target : str
    """
    stype, otype = _SENSORS[kind]
    return spec.add_sensor(name=name, type=stype, objtype=otype, objname=target)


def add_sea_sensors(spec: mujoco.MjSpec, prefix: str = "", joint: str | None = None) -> None:
    """Potentiometer, encoders, tachometers, chain extension, the mounted joint's encoder (when
    ``joint`` is given) and the privileged ee force and motor force of one SEA.

    Parameters
    ----------
    spec : mujoco.MjSpec
    prefix : str
    joint : str, optional
        The joint the SEA drives (exo): sensors ``joint_pos`` / ``joint_vel``.
    """
    for suffix, kind, target in JOINT_SENSORS:
        add_sensor(spec, prefix + suffix, kind, prefix + target)
    add_sensor(spec, prefix + EE_POS, "tendonpos", prefix + EE_TENDON)
    add_sensor(spec, prefix + EE_VEL, "tendonvel", prefix + EE_TENDON)
    if joint is not None:
        add_sensor(spec, prefix + JOINT_POS, "jointpos", joint)
        add_sensor(spec, prefix + JOINT_VEL, "jointvel", joint)
    add_sensor(spec, prefix + EE_FORCE, "force", prefix + EE_SITE)
    add_sensor(spec, prefix + MOTOR_FORCE, "actuatorfrc", prefix + MOTOR)
