"""The motor drive behind one SEA, as data: DC motor, power stage, ball screw and thermal model.

:class:`DriveParams` describes what sits between the controller's force command F_m and the
force on the nut: a brushed DC motor (torque constant k_t = back-EMF constant k_e in SI units,
winding resistance R and inductance L), the power stage (supply voltage U, peak and continuous
current limits, voltage or current control), the ball screw (lead, efficiency eta, inertia) and a
two-node thermal model of the motor (winding and housing, maxon's data-sheet form).

Seen at the nut (c = lead / 2 pi, omega = v / c) the motor is a force-speed line

    F_em = (eta k_t / c) i,      u = R i + k_e v / c,

so with the terminal voltage u as the input (``mode="voltage"``, the paper's model)

    F_em = F_stall u / U - b_el v,   F_stall = eta k_t U / (R c),   b_el = eta k_t**2 / (R c**2),

which is eq. 1 with F_m = F_stall u / U and the electrical damping b_el in b_m; eq. 3's
b_m = F_max / V_max is this line's slope (plus the screw's viscous friction b_v / c**2). With
the current as the input (``mode="current"``, a current-controlled drive) the back-EMF is
absorbed by the current loop: b_m is the mechanical friction only, and the same line returns
as the voltage-saturation limit ``|R i + k_e v / c| <= U``. See docs/drive.md.

Units are in every field name (SI: V, A, ohm, H, N m, kg m^2, K, s).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ..errors import check
from ..params import SEAParams

__all__ = ["MODES", "TERMINALS", "THERMAL_RANGES", "DRIVE_RANGES", "ThermalParams", "DriveParams"]

MODES = ("voltage", "current")
"""Control modes of the power stage: terminal voltage (the paper's model) or current."""

TERMINALS = ("shorted", "open", "disabled")
"""What the motor terminals do when the drive is not powering the motor (motors off, safe torque
off): ``shorted`` (low-side switches on: the back-EMF drives a braking current, the electrical
damping b_el stays), ``open`` (no current: only mechanical friction) or ``disabled`` (all switches
off: open until the back-EMF exceeds the supply, then the free-wheel diodes conduct into it)."""

COPPER_ALPHA_PER_K = 0.00393
"""Temperature coefficient of the copper winding's resistance, 1/K (maxon: 0.0039)."""


THERMAL_RANGES: dict[str, tuple[float, float, str]] = {
    # field: (lowest, highest, unit), inclusive, on top of the signs checked in validate. maxon's
    # catalogue spans R_th 0.2-40 K/W, tau_w 1-100 s, tau_h 100-3000 s; the bounds leave decades around.
    "r_th_winding_housing_K_per_W": (1e-4, 1e4, "K/W"),
    "r_th_housing_ambient_K_per_W": (1e-4, 1e4, "K/W"),
    "tau_winding_s": (1e-3, 1e6, "s"),
    "tau_housing_s": (1e-3, 1e7, "s"),
    "winding_temp_max_C": (-50.0, 1000.0, "deg C"),  # insulation classes go to 220 deg C
    "ambient_temp_C": (-100.0, 500.0, "deg C"),
}
"""Admissible range of every :class:`ThermalParams` field."""

DRIVE_RANGES: dict[str, tuple[float, float, str]] = {
    # field: (lowest, highest, unit), inclusive, on top of the signs checked in validate: physical
    # bounds (seasim.drive.motors, maxon and Kollmorgen catalogues: k_t 1e-3-10 N m/A, R 0.01-1000 ohm,
    # J 1e-8-1e-1 kg m^2, supplies 1-1000 V) with decades to spare, so that a typo is one line.
    "torque_constant_Nm_per_A": (1e-6, 1e3, "N m/A"),
    "resistance_ohm": (1e-6, 1e6, "ohm"),
    "inductance_H": (0.0, 1e3, "H"),
    "current_loop_hz": (0.0, 1e7, "Hz"),
    "supply_voltage_V": (1e-3, 1e5, "V"),
    "peak_current_A": (1e-6, 1e5, "A"),
    "continuous_current_A": (1e-6, 1e5, "A"),
    "motor_nominal_current_A": (0.0, 1e5, "A"),
    "motor_max_speed_rpm": (0.0, 1e7, "rpm"),
    "lead_m": (1e-4, 0.1, "m/rev"),  # as SEAParams.lead_m
    "screw_efficiency": (1e-3, 1.0, "(a fraction)"),
    "rotor_inertia_kgm2": (1e-12, 1e3, "kg m^2"),
    "screw_inertia_kgm2": (0.0, 1e3, "kg m^2"),
    "viscous_friction_Nms_per_rad": (0.0, 1e4, "N m s/rad"),
    "coulomb_friction_Nm": (0.0, 1e5, "N m"),
}
"""Admissible range of every numeric :class:`DriveParams` field."""


@dataclass(frozen=True)
class ThermalParams:
    """Two-node thermal model of the motor: winding and housing (maxon's data-sheet form).

    ``C_w dT_w/dt = P_cu - (T_w - T_h) / R_th1``,
    ``C_h dT_h/dt = (T_w - T_h) / R_th1 - (T_h - T_amb) / R_th2``, with ``C_w = tau_w / R_th1``,
    ``C_h = tau_h / R_th2`` and the copper loss ``P_cu = R(T_w) i**2``.
    """

    r_th_winding_housing_K_per_W: float = 1.93
    """Thermal resistance winding-housing R_th1, K/W."""
    r_th_housing_ambient_K_per_W: float = 4.65
    """Thermal resistance housing-ambient R_th2, K/W."""
    tau_winding_s: float = 41.5
    """Thermal time constant of the winding, s."""
    tau_housing_s: float = 809.0
    """Thermal time constant of the motor (housing), s."""
    winding_temp_max_C: float = 155.0
    """Largest admissible winding temperature, deg C."""
    ambient_temp_C: float = 25.0
    """Ambient temperature, deg C."""

    def validate(self) -> "ThermalParams":
        """Check every field; raise :class:`~seasim.errors.SeasimError` naming the first bad one."""
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            check(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v),
                f"drive.thermal.{f.name}",
                v,
                "a finite number",
            )
        for name in ("r_th_winding_housing_K_per_W", "r_th_housing_ambient_K_per_W", "tau_winding_s", "tau_housing_s"):
            check(getattr(self, name) > 0, f"drive.thermal.{name}", getattr(self, name), "a number > 0")
        for name, (low, high, unit) in THERMAL_RANGES.items():
            v = getattr(self, name)
            check(low <= v <= high, f"drive.thermal.{name}", v, f"a number in [{low:g}, {high:g}] {unit}")
        check(
            self.winding_temp_max_C > self.ambient_temp_C,
            "drive.thermal.winding_temp_max_C",
            self.winding_temp_max_C,
            f"a temperature above the ambient {self.ambient_temp_C} deg C",
        )
        return self

    @property
    def winding_capacity_J_per_K(self) -> float:
        """Heat capacity of the winding C_w = tau_w / R_th1, J/K."""
        return self.tau_winding_s / self.r_th_winding_housing_K_per_W

    @property
    def housing_capacity_J_per_K(self) -> float:
        """Heat capacity of the housing C_h = tau_h / R_th2, J/K."""
        return self.tau_housing_s / self.r_th_housing_ambient_K_per_W

    @property
    def allowed_rise_K(self) -> float:
        """Admissible winding temperature rise over ambient, K."""
        return self.winding_temp_max_C - self.ambient_temp_C


