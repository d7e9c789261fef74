"""Design evaluation: the report of a designed controller, the numbers of sections 3-5 for a designed controller and the PID baseline.

Every report is a JSON-ready dict (non-finite numbers become ``None``: an infinite gain margin,
say). The top-level metrics are those of the continuous full-order design (as in the paper's
Figures 7-9); ``sampled`` holds the implemented discrete loop (reduced order, Tustin, ZOH plant,
one-sample computation delay) and ``implementation`` the order/rate search.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import control
import numpy as np

from ..controllers.pid import PAPER_PID, pid_discrete
from ..params import SEAParams
from .analysis import (
    bandwidth,
    corners,
    disturbance_metrics,
    hinf_norm,
    is_stable,
    loop_functions,
    lti_step_metrics,
    margins,
    sampled_loop,
    weight_check,
)
from .blas import single_threaded
from .controller import ControllerDesign
from .impedance import impedance_analysis, impedance_controller, pid_impedance_controller
from .implement import (
    CONTROL_RATES_HZ,
    TOLERANCE,
    discretize,
    impedance_sampled_passes,
    implementation_check,
    implementation_table,
    reduce_controller,
)
from .pid import pid_tf
from .plant import augw_plant, force_tf, paper_augmented_plant
from .synthesis import synthesize
from .weights import Weights

__all__ = [
    "REPORT_VERSION",
    "SMALL_OVERSHOOT_PCT",
    "force_loop_metrics",
    "force_report",
    "impedance_report",
    "clean",
    "poles_list",
]

REPORT_VERSION = 1
SMALL_OVERSHOOT_PCT = 10.0
"""What the claim "small overshoot" is checked against: at most 10 % at every +-50 % corner."""


def clean(obj: Any) -> Any:
    """JSON-ready copy: numpy scalars to Python, non-finite floats to None, tuples to lists."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        return x if math.isfinite(x) else None
    return obj


def poles_list(sys: control.LTI) -> list[list[float]]:
    """Poles as [re, im] pairs, sorted by magnitude (rad/s, or z for discrete systems)."""
    p = control.ss(sys).poles()
    p = p[np.argsort(np.abs(p))]
    return [[float(np.real(x)), float(np.imag(x))] for x in p]


def force_loop_metrics(
    g: control.LTI, k: control.LTI, weights: Weights | None = None, disturbance: bool = True
) -> dict[str, Any]:
    """Continuous loop metrics of controller ``k`` (on e) with plant ``g``."""
    lf = loop_functions(g, k)
    out: dict[str, Any] = {"stable": is_stable(lf["T"])}
    if not out["stable"]:
        return out
    bw = bandwidth(lf["T"])
    st = lti_step_metrics(lf["T"], bw=bw)
    m = margins(lf["L"])
    out.update(
        {
            "hinf_norm_S": hinf_norm(lf["S"]),
            "hinf_norm_KS": hinf_norm(lf["KS"]),
            "bandwidth_rad_s": bw,
            "gain_margin_db": m["gain_margin_db"],
            "phase_margin_deg": m["phase_margin_deg"],
            "w_gain_crossover": m["w_gain_crossover"],
            "overshoot_pct": st["overshoot_pct"],
            "rise_time_s": st["rise_time_s"],
            "settling_time_s": st["settling_time_s"],
            "steady_state_gain": st["final_value"],
        }
    )
    if weights is not None:
        out.update(weight_check(lf["S"], lf["KS"], weights))
    if disturbance:
        dm = disturbance_metrics(lf["GS"])
        out["disturbance_gain_at_2rad_s"] = dm["gain_at_2rad_s"]
        out["disturbance_peak_N"] = dm["peak_response"]
    return out


def _sampled_metrics(
    g: control.LTI,
    kd: control.StateSpace,
    dt: float,
    delay_samples: int,
    reference: dict,
    corner_plants: Sequence[tuple[str, control.LTI]],
) -> dict[str, Any]:
    chk = implementation_check(g, kd, dt, reference, corner_plants, delay_samples)
    loops = sampled_loop(g, kd, dt, delay_samples)
    if chk["stable"]:
        m = margins(loops["L"])
        chk.update(
            {
                "gain_margin_db": m["gain_margin_db"],
                "phase_margin_deg": m["phase_margin_deg"],
                "disturbance_gain_at_2rad_s": disturbance_metrics(loops["GS"], dt)["gain_at_2rad_s"],
            }
        )
    return chk


def _corner_table(p: SEAParams, k: control.LTI) -> list[dict[str, Any]]:
    rows = []
    for label, pc in corners(p):
        m = force_loop_metrics(force_tf(pc), k, None, disturbance=True)
        rows.append(
            {
                "corner": label,
                "m_m": pc.m_m,
                "b_m": pc.b_m,
                "k_s": pc.k_s,
                **{
                    key: m.get(key, math.nan)
                    for key in ("stable", "bandwidth_rad_s", "overshoot_pct", "rise_time_s", "disturbance_peak_N")
                },
            }
        )
    return rows


