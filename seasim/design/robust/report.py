"""Design reports of the ``robust`` weight set (same top-level keys as :mod:`seasim.design.evaluation`).

Every number is measured on the exact sampled-data loop the runtime runs (ZOH plant, Tustin
law at the design rate, one-sample delay), at the nominal plant and the 8 +-50 % corners, beside
the paper PID's discrete law on the same plant.
"""

from __future__ import annotations

from typing import Any

import control

from ...controllers.pid import PAPER_PID, pid_runtime_ss
from ...params import SEAParams
from ..analysis import corners, hinf_norm, is_stable, margins, sampled_loop, weight_check
from ..blas import single_threaded
from ..controller import ControllerDesign
from ..evaluation import REPORT_VERSION, SMALL_OVERSHOOT_PCT, clean, poles_list
from ..impedance import impedance_analysis, pid_impedance_controller
from ..implement import CONTROL_RATES_HZ
from ..plant import force_tf
from ..prediction import sampled_force_loop
from ..weights import Weights
from .synthesis import TwoDofGains, force_2dof, force_2dof_runtime, impedance_cascade
from .targets import force_loop_targets

__all__ = ["robust_force_report", "robust_impedance_report", "force_target_table"]


def force_target_table(
    runtime: control.StateSpace, p: SEAParams, pid_runtime: control.StateSpace | None = None
) -> list[dict[str, Any]]:
    """Targets at the nominal plant and the 8 corners, for the law and the PID on the same plant."""
    pid_runtime = pid_runtime if pid_runtime is not None else pid_runtime_ss(PAPER_PID, runtime.dt)
    rows = []
    for label, pc in [("nominal", p)] + corners(p):
        peak = label == "nominal"  # the 10 s disturbance run only at the nominal plant (slow)
        h = force_loop_targets(runtime, pc, disturbance_peak=peak)
        q = force_loop_targets(pid_runtime, pc, disturbance_peak=peak)
        rows.append(
            {
                "plant": label,
                "m_m": pc.m_m,
                "b_m": pc.b_m,
                "k_s": pc.k_s,
                "stable": h is not None,
                "design": h,
                "pid": q,
            }
        )
    return rows


def _feedback_metrics(p: SEAParams, ky_d: control.StateSpace, weights: Weights, dt: float) -> dict[str, float]:
    g = force_tf(p)
    lf = sampled_loop(g, ky_d, dt, 1)
    m = margins(lf["L"])
    out = {
        "hinf_norm_S": hinf_norm(lf["S"]),
        "hinf_norm_KS": hinf_norm(lf["KS"]),
        "gain_margin_db": m["gain_margin_db"],
        "phase_margin_deg": m["phase_margin_deg"],
    }
    return out


