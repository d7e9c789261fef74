"""The SEAs of the exo: the model layer's chain (:func:`seasim.model.add_sea`) mounted like a linear actuator.

Each SEA is the bench's chain pinned between two links::

    proximal link -- housing (hinge "<p>pin" about the joint axis, at pin A)
        |- rotor  (hinge "<p>motor" about the actuator axis: J, damping b_m c^2)
        `- nut    (slide "<p>nut", x_m = c theta by the "<p>screw" joint equality)
             `- end_effector (slide "<p>spring", stiffness K_s)   -- site "<p>ee"
                  `- rod_eye (slide "<p>pin_axial" along the joint axis)   -- site "<p>rod_end"
    distal link -- site "<p>distal_pin" (pin B)

and the loop is closed by the ``connect`` equality "<p>rod_pin" (rod_end on distal_pin) with
the exact-constraint settings of the bench (``diagexact``, solref 2*timestep, solimp 0.9999).

Why the rod eye: a ``connect`` has three rows, but a planar loop (two hinges about the joint
axis n, slides normal to it) closes with two; its third row, along n, would be all zeros in
the constraint Jacobian (redundant), and MuJoCo would put an arbitrary force on it (up to
1.4e6 N, seen in ``<p>ee_force`` and in the body reaction wrenches). The rod eye sliding
along its pin (the clevis pin's axial freedom) is the degree of freedom that row then holds:
every row of the closure acts on a joint and the force along n is what the eye's own inertia
needs, ~0. The eye carries ``_EYE_FRACTION`` of the end-effector mass at the end-effector's
centre of mass, so the chain's in-plane mass and inertia are exactly the bench's.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..model import (
    DEFAULT_ACTUATOR,
    Inertial,
    Part,
    RodEye,
    SEAGeometry,
    actuator_kind,
    add_disturbance,
    add_ee_tendon,
    add_rod_pin,
    add_screw,
    add_sea,
    add_sea_sensors,
    mat2quat,
)
from .mount import mount_vectors

__all__ = ["sea_geometry", "sea_body", "sea_equalities", "sea_tendons", "sea_actuators", "sea_sensors"]

_ROD = 0.03
"""End-effector rod length, m (rod_end sits this far beyond the end-effector site)."""
_EE_OFFSET = 0.03
"""End-effector body offset from the nut body, m."""
_EYE_FRACTION = 0.1
"""Share of the end-effector mass carried by the rod eye (it moves with the end-effector in the plane)."""
_EYE_INERTIA = 1e-6
"""Rod eye's share of the end-effector's 1e-4 kg m^2, kg m^2."""
_X = (1.0, 0.0, 0.0)


def sea_geometry(kin, mount, L0: float, nut_ref: float) -> SEAGeometry:
    """Where the chain of ``mount`` sits on its proximal link, and what is drawn of it.

    Parameters
    ----------
    kin : Kinematics
    mount : SEAMount
    L0 : float
        Actuator length (pin A to pin B) at q = 0, m.
    nut_ref : float
        Nut position at q = 0, m.

    Returns
    -------
    SEAGeometry
    """
    a, b, n = (np.asarray(v, float) for v in mount_vectors(kin, mount))
    u0 = (b - a) / np.linalg.norm(b - a)
    R = np.column_stack([u0, n, np.cross(u0, n)])
    n_local = tuple(float(x) for x in R.T @ n)
    return SEAGeometry(
        pos=tuple(float(x) for x in mount.proximal),
        quat=mat2quat(R),
        pin_axis=n_local,
        housing_inertial=Inertial(0.6, (2e-4, 4e-3, 4e-3), (0.3 * L0, 0.0, 0.0)),
        housing_geoms=(Part("housing_tube", "housing", (0.018, 0.45 * L0), (0.45 * L0, 0.0, 0.0), _X, "cylinder"),),
        rotor_pos=(0.02, 0.0, 0.0),
        rotor_geoms=(Part("motor_can", "rotor", (0.022, 0.02), zaxis=_X),),
        nut_pos=(L0 - _EE_OFFSET - _ROD, 0.0, 0.0),
        nut_geoms=(Part("nut_platform", "nut", (0.008, 0.025, 0.025)),),
        ee_pos=(_EE_OFFSET, 0.0, 0.0),
        ee_geoms=(Part("ee_rod", "end_effector", (0.006, _ROD / 2), (_ROD / 2, 0.0, 0.0), _X, "cylinder"),),
        ee_sites=(Part("ee", "sea", ()),),
        rod_eye=RodEye(n_local, _ROD, _EYE_FRACTION, _EYE_INERTIA),
        nut_ref=float(nut_ref),
    )


def sea_body(spec: mujoco.MjSpec, parent: mujoco.MjsBody, kin, mount, L0: float, nut_ref: float) -> None:
    """Add the housing body of ``mount`` (with rotor, nut, end-effector, rod eye) to the proximal link body.

    Parameters
    ----------
    spec : mujoco.MjSpec
    parent : mujoco.MjsBody
    kin : Kinematics
    mount : SEAMount
    L0, nut_ref : float
        See :func:`sea_geometry`.
    """
    add_sea(spec, parent, mount.params, sea_geometry(kin, mount, L0, nut_ref), mount.prefix)


def sea_equalities(spec: mujoco.MjSpec, mounts) -> None:
    """The screw coupling and the rod pin of each SEA."""
    for m in mounts:
        add_screw(spec, m.params, m.prefix)
        add_rod_pin(spec, m.prefix)


def sea_tendons(spec: mujoco.MjSpec, mounts) -> None:
    """The chain extension x_m + q_s of each SEA (the bench's ee_pos)."""
    for m in mounts:
        add_ee_tendon(spec, m.prefix)


def sea_actuators(spec: mujoco.MjSpec, mounts, actuator: str = DEFAULT_ACTUATOR) -> None:
    """Motor force F_m of each SEA (its ``actuator`` kind, :data:`seasim.model.ACTUATOR_KINDS`), then the
    disturbance input w at each nut."""
    kind = actuator_kind(actuator)
    for m in mounts:
        kind.add(spec, m.params, m.prefix)
    for m in mounts:
        add_disturbance(spec, m.prefix)


def sea_sensors(spec: mujoco.MjSpec, mounts) -> None:
    """Potentiometer, encoders, tachometers, joint encoder and the privileged ee force of each SEA."""
    for m in mounts:
        add_sea_sensors(spec, m.prefix, joint=m.joint)
