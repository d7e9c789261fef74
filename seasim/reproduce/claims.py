"""The paper's claims, each judged from measured metrics (never written in).

Every claim is a list of conditions on ``metrics[W]`` (the metrics of one weight set); a
claim holds when all its conditions hold. The thresholds that turn words like "small
overshoot" into numbers are seasim's and are listed in :data:`THRESHOLDS` and the report.
"""

from __future__ import annotations

import math

__all__ = ["THRESHOLDS", "judge", "CLAIM_TEXT"]

THRESHOLDS = {
    # H-infinity overshoot counted as "small", % (nominal, MC median and worst corner)
    "small_overshoot_pct": 10.0,
    # PID overshoot below which its response counts as overdamped, %
    "overdamped_overshoot_pct": 1.0,
    # RMS error of x_l against x_ref + Z(s) F_l, % of the desired trajectory's peak
    "impedance_rms_pct": 10.0,
}

CLAIM_TEXT = {
    "step_faster": "Under 50 % parametric uncertainty the H-infinity controller gives a faster step response "
    "with small overshoot, while the PID is overdamped (Fig. 8).",
    "bandwidth": "The H-infinity force control increases the closed-loop bandwidth over the PID (Fig. 9).",
    "disturbance": "The H-infinity controller rejects the external disturbance better than the PID while "
    "following the trapezoidal reference (Fig. 11).",
    "impedance": "The impedance controller makes the end-effector follow the trajectory that the desired "
    "impedance Z(s) generates from the measured force (Figs. 12, 13).",
}


def _fmt(x, unit=""):
    if isinstance(x, bool):
        return str(x)
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.4g}{unit}"


def _cond(name: str, ok, evidence: str) -> dict:
    return {"condition": name, "holds": bool(ok), "evidence": evidence}


def judge(W: str, m: dict) -> list[dict]:
    """The claims for weight set ``W`` from its metrics ``m`` (see :mod:`seasim.reproduce`)."""
    out = []
    t = THRESHOLDS
    if "step" in m:
        h, p = m["step"]["hinf"], m["step"]["pid"]
        conds = [
            _cond(
                "H-inf rise time < PID rise time (nominal)",
                h["rise_time_s"] < p["rise_time_s"],
                f"{_fmt(h['rise_time_s'] * 1e3, ' ms')} vs {_fmt(p['rise_time_s'] * 1e3, ' ms')}",
            ),
            _cond(
                "H-inf MC median rise time < PID's",
                h["mc_rise_time_s_median"] < p["mc_rise_time_s_median"],
                f"{_fmt(h['mc_rise_time_s_median'] * 1e3, ' ms')} vs {_fmt(p['mc_rise_time_s_median'] * 1e3, ' ms')}",
            ),
            _cond(
                f"H-inf overshoot <= {t['small_overshoot_pct']:g} % (nominal, MC median, worst corner)",
                max(h["overshoot_pct"], h["mc_overshoot_pct_median"], h["corners_overshoot_pct_max"])
                <= t["small_overshoot_pct"],
                f"{_fmt(h['overshoot_pct'], ' %')}, {_fmt(h['mc_overshoot_pct_median'], ' %')}, "
                f"{_fmt(h['corners_overshoot_pct_max'], ' %')}",
            ),
            _cond("H-inf stable at all 8 corners", h["corners_stable"], f"{h['corners_stable_count']}/8"),
            _cond(
                f"PID overdamped (overshoot < {t['overdamped_overshoot_pct']:g} %)",
                p["overshoot_pct"] < t["overdamped_overshoot_pct"],
                f"PID overshoot {_fmt(p['overshoot_pct'], ' %')}",
            ),
        ]
        out.append(_claim("step_faster", W, conds))
    if "bandwidth" in m:
        h, p = m["bandwidth"]["hinf"], m["bandwidth"]["pid"]
        conds = [
            _cond(
                "H-inf -3 dB bandwidth > PID's (MuJoCo)",
                h["sim_rad_s"] > p["sim_rad_s"],
                f"{_fmt(h['sim_rad_s'], ' rad/s')} vs {_fmt(p['sim_rad_s'], ' rad/s')}",
            ),
            _cond(
                "H-inf -3 dB bandwidth > PID's (LTI)",
                h["lti_rad_s"] > p["lti_rad_s"],
                f"{_fmt(h['lti_rad_s'], ' rad/s')} vs {_fmt(p['lti_rad_s'], ' rad/s')}",
            ),
        ]
        out.append(_claim("bandwidth", W, conds))
    if "disturbance" in m:
        h, p = m["disturbance"]["hinf"], m["disturbance"]["pid"]
        conds = [
            _cond(
                "H-inf peak error < PID's over t_f +- 3 sigma",
                h["peak_error_N"] < p["peak_error_N"],
                f"{_fmt(h['peak_error_N'], ' N')} vs {_fmt(p['peak_error_N'], ' N')}",
            ),
            _cond(
                "H-inf RMS error < PID's over t_f +- 3 sigma",
                h["rms_error_N"] < p["rms_error_N"],
                f"{_fmt(h['rms_error_N'], ' N')} vs {_fmt(p['rms_error_N'], ' N')}",
            ),
        ]
        out.append(_claim("disturbance", W, conds))
    if "impedance" in m:
        conds = []
        for case in ("trapezoid", "zero_ref"):
            c = m["impedance"].get(case)
            if c is None:
                continue
            conds.append(
                _cond(
                    f"{case}: RMS(x_l - x_desired) <= {t['impedance_rms_pct']:g} % of the desired peak",
                    c["rms_error_pct"] <= t["impedance_rms_pct"],
                    f"RMS {_fmt(c['rms_error_mm'], ' mm')} = {_fmt(c['rms_error_pct'], ' %')} of "
                    f"{_fmt(c['desired_peak_mm'], ' mm')}",
                )
            )
        if conds:
            out.append(_claim("impedance", W, conds))
    return out


def _claim(cid: str, W: str, conds: list[dict]) -> dict:
    return {
        "id": cid,
        "text": CLAIM_TEXT[cid],
        "weights": W,
        "holds": all(c["holds"] for c in conds),
        "evidence": "; ".join(f"{c['condition']}: {c['evidence']} ({'yes' if c['holds'] else 'NO'})" for c in conds),
        "conditions": conds,
    }