@single_threaded
def robust_force_report(d: ControllerDesign) -> dict:
    """Report of a ``robust`` force design (2-DOF law, see :mod:`~seasim.design.robust.synthesis`)."""
    p, w, dt = d.params, d.weights, d.dt
    table = force_target_table(d.runtime, p)
    nom = table[0]
    fb = _feedback_metrics(p, d.k_discrete, w, dt)
    pid_fb = _feedback_metrics(p, control.ss(pid_runtime_ss(PAPER_PID, dt))[:, 1] * -1, w, dt)
    gains = TwoDofGains(**d.synthesis["gains"])
    _kr, ky = force_2dof(gains)
    lf_c = {"S": control.feedback(1, force_tf(p) * ky), "KS": control.feedback(ky, force_tf(p))}
    wc = weight_check(lf_c["S"], lf_c["KS"], w)
    rates: dict[str, bool] = {}
    for rate in CONTROL_RATES_HZ:
        rt = force_2dof_runtime(gains, 1.0 / rate)
        rates[str(rate)] = all(is_stable(sampled_force_loop(pc, rt, 1)) for _l, pc in [("nominal", p)] + corners(p))
    ok_rates = [int(r) for r, ok in rates.items() if ok]
    hd = [r["design"] for r in table]
    pd = [r["pid"] for r in table]
    stable = all(r["stable"] for r in table)
    report = {
        "report_version": REPORT_VERSION,
        "kind": "force",
        "weights": w.name,
        "weights_values": w.to_dict(),
        "plant": d.synthesis.get("plant"),
        "synthesis_method": d.synthesis.get("method"),
        "structure": d.synthesis.get("structure"),
        "gains": d.synthesis.get("gains"),
        "gamma": d.gamma,
        "gamma_mixsyn": None,
        "order": d.order,
        "order_reduced": d.order_reduced,
        "rate_hz": d.rate_hz,
        "controller_poles": poles_list(d.k_full),
        "bandwidth_rad_s": nom["design"]["bandwidth_rad_s"],
        "overshoot_pct": nom["design"]["overshoot_pct"],
        "rise_time_s": nom["design"]["rise_time_s"],
        "disturbance_peak_N": nom["design"]["disturbance_peak_N"],
        "disturbance_gain_at_2rad_s": nom["design"]["disturbance_gain_at_2rad_s"],
        **fb,
        **wc,
        "corners_all_stable": stable,
        "targets": table,
        "sampled": {
            "stable": stable,
            "rate_hz": d.rate_hz,
            "bandwidth_rad_s": nom["design"]["bandwidth_rad_s"],
            "overshoot_pct": nom["design"]["overshoot_pct"],
            "order": d.order_reduced,
        },
        "pid": {
            "bandwidth_rad_s": nom["pid"]["bandwidth_rad_s"],
            "overshoot_pct": nom["pid"]["overshoot_pct"],
            "rise_time_s": nom["pid"]["rise_time_s"],
            "disturbance_peak_N": nom["pid"]["disturbance_peak_N"],
            **pid_fb,
            "stable": True,
            "weights_met": False,
        },
        "implementation": {
            "tolerance": 0.0,
            "min_order": d.order_reduced,
            "min_rate_hz": min(ok_rates, default=None),
            "rates_stable_at_all_corners": rates,
            "note": "fixed structure (no reduction); a rate passes if the nominal plant and every corner stay stable",
        },
    }
    report["paper_claims"] = {
        "weights_met_figure7": {
            "holds": bool(wc["weights_met"]),
            "S_margin_db": wc["S_margin_db"],
            "KS_margin_db": wc["KS_margin_db"],
        },
        "higher_bandwidth_than_pid": {
            "holds": stable and all(h["bandwidth_rad_s"] > q["bandwidth_rad_s"] for h, q in zip(hd, pd)),
            "hinf_rad_s": [h and h["bandwidth_rad_s"] for h in hd],
            "pid_rad_s": [q and q["bandwidth_rad_s"] for q in pd],
        },
        "faster_step_under_uncertainty": {
            "holds": stable and all(h["rise_time_s"] < q["rise_time_s"] for h, q in zip(hd, pd)),
            "hinf_rise_s": [h and h["rise_time_s"] for h in hd],
            "pid_rise_s": [q and q["rise_time_s"] for q in pd],
        },
        "small_overshoot_under_uncertainty": {
            "holds": stable and max(h["overshoot_pct"] for h in hd) <= SMALL_OVERSHOOT_PCT,
            "threshold_pct": SMALL_OVERSHOOT_PCT,
            "hinf_max_pct": max(h["overshoot_pct"] for h in hd) if stable else None,
            "pid_max_pct": max(q["overshoot_pct"] for q in pd),
        },
        "pid_overdamped_as_in_paper": {
            "holds": nom["pid"]["overshoot_pct"] < 1.0,
            "pid_nominal_pct": nom["pid"]["overshoot_pct"],
        },
        "better_disturbance_rejection": {
            "holds": stable
            and all(h["disturbance_gain_at_2rad_s"] < q["disturbance_gain_at_2rad_s"] for h, q in zip(hd, pd))
            and nom["design"]["disturbance_peak_N"] < nom["pid"]["disturbance_peak_N"],
            "criterion": "|GS(j2)| (the paper's w(t) is a 2 rad/s burst) below the PID's at the nominal plant and "
            "every corner, and the simulated peak below the PID's at the nominal plant",
            "hinf_peak_N": nom["design"]["disturbance_peak_N"],
            "pid_peak_N": nom["pid"]["disturbance_peak_N"],
            "hinf_gain_at_2rad_s": [h and h["disturbance_gain_at_2rad_s"] for h in hd],
            "pid_gain_at_2rad_s": [q and q["disturbance_gain_at_2rad_s"] for q in pd],
        },
    }
    return clean(report)


@single_threaded
def robust_impedance_report(d: ControllerDesign) -> dict:
    """Report of a ``robust`` impedance design (cascade, see :mod:`~seasim.design.robust.synthesis`)."""
    p, spec, dt, w = d.params, d.impedance_spec, d.dt, d.weights
    h = impedance_analysis(p, d.runtime, spec, None, dt, 1)
    pid = impedance_analysis(p, pid_impedance_controller(spec, dt), spec, None, dt, 1)
    ok_rates = []
    for rate in CONTROL_RATES_HZ:
        k = impedance_cascade(spec, TwoDofGains(**d.synthesis["gains"]), 1.0 / rate)
        r = impedance_analysis(p, k, spec, None, 1.0 / rate, 1, with_margins=False)
        if r["stable"] and r["corners_stable"] and all(r["load_masses_stable"].values()) and r["stiff_env_stable"]:
            ok_rates.append(rate)
    robust = (
        bool(h.get("corners_stable"))
        and all(h.get("load_masses_stable", {}).values())
        and bool(h.get("stiff_env_stable"))
    )
    report = {
        "report_version": REPORT_VERSION,
        "kind": "impedance",
        "weights": w.name,
        "weights_values": w.to_dict(),
        "impedance_spec": spec.to_dict(),
        "plant": d.synthesis.get("plant"),
        "structure": d.synthesis.get("structure"),
        "gains": d.synthesis.get("gains"),
        "synthesis_method": d.synthesis.get("method"),
        "gamma": d.gamma,
        "order": d.order,
        "order_reduced": d.order_reduced,
        "rate_hz": d.rate_hz,
        "controller_poles": poles_list(d.k_full),
        **h,
        "weights_met": None,
        "sampled": dict(h, order=d.order_reduced),
        "pid": pid,
        "implementation": {
            "tolerance": 0.0,
            "min_order": d.order_reduced,
            "min_rate_hz": min(ok_rates, default=None),
            "note": "fixed structure; a rate passes if every corner, load and the 2 K_v environment stay stable",
        },
    }
    report["paper_claims"] = {
        "follows_desired_impedance": {
            "holds": h.get("z_fit_rad_s", 0.0) >= 1.0,
            "z_fit_rad_s": h.get("z_fit_rad_s"),
            "criterion": "X_l/F_l within 3 dB and 30 deg of sigma Z(jw) from 0.1 rad/s",
        },
        "robust_stability": {
            "holds": robust,
            "corners_unstable": h.get("corners_unstable"),
            "load_masses_stable": h.get("load_masses_stable"),
            "stiff_env_stable": h.get("stiff_env_stable"),
        },
    }
    return clean(report)
