"""Margins of one SEA and its drive against a joint's requirement (:func:`.requirement.sea_requirement`).

All margins are "available / required" (>= 1: feasible), per joint:

- ``force_margin``: peak force at standstill, min(F_stall, F at the peak current), over the peak
  motor force |F_em|;
- ``speed_margin``: the force-speed line's no-load speed V_max over the peak nut speed |v_m|;
- ``motor_speed_margin``: the motor's max. permissible speed (data sheet) as a nut speed over the
  peak |v_m| (inf when the data sheet's figure was not found);
- ``rod_speed_margin``: V_max over the peak rod speed |r(q) qd| (the kinematic part of the nut
  speed, whatever the spring: the bound the gait puts on any SEA on this mount);
- ``envelope_margin``: the supply voltage over the peak terminal voltage |R i + k_e v_m / c| (the
  force-speed line: a point inside the line's quadrants needs less than U);
- ``thermal_margin``: the continuous current limit (the motor's thermal limit, the power stage's)
  over the RMS current;
- ``spring_margin``: the spring's force at full travel, K_s x travel, over the peak |F_l|;
- ``bandwidth_margin``: the SEA's natural frequency sqrt(K_s / m_m) over the force bandwidth the
  gait asks, ``required_force_bandwidth_rad_s`` (the frequency below which 99 % of the power of
  F_l(t) lies). Below 1 the force must be made above the resonance of the motor's reflected mass on
  the spring: once the drive's current limit binds (the back-EMF damping is then out of the loop)
  the force loop on the exo fell into a limit cycle (docs/drive.md, "spring stiffness for the force
  bandwidth").

These checks are the actuator's physical envelopes along the reference; whether the force loop
designed for the SEA stays out of saturation on the exo is a closed-loop question that a run answers
(docs/drive.md).
"""

from __future__ import annotations

import numpy as np

from .requirement import sea_requirement

__all__ = ["MARGINS", "joint_margins", "assess"]

MARGINS = (
    "force_margin",
    "speed_margin",
    "motor_speed_margin",
    "rod_speed_margin",
    "envelope_margin",
    "thermal_margin",
    "spring_margin",
    "bandwidth_margin",
)
"""Every margin :func:`joint_margins` reports, in order."""

_WHAT = {
    "force_margin": ("motor force", "N"),
    "speed_margin": ("nut speed", "m/s"),
    "motor_speed_margin": ("nut speed at the motor's max. speed", "m/s"),
    "rod_speed_margin": ("rod speed r(q) qd", "m/s"),
    "envelope_margin": ("terminal voltage", "V"),
    "thermal_margin": ("RMS current", "A"),
    "spring_margin": ("spring force", "N"),
    "bandwidth_margin": ("force bandwidth", "rad/s"),
}


def _rms(x) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def force_bandwidth(F_l, dt: float, share: float = 0.99) -> float:
    """Frequency below which ``share`` of the power of ``F_l - mean`` lies, rad/s (one periodic cycle)."""
    X = np.abs(np.fft.rfft(np.asarray(F_l, float) - np.mean(F_l))) ** 2
    if X.sum() <= 0:
        return 0.0
    w = 2 * np.pi * np.fft.rfftfreq(len(F_l), dt)
    return float(w[min(int(np.searchsorted(np.cumsum(X) / X.sum(), share)), len(w) - 1)])


def joint_margins(req: dict, sea, drive) -> dict:
    """Required figures and margins of one SEA (``req``: one column of :func:`sea_requirement`)."""
    fpa, R, c = drive.force_per_amp_N_per_A, drive.resistance_ohm, drive.screw_ratio
    F_em, v_m, v_l, F_l = req["F_em"], req["v_m"], req["v_l"], req["F_l"]
    i = F_em / fpa
    u = R * i + drive.torque_constant_Nm_per_A * v_m / c
    p_mech = F_em * v_m
    v_max = drive.no_load_speed_m_s
    need = {
        "required_peak_force_N": float(np.abs(F_em).max()),
        "required_peak_speed_m_s": float(np.abs(v_m).max()),
        "required_peak_rod_speed_m_s": float(np.abs(v_l).max()),
        "required_rms_force_N": _rms(F_em),
        "required_peak_F_l_N": float(np.abs(F_l).max()),
        "required_peak_power_W": float(p_mech.max()),
        "required_min_power_W": float(p_mech.min()),
        "required_peak_current_A": float(np.abs(i).max()),
        "required_rms_current_A": _rms(i),
        "required_peak_voltage_V": float(np.abs(u).max()),
        "required_force_bandwidth_rad_s": force_bandwidth(F_l, req["dt"]),
        "required_continuous_torque_Nm": _rms(F_em) * c / drive.screw_efficiency,
    }
    have = {
        "force_margin": (drive.peak_force_N, need["required_peak_force_N"]),
        "speed_margin": (v_max, need["required_peak_speed_m_s"]),
        "motor_speed_margin": (drive.max_nut_speed_m_s, need["required_peak_speed_m_s"]),
        "rod_speed_margin": (v_max, need["required_peak_rod_speed_m_s"]),
        "envelope_margin": (drive.supply_voltage_V, need["required_peak_voltage_V"]),
        "thermal_margin": (drive.continuous_limit_A, need["required_rms_current_A"]),
        "spring_margin": (sea.k_s * sea.spring_travel, need["required_peak_F_l_N"]),
        "bandwidth_margin": (sea.natural_frequency, need["required_force_bandwidth_rad_s"]),
    }
    out = dict(need)
    out["sea_natural_frequency_rad_s"] = sea.natural_frequency
    failed = []
    for name, (avail, req_v) in have.items():
        m = float(avail / req_v) if req_v > 0 else float("inf")
        out[name] = m
        if m < 1.0:
            what, unit = _WHAT[name]
            failed.append(f"{what} {req_v:.4g} {unit} > {avail:.4g} {unit}")
    out["failed"] = failed
    return out


def assess(demand, sea, drive) -> dict:
    """:func:`joint_margins` for every joint of ``demand``, the worst margin of each kind and ``feasible``."""
    req = sea_requirement(demand, sea, drive)
    joints = {}
    for j, name in enumerate(demand.names):
        col = {k: v[:, j] for k, v in req.items()}
        col["dt"] = float(demand.t[1] - demand.t[0])
        joints[name] = joint_margins(col, sea, drive)
    worst = {m: min(joints[n][m] for n in joints) for m in MARGINS}
    return {"feasible": all(v >= 1.0 for v in worst.values()), "worst_margin": worst, "joints": joints}