@dataclass(frozen=True)
class DriveParams:
    """One SEA's drive: motor, power stage and ball screw (see the module docstring)."""

    motor: str = "maxon RE 40 48 V (148867)"
    """Motor name (data-sheet order number), for reports."""
    controller: str = "maxon EPOS 70/10"
    """Power stage name, for reports."""
    mode: str = "voltage"
    """``voltage`` (the paper's model: the command is the terminal voltage) or ``current``."""
    terminal: str = "shorted"
    """Terminal condition while unpowered: one of :data:`TERMINALS`."""
    torque_constant_Nm_per_A: float = 0.0603
    """Motor torque constant k_t, N m/A (= back-EMF constant k_e in V s/rad)."""
    resistance_ohm: float = 1.13
    """Terminal (winding) resistance at 25 deg C, ohm."""
    inductance_H: float = 0.33e-3
    """Terminal inductance, H (sets the electrical time constant L / R; see ``current_loop_hz``)."""
    current_loop_hz: float = 0.0
    """Current mode: bandwidth of the drive's current loop as a first-order lag, Hz (0: ideal)."""
    winding_lag: bool = False
    """Voltage mode: the current follows the terminal voltage through the winding's L / R lag
    (exact for a voltage held over each control sample); False: at once, as eq. 3 assumes."""
    supply_voltage_V: float = 25.85
    """Largest terminal voltage the power stage applies, V (EPOS 70/10: 0.9 x its 11-70 V supply)."""
    peak_current_A: float = 25.0
    """Peak output current of the power stage, A (EPOS 70/10: 25 A)."""
    continuous_current_A: float = 10.0
    """Continuous output current of the power stage, A (EPOS 70/10: 10 A)."""
    motor_nominal_current_A: float = 3.17
    """The motor data sheet's nominal (max. continuous) current, A (RE 40 48 V: 3.17 A; 0: not given,
    then the thermal model's continuous current alone is the motor's limit)."""
    motor_max_speed_rpm: float = 0.0
    """The motor data sheet's max. permissible speed, rpm (0: not given, not checked)."""
    lead_m: float = 0.003
    """Ball-screw lead, m/rev (must equal the SEA's ``lead_m``)."""
    screw_efficiency: float = 0.9
    """Ball-screw efficiency eta (force at the nut = eta * torque / c), in (0, 1]."""
    rotor_inertia_kgm2: float = 137e-7
    """Motor rotor inertia, kg m^2."""
    screw_inertia_kgm2: float = 21.4e-7
    """Screw, coupling and bearings' inertia on the motor shaft, kg m^2."""
    viscous_friction_Nms_per_rad: float = 6.77e-5
    """Viscous friction on the motor shaft (bearings, brushes, screw), N m s/rad."""
    coulomb_friction_Nm: float = 0.0
    """Coulomb (dry) friction torque on the motor shaft, N m (the paper's model has none)."""
    thermal: ThermalParams = ThermalParams()
    """Two-node thermal model of the motor."""

    # ------------------------------------------------------------------ derived
    @property
    def screw_ratio(self) -> float:
        """c = lead / (2 pi), m/rad."""
        return self.lead_m / (2.0 * math.pi)

    @property
    def force_per_amp_N_per_A(self) -> float:
        """Force on the nut per ampere, eta k_t / c, N/A."""
        return self.screw_efficiency * self.torque_constant_Nm_per_A / self.screw_ratio

    @property
    def b_electrical(self) -> float:
        """Electrical (back-EMF) damping at the nut b_el = eta k_t**2 / (R c**2), N s/m."""
        return self.force_per_amp_N_per_A * self.torque_constant_Nm_per_A / (self.resistance_ohm * self.screw_ratio)

    @property
    def b_mechanical(self) -> float:
        """Viscous friction at the nut b_v / c**2, N s/m."""
        return self.viscous_friction_Nms_per_rad / self.screw_ratio**2

    @property
    def coulomb_force_N(self) -> float:
        """Coulomb friction at the nut T_c / c, N."""
        return self.coulomb_friction_Nm / self.screw_ratio

    @property
    def stall_force_N(self) -> float:
        """Voltage-limited stall force eta k_t U / (R c), N (the force-speed line at v = 0)."""
        return self.force_per_amp_N_per_A * self.supply_voltage_V / self.resistance_ohm

    @property
    def current_limited_force_N(self) -> float:
        """Force at the power stage's peak current, N."""
        return self.force_per_amp_N_per_A * self.peak_current_A

    @property
    def peak_force_N(self) -> float:
        """Largest force at standstill: the smaller of the voltage and current limits, N."""
        return min(self.stall_force_N, self.current_limited_force_N)

    @property
    def no_load_speed_m_s(self) -> float:
        """Nut speed at zero force on the force-speed line, F_stall / (b_el + b_v / c**2), m/s."""
        return self.stall_force_N / (self.b_electrical + self.b_mechanical)

    @property
    def reflected_mass_kg(self) -> float:
        """Rotor and screw inertia seen at the nut (J_rotor + J_screw) / c**2, kg (without the nut)."""
        return (self.rotor_inertia_kgm2 + self.screw_inertia_kgm2) / self.screw_ratio**2

    @property
    def thermal_current_A(self) -> float:
        """Continuous motor current that holds the winding at its limit (hot resistance), A."""
        th = self.thermal
        r_hot = self.resistance_ohm * (1.0 + COPPER_ALPHA_PER_K * (th.winding_temp_max_C - 25.0))
        return math.sqrt(
            th.allowed_rise_K / ((th.r_th_winding_housing_K_per_W + th.r_th_housing_ambient_K_per_W) * r_hot)
        )

    @property
    def continuous_limit_A(self) -> float:
        """Continuous current limit, A: the smallest of the motor's thermal current (the two-node model),
        its data sheet's nominal current (when given) and the power stage's continuous current."""
        lim = min(self.thermal_current_A, self.continuous_current_A)
        return min(lim, self.motor_nominal_current_A) if self.motor_nominal_current_A > 0 else lim

    @property
    def max_nut_speed_m_s(self) -> float:
        """Nut speed at the motor's max. permissible speed, m/s (inf when the data sheet gives none)."""
        return self.motor_max_speed_rpm / 60.0 * self.lead_m if self.motor_max_speed_rpm > 0 else math.inf

    @property
    def plant_damping(self) -> float:
        """The b_m the plant (MJCF rotor damping, eq. 1) carries in this mode, N s/m."""
        return self.b_electrical + self.b_mechanical if self.mode == "voltage" else self.b_mechanical

    @property
    def command_limit_N(self) -> float:
        """The SEA's F_max (the actuator ctrlrange) in this mode: stall force (voltage) or peak force (current)."""
        return self.stall_force_N if self.mode == "voltage" else self.peak_force_N

    # --------------------------------------------------------------- behaviour
    def validate(self) -> "DriveParams":
        """Check every field; raise :class:`~seasim.errors.SeasimError` naming the first bad one."""
        check(self.mode in MODES, "drive.mode", self.mode, "one of " + ", ".join(MODES))
        check(self.terminal in TERMINALS, "drive.terminal", self.terminal, "one of " + ", ".join(TERMINALS))
        for f in dataclasses.fields(self):
            if f.name in ("motor", "controller", "mode", "terminal", "thermal"):
                continue
            if f.name == "winding_lag":
                check(isinstance(self.winding_lag, bool), "drive.winding_lag", self.winding_lag, "true or false")
                continue
            v = getattr(self, f.name)
            check(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v),
                f"drive.{f.name}",
                v,
                "a finite number",
            )
            allowed_zero = f.name in (
                "current_loop_hz",
                "viscous_friction_Nms_per_rad",
                "coulomb_friction_Nm",
                "screw_inertia_kgm2",
                "inductance_H",
                "motor_nominal_current_A",
                "motor_max_speed_rpm",
            )
            check(
                v >= 0 if allowed_zero else v > 0,
                f"drive.{f.name}",
                v,
                "a number >= 0" if allowed_zero else "a number > 0",
            )
        for name, (low, high, unit) in DRIVE_RANGES.items():
            v = getattr(self, name)
            check(low <= v <= high, f"drive.{name}", v, f"a number in [{low:g}, {high:g}] {unit}")
        check(self.screw_efficiency <= 1.0, "drive.screw_efficiency", self.screw_efficiency, "a fraction in (0, 1]")
        check(
            self.continuous_current_A <= self.peak_current_A,
            "drive.continuous_current_A",
            self.continuous_current_A,
            f"at most the peak current {self.peak_current_A} A",
        )
        check(self.lead_m < 0.1, "drive.lead_m", self.lead_m, "a ball-screw lead below 0.1 m/rev")
        check(isinstance(self.thermal, ThermalParams), "drive.thermal", self.thermal, "a ThermalParams")
        self.thermal.validate()
        return self

    def replace(self, **changes: Any) -> "DriveParams":
        """A validated copy with ``changes`` applied."""
        return dataclasses.replace(self, **changes).validate()

    def sea_params(self, base: SEAParams, nut_mass: float | None = None) -> SEAParams:
        """The SEA that this drive realises: ``base`` with lead, m_m, b_m and F_max from the drive.

        ``m_m = (J_rotor + J_screw) / c**2 + m_nut``, ``b_m`` = :attr:`plant_damping`,
        ``F_max`` = :attr:`command_limit_N` (the rest of ``base``: spring, travel, masses, kept).
        """
        nut = base.nut_mass if nut_mass is None else nut_mass
        return base.replace(
            lead_m=self.lead_m,
            m_m=self.reflected_mass_kg + nut,
            b_m=self.plant_damping,
            f_max=self.command_limit_N,
            nut_mass=nut,
        )

    def consistency(self, sea: SEAParams) -> dict:
        """Relative difference of :meth:`sea_params` from ``sea`` per field (``m_m``, ``b_m``, ``f_max``, ``v_max``)."""
        mine = self.sea_params(sea)
        out = {name: getattr(mine, name) / getattr(sea, name) - 1.0 for name in ("m_m", "b_m", "f_max", "v_max")}
        out["lead_m"] = self.lead_m / sea.lead_m - 1.0
        return out

    def to_dict(self) -> dict:
        """Plain nested dict (the ``[drive]`` and ``[drive.thermal]`` tables of an SEA file)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "DriveParams":
        """Inverse of :meth:`to_dict`; unknown keys raise our error naming them."""
        data = dict(data)
        known = {f.name for f in dataclasses.fields(cls)}
        for key in data:
            check(key in known, f"drive.{key}", data[key], "one of " + ", ".join(sorted(known)))
        th = data.pop("thermal", {})
        check(isinstance(th, dict), "drive.thermal", th, "a table of thermal fields")
        tknown = {f.name for f in dataclasses.fields(ThermalParams)}
        for key in th:
            check(key in tknown, f"drive.thermal.{key}", th[key], "one of " + ", ".join(sorted(tknown)))
        return cls(**data, thermal=ThermalParams(**th)).validate()
