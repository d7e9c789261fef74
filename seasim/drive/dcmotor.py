"""seasim's drive as MuJoCo's own DC motor actuator (``MjsActuator.set_to_dcmotor``, MuJoCo 4.2).

MuJoCo's DC motor (docs/drive.md, section 5) is one motor constant K for torque and back-EMF and a
resistance R, acting through the actuator's transmission: with the SEA's rotor hinge and gear c its
force, velocity and length are the nut's. Its stateless force is ``F = (K / R) V - (K**2 / R) v``;
with an electrical time constant t_e it has the current as a state, ``t_e di/dt = V / R - (K / R) v - i``
(integrated exactly over a timestep, the force ``K i`` of the step's end), a one-node thermal state
``C dT/dt = R(T) i**2 - T / R_T`` (Euler) whose ``R(T)`` also enters the force, and a force clamp
(``saturation``).

seasim's drive has a screw efficiency: ``F = (eta k_t / c) i`` but ``u = R i + (k_t / c) v``, two
constants where MuJoCo has one. The native motor reproduces the drive as an equivalent circuit with
the control in seasim's voltage-mode units, the voltage expressed as a force ``F_m = F_stall u / U``
(the actuator kind's contract: control F_m in N, ctrlrange +-F_max):

    K = R_n = b_el  (N s/m),   i_n = F_em / b_el,   t_e = L / R,

so ``F = F_m - b_el v`` exactly as the paper's eq. 3 (the rotor hinge then keeps only the screw's
friction ``b_v``). The real current is ``i = i_n b_el / (eta k_t / c)``; the copper loss of the
equivalent circuit is ``s R i**2`` with ``s = (eta k_t / c)**2 / (b_el R) = eta``, so the thermal
node gets ``R_T / s`` and ``s C`` to keep the temperature in kelvin.
"""

from __future__ import annotations

from dataclasses import dataclass

from .model import COPPER_ALPHA_PER_K, DriveParams

__all__ = ["NativeDCMotor", "native_dcmotor"]


@dataclass(frozen=True)
class NativeDCMotor:
    """The ``set_to_dcmotor`` arguments of one drive seen at the nut, and the unit conversions back."""

    motorconst: tuple[float, float]
    """[K, K], N s/m (= N per unit of native current; the back-EMF per m/s)."""
    resistance: float
    """R_n = b_el, N s/m."""
    inductance: tuple[float, float]
    """[0, t_e]: t_e = L / R of the real winding, s (0: stateless, no current state)."""
    thermal: tuple[float, float, float, float, float, float]
    """[R_T, C, 0, alpha, T0, T_amb] of the winding node (all 0: no thermal state)."""
    saturation: tuple[float, float, float]
    """[F(I_peak), 0, 0] at the nut, N (all 0: no clamp)."""
    current_A_per_unit: float
    """Real winding current per unit of the native current, A: b_el / (eta k_t / c)."""
    volts_per_newton: float
    """Terminal voltage per newton of control, V/N: U / F_stall."""

    def kwargs(self) -> dict:
        """Keyword arguments of ``MjsActuator.set_to_dcmotor``."""
        return {
            "motorconst": list(self.motorconst),
            "resistance": self.resistance,
            "inductance": list(self.inductance),
            "thermal": list(self.thermal),
            "saturation": list(self.saturation),
        }


def native_dcmotor(
    drive: DriveParams,
    winding_lag: bool | None = None,
    thermal: bool = False,
    current_limit: bool = False,
    housing_at_ambient: bool = True,
) -> NativeDCMotor:
    """The equivalent native DC motor of ``drive`` in voltage mode (see the module docstring).

    Parameters
    ----------
    drive : DriveParams
        The drive (its mode must be ``voltage``: MuJoCo's motor is voltage driven).
    winding_lag : bool or None
        Give the motor its current state with t_e = L / R (None: the drive's ``winding_lag``).
    thermal : bool
        Give it a thermal state: one node, the winding (R_th1, C_w = tau_w / R_th1) on a housing held
        at ambient (``housing_at_ambient``) or the two resistances in series (R_th1 + R_th2, C_w).
    current_limit : bool
        Clamp the force at the power stage's peak current (``saturation``).
    housing_at_ambient : bool
        See ``thermal``.
    """
    drive.validate()
    if drive.mode != "voltage":
        raise ValueError("a native DC motor is voltage driven: the drive's mode must be 'voltage'")
    b_el, fpa = drive.b_electrical, drive.force_per_amp_N_per_A
    lag = drive.winding_lag if winding_lag is None else winding_lag
    te = drive.inductance_H / drive.resistance_ohm if lag else 0.0
    s = fpa * fpa / (b_el * drive.resistance_ohm)  # = eta: copper loss of the circuit / real copper loss
    th = drive.thermal
    if thermal:
        r_t = th.r_th_winding_housing_K_per_W + (0.0 if housing_at_ambient else th.r_th_housing_ambient_K_per_W)
        therm = (r_t / s, s * th.winding_capacity_J_per_K, 0.0, COPPER_ALPHA_PER_K, 25.0, th.ambient_temp_C)
    else:
        therm = (0.0,) * 6
    sat = (drive.current_limited_force_N, 0.0, 0.0) if current_limit else (0.0, 0.0, 0.0)
    return NativeDCMotor(
        motorconst=(b_el, b_el),
        resistance=b_el,
        inductance=(0.0, te),
        thermal=therm,
        saturation=sat,
        current_A_per_unit=b_el / fpa,
        volts_per_newton=drive.supply_voltage_V / drive.stall_force_N,
    )
