"""The SEA chain's element names and sensor suffixes, declared once.

Every element of an SEA is called ``<prefix><name>``: ``prefix`` is ``""`` on the bench and
``"<sea name>_"`` on the exoskeleton. The writers (:mod:`seasim.model.sea`,
:mod:`seasim.model.sea_elements`) and the readers (:mod:`seasim.runtime.channels`, the scenarios)
take the names from here. So do the six SEAs of a walking exoskeleton (:data:`GAIT_ROLES`).
"""

from __future__ import annotations

__all__ = [
    "HOUSING",
    "ROTOR",
    "NUT",
    "END_EFFECTOR",
    "ROD_EYE",
    "MOTOR_JOINT",
    "NUT_JOINT",
    "SPRING_JOINT",
    "PIN_JOINT",
    "PIN_AXIAL_JOINT",
    "SCREW",
    "ROD_PIN",
    "FIXTURE",
    "EE_TENDON",
    "MOTOR",
    "DISTURBANCE",
    "LOAD_FORCE",
    "EE_SITE",
    "ROD_END_SITE",
    "DISTAL_PIN_SITE",
    "PROXIMAL_PIN_SITE",
    "SPRING_POS",
    "SPRING_VEL",
    "NUT_POS",
    "NUT_VEL",
    "MOTOR_POS",
    "MOTOR_VEL",
    "EE_POS",
    "EE_VEL",
    "JOINT_POS",
    "JOINT_VEL",
    "EE_FORCE",
    "MOTOR_FORCE",
    "JOINT_SENSORS",
    "SENSOR_SUFFIXES",
    "sea_prefix",
    "GAIT_ROLES",
]

GAIT_ROLES = ("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r")
"""The six SEAs of a walking exoskeleton by gait role, in model order (left leg, then right): the shipped
exo's SEA names, the joints the gait reference drives, and the roles ``import-urdf --role`` maps to a URDF's
joints. Everything that lists them takes them from here."""

# bodies
HOUSING = "housing"
ROTOR = "rotor"
NUT = "nut"
END_EFFECTOR = "end_effector"
ROD_EYE = "rod_eye"

# joints
MOTOR_JOINT = "motor"
"""Rotor hinge (theta)."""
NUT_JOINT = "nut"
"""Nut slide (x_m = c theta)."""
SPRING_JOINT = "spring"
"""Spring slide (q_s = x_l - x_m), stiffness K_s."""
PIN_JOINT = "pin"
"""Housing hinge at pin A (exoskeleton)."""
PIN_AXIAL_JOINT = "pin_axial"
"""Rod eye's slide along pin B (exoskeleton)."""

# equalities, tendon, actuators
SCREW = "screw"
"""Joint equality of the ball screw, x_m = c theta."""
ROD_PIN = "rod_pin"
"""Connect of the rod end on the distal pin (exoskeleton)."""
FIXTURE = "fixture"
"""Weld of the bench's load fixture (x_l = 0)."""
EE_TENDON = "ee"
"""Fixed tendon x_m + q_s (the end-effector position)."""
MOTOR = "motor"
"""Motor force F_m actuator."""
DISTURBANCE = "disturbance"
"""Disturbance w at the plant input (the nut)."""
LOAD_FORCE = "load_force"
"""External force on the bench's load."""

# sites
EE_SITE = "ee"
ROD_END_SITE = "rod_end"
DISTAL_PIN_SITE = "distal_pin"
PROXIMAL_PIN_SITE = "proximal_pin"

# sensors (suffixes)
SPRING_POS = "spring_pos"
SPRING_VEL = "spring_vel"
NUT_POS = "nut_pos"
NUT_VEL = "nut_vel"
MOTOR_POS = "motor_pos"
MOTOR_VEL = "motor_vel"
EE_POS = "ee_pos"
EE_VEL = "ee_vel"
JOINT_POS = "joint_pos"
JOINT_VEL = "joint_vel"
EE_FORCE = "ee_force"
MOTOR_FORCE = "motor_force"

JOINT_SENSORS = (
    (SPRING_POS, "jointpos", SPRING_JOINT),
    (SPRING_VEL, "jointvel", SPRING_JOINT),
    (NUT_POS, "jointpos", NUT_JOINT),
    (NUT_VEL, "jointvel", NUT_JOINT),
    (MOTOR_POS, "jointpos", MOTOR_JOINT),
    (MOTOR_VEL, "jointvel", MOTOR_JOINT),
)
"""(suffix, sensor kind, chain joint) of the potentiometer, encoders and tachometers, in model order."""

SENSOR_SUFFIXES = (
    SPRING_POS,
    SPRING_VEL,
    NUT_POS,
    NUT_VEL,
    MOTOR_POS,
    MOTOR_VEL,
    EE_POS,
    EE_VEL,
    JOINT_POS,
    JOINT_VEL,
    EE_FORCE,
    MOTOR_FORCE,
)
"""Every sensor suffix an SEA may carry (``joint_pos`` / ``joint_vel`` only on a mounted SEA)."""


def sea_prefix(name: str | None) -> str:
    """Element-name prefix of the SEA ``name``: ``""`` for the bench (None), ``"<name>_"`` otherwise.

    Parameters
    ----------
    name : str or None
        The SEA's name, or None for the bench's single SEA.

    Returns
    -------
    str
    """
    return "" if name is None else f"{name}_"
