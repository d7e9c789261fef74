"""A small documented table of real motors and the EPOS 70/10 power stage, and the paper's drive.

Data-sheet values (maxon catalogue, values at nominal voltage), as quoted in public copies of the
data sheets found with seasim's search tools; the order number names the winding. Each motor's
``source`` names where its figures come from and which figures were not found (those are not
invented: an unknown max. speed is not checked). The brushless EC 90 flat is described by its
phase-to-phase figures, as a DC motor (the EPOS 70/10 drives it with block or sinusoidal
commutation; the torque constant and the terminal resistance then play the same roles). See
docs/drive.md for the mapping of the paper's SEA onto these parts.

:data:`EPOS_70_10` holds the paper's power stage (section 2: "a power driver EPOS 70/10 (Maxon
Motor)"): supply 11-70 V DC, continuous output current 10 A, peak 25 A (maxon EPOS 70/10 Hardware
Reference, document 752380, "Performance data"); the output voltage is at most 0.9 x the supply
(PWM duty limit).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypedDict

from .model import DriveParams, ThermalParams

__all__ = ["MotorSpec", "MOTORS", "EPOS_70_10", "PAPER_DRIVE", "drive_for"]


@dataclass(frozen=True)
class MotorSpec:
    """Data-sheet figures of one motor (SI units)."""

    name: str
    """Motor and order number."""
    torque_constant_Nm_per_A: float
    """Torque constant, N m/A."""
    resistance_ohm: float
    """Terminal resistance, ohm."""
    inductance_H: float
    """Terminal inductance, H."""
    rotor_inertia_kgm2: float
    """Rotor inertia, kg m^2."""
    nominal_voltage_V: float
    """Nominal voltage, V."""
    nominal_current_A: float
    """Nominal (max. continuous) current, A."""
    thermal: ThermalParams
    """Thermal data."""
    max_speed_rpm: float
    """Max. permissible speed, rpm (0: not found in the source)."""
    source: str
    """Where the figures come from."""


_RE40_THERMAL = ThermalParams(1.93, 4.65, 41.5, 809.0, 155.0, 25.0)

MOTORS = {
    "re40_48v": MotorSpec(
        "maxon RE 40 48 V (148867)",
        0.0603,
        1.13,
        0.33e-3,
        137e-7,
        48.0,
        3.17,
        _RE40_THERMAL,
        0.0,
        "maxon data sheet RE 40 Ø40 mm, graphite brushes, 150 W, 148867: k_t 60.3 mNm/A, "
        "R 1.13 ohm, L 0.33 mH, J 137 gcm², nominal current 3.17 A, R_th 1.93 / 4.65 K/W, "
        "tau 41.5 s / 809 s, max. winding temperature 155 °C; max. speed not found",
    ),
    "re40_24v": MotorSpec(
        "maxon RE 40 24 V (148877)",
        0.0302,
        0.316,
        0.08e-3,
        134e-7,
        24.0,
        5.77,
        _RE40_THERMAL,
        0.0,
        "maxon data sheet RE 40, 148877: k_t 30.2 mNm/A, R 0.316 ohm, L 0.08 mH, J 134 gcm²; "
        "thermal data of the RE 40 frame (as 148867); max. speed not found",
    ),
    "re30_48v": MotorSpec(
        "maxon RE 30 48 V (310009)",
        0.0538,
        2.45,
        0.513e-3,
        34.7e-7,
        48.0,
        1.74,
        ThermalParams(1.7, 6.0, 16.9, 593.0, 125.0, 25.0),
        0.0,
        "maxon data sheet RE 30 Ø30 mm, graphite brushes, 60 W, 310009: k_t 53.8 mNm/A, "
        "R 2.45 ohm, L 0.513 mH, J 34.7 gcm², nominal current 1.74 A, R_th 1.7 / 6 K/W, "
        "tau 16.9 s / 593 s; the 125 °C winding limit is not in the excerpt found; max. speed not found",
    ),
    "re65_48v": MotorSpec(
        "maxon RE 65 48 V (353297)",
        0.123,
        0.365,
        0.161e-3,
        1340e-7,
        48.0,
        6.8,
        ThermalParams(1.85, 1.3, 123.0, 1060.0, 125.0, 25.0),
        5500.0,
        "maxon data sheet RE 65 Ø65 mm, graphite brushes, 250 W, 353297 (as quoted in a public "
        "copy of the data sheet): k_t 123 mNm/A, R 0.365 ohm, L 0.161 mH, J 1340 gcm², nominal "
        "current 6.8 A (nominal torque 800 mNm), R_th 1.85 / 1.3 K/W, tau 123 s / 1060 s, "
        "max. winding temperature 125 °C, max. speed 5500 rpm, weight 2100 g",
    ),
    "ec90flat_48v": MotorSpec(
        "maxon EC 90 flat 260 W 48 V (500267)",
        0.231,
        0.844,
        1.07e-3,
        5060e-7,
        48.0,
        4.06,
        ThermalParams(1.82, 1.78, 54.3, 265.0, 125.0, 25.0),
        0.0,
        "maxon EC 90 flat Ø90 mm, brushless, 260 W, 500267 (product page figures as quoted "
        "in a public actuator catalogue): k_t 231 mNm/A, R 0.844 ohm and L 1.07 mH phase to "
        "phase, J 5060 gcm², nominal current 4.06 A, R_th 1.82 / 1.78 K/W, tau 54.3 s / "
        "265 s, max. winding temperature 125 °C; max. speed not found",
    ),
}
"""The real motors ``seasim size`` may propose (keys are its ``--motor`` names)."""


class PowerStage(TypedDict):
    """The figures of a power stage that :func:`drive_for` uses (SI units)."""

    name: str
    supply_V: tuple[float, float]
    continuous_current_A: float
    peak_current_A: float
    max_duty: float


EPOS_70_10: PowerStage = {
    "name": "maxon EPOS 70/10",
    "supply_V": (11.0, 70.0),
    "continuous_current_A": 10.0,
    "peak_current_A": 25.0,
    "max_duty": 0.9,
}
"""The paper's power stage (see the module docstring)."""


