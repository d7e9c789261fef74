"""MJCF sections of the SEAs: the bench's chain as bodies, and its equalities, tendon, motors, sensors.

Each SEA is the bench's chain (``seasim.rig.model.rig_xml``) mounted like a linear actuator:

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

import numpy as np

from .mjcf import comment, mat2quat, num, sub, vec
from .mount import mount_vectors

__all__ = ["sea_body", "sea_equalities", "sea_tendons", "sea_actuators", "sea_sensors"]

_ROD = 0.03
"""End-effector rod length, m (rod_end sits this far beyond the end-effector site)."""
_EE_OFFSET = 0.03
"""End-effector body offset from the nut body, m."""
_EYE_FRACTION = 0.1
"""Share of the end-effector mass carried by the rod eye (it moves with the end-effector in the plane)."""
_EE_INERTIA = 1e-4
"""End-effector + rod eye rotational inertia about each axis, kg m^2 (the bench's end-effector)."""
_EYE_INERTIA = 1e-6
"""Rod eye's share of it, kg m^2."""


def sea_body(parent, kin, mount, L0: float, r0: float, nut_ref: float) -> None:
    """Append the housing body of ``mount`` (with rotor, nut, end-effector) to the proximal link body."""
    p, pre = mount.params, mount.prefix
    c = p.screw_ratio
    a, b, n = (np.asarray(v, float) for v in mount_vectors(kin, mount))
    A = np.asarray(mount.proximal, float)
    u0 = (b - a) / np.linalg.norm(b - a)
    R = np.column_stack([u0, n, np.cross(u0, n)])
    n_local = R.T @ n
    x_nut = L0 - _EE_OFFSET - _ROD
    j = kin.joints[mount.joint]
    comment(
        parent,
        f'SEA "{mount.name}": housing pinned to {j.parent} at A, rod to {j.child} at B; '
        f"L(0) = {L0:.4f} m, r(0) = {r0 * 100:.2f} cm.",
    )
    housing = sub(
        parent, "body", {"name": f"{pre}housing", "pos": vec(A), "quat": vec(mat2quat(R)), "childclass": "sea"}
    )
    comment(housing, "Housing (stator, frame, guides): 0.6 kg, a seasim assumption (README step 3).")
    sub(housing, "inertial", pos=f"{num(0.3 * L0)} 0 0", mass="0.6", diaginertia="2e-4 4e-3 4e-3")
    sub(housing, "joint", {"name": f"{pre}pin", "class": "pin", "axis": vec(n_local)})
    sub(
        housing,
        "geom",
        {
            "name": f"{pre}housing_tube",
            "class": "housing",
            "size": f"0.018 {num(0.45 * L0)}",
            "pos": f"{num(0.45 * L0)} 0 0",
            "zaxis": "1 0 0",
        },
    )
    rotor = sub(housing, "body", name=f"{pre}rotor", pos="0.02 0 0")
    sub(rotor, "inertial", pos="0 0 0", mass="0.4", diaginertia=vec([p.rotor_inertia] * 3))
    sub(
        rotor,
        "joint",
        {"name": f"{pre}motor", "class": "rotor", "ref": num(nut_ref / c), "damping": num(p.rotor_damping)},
    )
    sub(rotor, "geom", {"name": f"{pre}motor_can", "class": "rotor", "size": "0.022 0.02", "zaxis": "1 0 0"})
    nut = sub(housing, "body", name=f"{pre}nut", pos=f"{num(x_nut)} 0 0")
    sub(nut, "inertial", pos="0 0 0", mass=num(p.nut_mass), diaginertia="1e-4 1e-4 1e-4")
    sub(
        nut,
        "joint",
        {
            "name": f"{pre}nut",
            "class": "nut",
            "ref": num(nut_ref),
            "range": f"{num(-p.nut_travel)} {num(p.nut_travel)}",
        },
    )
    sub(nut, "geom", {"name": f"{pre}nut_platform", "class": "nut", "size": "0.008 0.025 0.025"})
    ee = sub(nut, "body", name=f"{pre}end_effector", pos=f"{num(_EE_OFFSET)} 0 0")
    m_eye = _EYE_FRACTION * p.ee_mass
    sub(ee, "inertial", pos="0 0 0", mass=num(p.ee_mass - m_eye), diaginertia=vec([_EE_INERTIA - _EYE_INERTIA] * 3))
    sub(
        ee,
        "joint",
        {
            "name": f"{pre}spring",
            "class": "spring",
            "stiffness": num(p.k_s),
            "range": f"{num(-p.spring_travel)} {num(p.spring_travel)}",
        },
    )
    sub(
        ee,
        "geom",
        {
            "name": f"{pre}ee_rod",
            "class": "end_effector",
            "size": f"0.006 {num(_ROD / 2)}",
            "pos": f"{num(_ROD / 2)} 0 0",
            "zaxis": "1 0 0",
        },
    )
    sub(ee, "site", name=f"{pre}ee", pos="0 0 0")
    comment(
        ee,
        f"Rod eye on pin B: slides along the pin (axis n), so the rod pin's third row acts on a joint; "
        f"{_EYE_FRACTION:g} of the end-effector mass, at its centre of mass.",
    )
    eye = sub(ee, "body", name=f"{pre}rod_eye", pos="0 0 0")
    sub(eye, "inertial", pos="0 0 0", mass=num(m_eye), diaginertia=vec([_EYE_INERTIA] * 3))
    sub(eye, "joint", {"name": f"{pre}pin_axial", "class": "rod_eye", "axis": vec(n_local)})
    sub(eye, "site", name=f"{pre}rod_end", pos=f"{num(_ROD)} 0 0")


def sea_equalities(equality, mounts) -> None:
    """The screw coupling and the rod pin of each SEA."""
    for m in mounts:
        comment(
            equality, f"{m.name}: ball screw x_m = c theta, and the rod pinned to the distal link (closes the loop)."
        )
        sub(
            equality,
            "joint",
            {
                "name": f"{m.prefix}screw",
                "class": "sea",
                "joint1": f"{m.prefix}nut",
                "joint2": f"{m.prefix}motor",
                "polycoef": f"0 {num(m.params.screw_ratio)} 0 0 0",
            },
        )
        sub(
            equality,
            "connect",
            {
                "name": f"{m.prefix}rod_pin",
                "class": "sea",
                "site1": f"{m.prefix}rod_end",
                "site2": f"{m.prefix}distal_pin",
            },
        )


def sea_tendons(tendon, mounts) -> None:
    """The chain extension x_m + q_s of each SEA (the bench's ee_pos)."""
    for m in mounts:
        comment(tendon, f"{m.name}: chain extension x_m + q_s along the actuator axis (the bench's ee_pos).")
        fixed = sub(tendon, "fixed", name=f"{m.prefix}ee")
        sub(fixed, "joint", joint=f"{m.prefix}nut", coef="1")
        sub(fixed, "joint", joint=f"{m.prefix}spring", coef="1")


def sea_actuators(actuator, mounts) -> None:
    """Motor force F_m and the disturbance input w at each nut."""
    comment(actuator, "Motor force F_m at each nut, N, saturated at +-F_max (the bench's motor).")
    for m in mounts:
        sub(
            actuator,
            "motor",
            {
                "name": f"{m.prefix}motor",
                "class": "motor",
                "joint": f"{m.prefix}motor",
                "gear": num(m.params.screw_ratio),
                "ctrlrange": f"{num(-m.params.f_max)} {num(m.params.f_max)}",
            },
        )
    comment(actuator, "Disturbance w(t) at each plant input (the nut), N: not a motor, unlimited.")
    for m in mounts:
        sub(actuator, "motor", name=f"{m.prefix}disturbance", joint=f"{m.prefix}nut", gear="1")


_JOINT_SENSORS = (
    ("spring_pos", "jointpos", "spring"),
    ("spring_vel", "jointvel", "spring"),
    ("nut_pos", "jointpos", "nut"),
    ("nut_vel", "jointvel", "nut"),
    ("motor_pos", "jointpos", "motor"),
    ("motor_vel", "jointvel", "motor"),
)


def sea_sensors(sensor, mounts) -> None:
    """Potentiometer, encoders, tachometers, joint encoder and the privileged ee force of each SEA."""
    for m in mounts:
        pre = m.prefix
        comment(sensor, f"{m.name}: potentiometer, encoders, tachometers, joint encoder; ee_force is privileged.")
        for suf, kind, target in _JOINT_SENSORS:
            sub(sensor, kind, name=f"{pre}{suf}", joint=f"{pre}{target}")
        sub(sensor, "tendonpos", name=f"{pre}ee_pos", tendon=f"{pre}ee")
        sub(sensor, "tendonvel", name=f"{pre}ee_vel", tendon=f"{pre}ee")
        sub(sensor, "jointpos", name=f"{pre}joint_pos", joint=m.joint)
        sub(sensor, "jointvel", name=f"{pre}joint_vel", joint=m.joint)
        sub(sensor, "force", name=f"{pre}ee_force", site=f"{pre}ee")
        sub(sensor, "actuatorfrc", name=f"{pre}motor_force", actuator=f"{pre}motor")