def _claims(h: dict, pid: dict) -> dict:
    """The paper's qualitative claims (section 5), each with the numbers it rests on."""
    hc, pc = h["corners"], pid["corners"]
    h_all = [h] + hc
    p_all = [pid] + pc
    max_os_h = max(r["overshoot_pct"] for r in h_all)
    max_os_p = max(r["overshoot_pct"] for r in p_all)
    return {
        "weights_met_figure7": {
            "holds": bool(h.get("weights_met")),
            "S_margin_db": h.get("S_margin_db"),
            "KS_margin_db": h.get("KS_margin_db"),
        },
        "higher_bandwidth_than_pid": {
            "holds": all(a["bandwidth_rad_s"] > b["bandwidth_rad_s"] for a, b in zip(h_all, p_all)),
            "hinf_rad_s": h["bandwidth_rad_s"],
            "pid_rad_s": pid["bandwidth_rad_s"],
            "hinf_min_corner_rad_s": min(r["bandwidth_rad_s"] for r in hc),
            "pid_min_corner_rad_s": min(r["bandwidth_rad_s"] for r in pc),
        },
        "faster_step_under_uncertainty": {
            "holds": all(a["rise_time_s"] < b["rise_time_s"] for a, b in zip(h_all, p_all)),
            "hinf_rise_s": [r["rise_time_s"] for r in h_all],
            "pid_rise_s": [r["rise_time_s"] for r in p_all],
        },
        "small_overshoot_under_uncertainty": {
            "holds": max_os_h <= SMALL_OVERSHOOT_PCT,
            "threshold_pct": SMALL_OVERSHOOT_PCT,
            "hinf_max_pct": max_os_h,
            "pid_max_pct": max_os_p,
            "hinf_nominal_pct": h["overshoot_pct"],
            "less_than_pid": max_os_h < max_os_p,
        },
        "pid_overdamped_as_in_paper": {"holds": pid["overshoot_pct"] < 1.0, "pid_nominal_pct": pid["overshoot_pct"]},
        "better_disturbance_rejection": {
            "holds": all(a["disturbance_peak_N"] < b["disturbance_peak_N"] for a, b in zip(h_all, p_all)),
            "hinf_peak_N": h["disturbance_peak_N"],
            "pid_peak_N": pid["disturbance_peak_N"],
            "hinf_gain_at_2rad_s": h["disturbance_gain_at_2rad_s"],
            "pid_gain_at_2rad_s": pid["disturbance_gain_at_2rad_s"],
        },
    }


@single_threaded
def force_report(d: ControllerDesign, implementation: bool = True) -> dict:
    """Full report of a force design (see module docstring); ``implementation=False`` skips the table."""
    p, w, dt = d.params, d.weights, d.dt
    g = force_tf(p)
    delay = d.synthesis.get("delay_samples", 1)
    cps = [(label, force_tf(pc)) for label, pc in corners(p)]
    h = force_loop_metrics(g, d.k_full, w)
    h["corners"] = _corner_table(p, d.k_full)
    h["corners_all_stable"] = all(r["stable"] for r in h["corners"])
    ref = {
        "bandwidth_rad_s": h["bandwidth_rad_s"],
        "overshoot_pct": h["overshoot_pct"],
        "hinf_norm_S": h["hinf_norm_S"],
    }
    kpid = pid_tf(PAPER_PID)
    pid = force_loop_metrics(g, kpid, w)
    pid["corners"] = _corner_table(p, kpid)
    pid["corners_all_stable"] = all(r["stable"] for r in pid["corners"])
    pid_ref = {
        "bandwidth_rad_s": pid["bandwidth_rad_s"],
        "overshoot_pct": pid["overshoot_pct"],
        "hinf_norm_S": pid["hinf_norm_S"],
    }
    pid["sampled"] = _sampled_metrics(g, pid_discrete(PAPER_PID, dt), dt, delay, pid_ref, cps)
    pid["gains"] = {"kp": PAPER_PID.kp, "ki": PAPER_PID.ki, "kd": PAPER_PID.kd, "tau_d": PAPER_PID.tau_d}
    # the PID judged by the same H-infinity criterion: ||T_zw|| of the eq. 7 plant closed with it
    # (eq. 7 closes u = K_p y with y = F_l - r, so the PID on e enters as K_p = -PID)
    aug = paper_augmented_plant(p, w)
    cl_pid = aug.lft(-control.ss(kpid), 1, 1)
    pid.update(
        {
            "gamma": hinf_norm(cl_pid),
            "order": control.ss(kpid).nstates,
            "order_reduced": pid_discrete(PAPER_PID, dt).nstates,
            "rate_hz": d.rate_hz,
        }
    )
    mix = synthesize(augw_plant(p, w))
    kmix = mix.controller
    mixm = force_loop_metrics(g, kmix, w, disturbance=True)
    report = {
        "report_version": REPORT_VERSION,
        "kind": "force",
        "weights": w.name,
        "weights_values": w.to_dict(),
        "plant": d.synthesis.get("plant"),
        "synthesis_method": d.synthesis.get("method"),
        "gamma": d.gamma,
        "gamma_mixsyn": mix.gamma,
        "order": d.order,
        "order_reduced": d.order_reduced,
        "rate_hz": d.rate_hz,
        "controller_poles": poles_list(d.k_full),
        "controller_poles_reduced": poles_list(d.k_reduced),
        **{key: h[key] for key in h if key not in ("corners",)},
        "corners": h["corners"],
        "sampled": _sampled_metrics(g, d.k_discrete, dt, delay, ref, cps),
        "mixsyn": {
            key: mixm.get(key)
            for key in (
                "hinf_norm_S",
                "hinf_norm_KS",
                "bandwidth_rad_s",
                "overshoot_pct",
                "weights_met",
                "disturbance_peak_N",
                "phase_margin_deg",
            )
        },
        "pid": pid,
    }
    report["sampled"]["order"] = d.order_reduced
    if implementation:
        tab = implementation_table(g, d.k_full, ref, CONTROL_RATES_HZ, None, cps, delay)
        report["implementation"] = {
            "tolerance": TOLERANCE,
            "delay_samples": delay,
            "discretisation": d.synthesis.get("discretisation"),
            "min_order": tab["min_order"],
            "min_rate_hz": tab["min_rate_hz"],
            "min_order_at_rate": {str(k): v for k, v in tab["min_order_at_rate"].items()},
            "rows": [
                {
                    k: r[k]
                    for k in (
                        "order",
                        "rate_hz",
                        "bandwidth_rad_s",
                        "bandwidth_error",
                        "overshoot_pct",
                        "overshoot_error_pct_points",
                        "hinf_norm_S",
                        "S_peak_error",
                        "stable",
                        "corners_stable",
                        "passes",
                    )
                }
                for r in tab["rows"]
            ],
        }
    report["paper_claims"] = _claims(h, pid)
    return clean(report)