def drive_for(
    motor: MotorSpec,
    lead_m: float,
    supply_voltage_V: float,
    screw_inertia_kgm2: float = 21.4e-7,
    screw_efficiency: float = 0.9,
    viscous_friction_Nms_per_rad: float = 6.77e-5,
    mode: str = "voltage",
    **changes: Any,
) -> DriveParams:
    """A :class:`DriveParams` for ``motor`` on a ball screw of ``lead_m`` behind an EPOS 70/10.

    ``supply_voltage_V`` is the largest terminal voltage (0.9 x the EPOS supply, so at most 63 V).
    """
    return DriveParams(
        motor=motor.name,
        controller=EPOS_70_10["name"],
        mode=mode,
        torque_constant_Nm_per_A=motor.torque_constant_Nm_per_A,
        resistance_ohm=motor.resistance_ohm,
        inductance_H=motor.inductance_H,
        supply_voltage_V=supply_voltage_V,
        peak_current_A=EPOS_70_10["peak_current_A"],
        continuous_current_A=EPOS_70_10["continuous_current_A"],
        lead_m=lead_m,
        screw_efficiency=screw_efficiency,
        rotor_inertia_kgm2=motor.rotor_inertia_kgm2,
        screw_inertia_kgm2=screw_inertia_kgm2,
        viscous_friction_Nms_per_rad=viscous_friction_Nms_per_rad,
        thermal=motor.thermal,
        motor_nominal_current_A=motor.nominal_current_A,
        motor_max_speed_rpm=motor.max_speed_rpm,
        **changes,
    ).validate()


PAPER_DRIVE = drive_for(MOTORS["re40_48v"], 0.003, 25.85)
"""The paper's SEA on real parts (docs/drive.md): a maxon RE 40 48 V on a 3 mm ball screw (eta 0.9,
21.4 gcm² of screw and coupling, 6.77e-5 N m s/rad of viscous friction) behind an EPOS 70/10 whose
output is limited to 25.85 V (a 28.7 V supply at 0.9 duty). Voltage mode: F_stall = 2600 N,
b_m = b_el + b_v / c^2 = 12703 + 297 = 13000 N s/m, V_max = 0.2 m/s, m_m = 69.5 kg + 0.5 kg nut."""
