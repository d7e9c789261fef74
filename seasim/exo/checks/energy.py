"""Energy balance of the exo's SEAs from a control-rate trace.

Per SEA, with the nut velocity v_m, the load (end-effector) velocity v_l, the applied motor force
F_m and the spring force F_l = K_s (x_m - x_l) (all in the trace):

    motor work        W_m = int F_m v_m dt
    motor dissipation D_m = int b_m v_m^2 dt          (the motor's damping, eq. 3: b_m = F_max / V_max)
    spring energy     E_s = F_l^2 / (2 K_s)
    rotor/nut kinetic E_k = m_m v_m^2 / 2
    work on the joint W_l = int F_l v_l dt

and the balance W_m = D_m + (E_s + E_k)(end) - (E_s + E_k)(start) + W_l + residual. The integrals
are trapezoidal sums over the control samples (the physics runs 5x faster), and the residual
also holds what the nut and spring travel limits absorb; it is reported, not hidden.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sea_energy", "energy_balance"]


def _trapz(y: np.ndarray, t: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t))) if len(t) > 1 else 0.0


def sea_energy(trace, sea: str, params) -> dict:
    """Energy terms of SEA ``sea`` (J) from ``trace`` (a :class:`~seasim.trace.Trace`)."""
    t = trace.t
    v_m, v_l = trace[f"{sea}/v_m_m_per_s"], trace[f"{sea}/v_l_m_per_s"]
    F_m, F_l = trace[f"{sea}/F_m_N"], trace[f"{sea}/F_l_N"]
    E_s = F_l**2 / (2.0 * params.k_s)
    E_k = 0.5 * params.m_m * v_m**2
    W_m = _trapz(F_m * v_m, t)
    D_m = _trapz(params.b_m * v_m**2, t)
    W_l = _trapz(F_l * v_l, t)
    dE = float(E_s[-1] + E_k[-1] - E_s[0] - E_k[0])
    return {
        "motor_work_J": W_m,
        "motor_positive_work_J": _trapz(np.maximum(F_m * v_m, 0.0), t),
        "motor_dissipation_J": D_m,
        "spring_energy_peak_J": float(E_s.max()),
        "stored_energy_change_J": dE,
        "work_on_joint_J": W_l,
        "residual_J": W_m - D_m - dE - W_l,
    }


def energy_balance(trace, names, params) -> dict:
    """:func:`sea_energy` of every SEA in ``names`` plus the totals (key ``"total"``)."""
    per = {name: sea_energy(trace, name, params) for name in names}
    keys = [k for k in next(iter(per.values())) if k != "spring_energy_peak_J"]
    total = {k: float(sum(p[k] for p in per.values())) for k in keys}
    scale = max(abs(total["motor_positive_work_J"]), abs(total["motor_dissipation_J"]), 1e-12)
    total["residual_pct_of_motor_positive_work"] = 100.0 * abs(total["residual_J"]) / scale
    return {**per, "total": total}