def _impedance_implementation(d: ControllerDesign, ref: dict) -> dict:
    delay = d.synthesis.get("delay_samples", 1)
    spec = d.impedance_spec
    out: dict[str, int | None] = {}
    reduced = {r: reduce_controller(d.k_full, r) for r in range(1, d.order + 1)}
    for rate in CONTROL_RATES_HZ:
        dt = 1.0 / rate
        out[str(rate)] = None
        for r, kr in reduced.items():
            kd = impedance_controller(discretize(kr, dt), spec, dt)
            got = impedance_analysis(d.params, kd, spec, None, dt, delay, robustness=False, with_margins=False)
            if impedance_sampled_passes(ref, got):
                out[str(rate)] = r
                break
    passing = {int(k): v for k, v in out.items() if v is not None}
    return {
        "tolerance": TOLERANCE,
        "delay_samples": delay,
        "min_order_at_rate": out,
        "min_order": min(passing.values(), default=None),
        "min_rate_hz": min(passing, default=None),
    }


@single_threaded
def impedance_report(d: ControllerDesign, implementation: bool = True) -> dict:
    """Full report of an impedance design on the free-load plant."""
    p, w, spec, dt = d.params, d.weights, d.impedance_spec, d.dt
    delay = d.synthesis.get("delay_samples", 1)
    h = impedance_analysis(p, impedance_controller(d.k_full, spec), spec, w)
    sampled = impedance_analysis(p, d.runtime, spec, None, dt, delay)
    pid = impedance_analysis(p, pid_impedance_controller(spec), spec, w)
    pid["sampled"] = impedance_analysis(p, pid_impedance_controller(spec, dt), spec, None, dt, delay)
    pid["structure"] = "paper PID force loop tracking F_ref = sigma (B_v s + K_v)/(tau_d s + 1) (x_l - x_ref)"
    kpid = pid_impedance_controller(spec)
    pid.update(
        {
            "gamma": None,
            "gamma_note": "not an H-infinity design, and not a controller on e alone",
            "order": kpid.nstates,
            "order_reduced": pid_impedance_controller(spec, dt).nstates,
            "rate_hz": d.rate_hz,
        }
    )
    report = {
        "report_version": REPORT_VERSION,
        "kind": "impedance",
        "weights": w.name,
        "weights_values": w.to_dict(),
        "impedance_spec": spec.to_dict(),
        "plant": d.synthesis.get("plant"),
        "load_model": {
            "moving_mass_kg": p.ee_mass + p.load_mass,
            "ee_mass": p.ee_mass,
            "load_mass": p.load_mass,
            "env_stiffness": p.env_stiffness,
            "env_damping": p.env_damping,
            "design_env_stiffness": max(p.env_stiffness, spec.design_env_stiffness),
        },
        "synthesis_method": d.synthesis.get("method"),
        "gamma": d.gamma,
        "order": d.order,
        "order_reduced": d.order_reduced,
        "rate_hz": d.rate_hz,
        "controller_poles": poles_list(d.k_full),
        "controller_poles_reduced": poles_list(d.k_reduced),
        **h,
        "sampled": sampled,
        "pid": pid,
    }
    report["sampled"]["order"] = d.order_reduced
    if implementation:
        report["implementation"] = _impedance_implementation(d, h)
    robust = bool(h.get("corners_stable")) and all(h.get("load_masses_stable", {}).values())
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
        },
    }
    return clean(report)
