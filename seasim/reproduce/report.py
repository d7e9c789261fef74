"""``report.md`` of ``seasim reproduce``: claims, metrics, figures, assumptions, agreement."""

from __future__ import annotations

import math

from .claims import THRESHOLDS
from .fault_table import format_table

__all__ = ["render", "ASSUMPTIONS"]

ASSUMPTIONS = [
    "Physical design behind the paper's lumped m_m, b_m, K_s (ball-screw lead 3 mm, rotor inertia, nut "
    "0.5 kg, end-effector 0.3 kg, F_max = 2600 N so that V_max = F_max / b_m = 0.2 m/s): "
    "`models/sea_bench/README.md`.",
    "The controllers run at the control rate given above (default 10 kHz, the physics rate) with a one-sample "
    "computation delay and a zero-order hold; the physics at 10 kHz (implicitfast). The paper gives no sample "
    "rate (its results are continuous-time simulations); at 10 kHz both designs' sampled loops stay within "
    "5 % of the continuous ones (docs/design.md).",
    "PID: the paper's gains (K_p = 21.6, K_v = 0.1, K_i = 1000) with a 0.5 ms derivative filter and "
    "back-calculation anti-windup (the paper gives neither); e = F_ref - F_l for all three terms.",
    "Force sensing: F_l = K_s (x_m - x_l) from the spring deflection, with the spring's calibrated K_s "
    "(the true one of the perturbed model: a calibrated sensor), as on the hardware.",
    "Uncertainty: m_m, b_m, K_s scaled independently by factors in [0.5, 1.5] (8 corners, and a uniform "
    "Monte Carlo with seed 0); the controllers stay the nominal designs.",
    "Force reference of Figure 11: 0 -> 10 N in 1 s, 3 s at 10 N, -> -10 N in 2 s, 3 s at -10 N, -> 0 N in "
    "1 s, 2 s at 0 (the paper only says a negative part exists). Disturbance: A = 50 N, omega = 2 rad/s, "
    "t_f = 5 s, sigma = 1 s, a force at the plant input; metrics over t_f +- 3 sigma.",
    "Impedance control: free load with the load model of `docs/design.md` (the paper gives none).",
    "Thresholds turning words into numbers: " + ", ".join(f"{k} = {v:g}" for k, v in THRESHOLDS.items()) + ".",
]


def _f(x, scale=1.0, digits=4):
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float) and math.isnan(x):
        return "n/a"
    return f"{x * scale:.{digits}g}"


ROWS = [
    ("step", "rise time, nominal (ms)", "rise_time_s", 1e3),
    ("step", "overshoot, nominal (%)", "overshoot_pct", 1),
    ("step", "settling time 2 %, nominal (ms)", "settling_time_s", 1e3),
    ("step", "stable at all 8 corners", "corners_stable", 1),
    ("step", "worst-corner overshoot (%)", "corners_overshoot_pct_max", 1),
    ("step", "Monte Carlo median rise time (ms)", "mc_rise_time_s_median", 1e3),
    ("step", "Monte Carlo median overshoot (%)", "mc_overshoot_pct_median", 1),
    ("step", "peak motor force, nominal step (N)", "peak_motor_force_N", 1),
    ("bandwidth", "-3 dB bandwidth, MuJoCo (rad/s)", "sim_rad_s", 1),
    ("bandwidth", "-3 dB bandwidth, LTI (rad/s)", "lti_rad_s", 1),
    ("disturbance", "peak error over t_f +- 3 sigma (N)", "peak_error_N", 1),
    ("disturbance", "RMS error over t_f +- 3 sigma (N)", "rms_error_N", 1),
]


def render(metrics: dict, weights: list[str], figures: dict[str, list[str]]) -> str:
    """The report as Markdown; ``figures[W]`` are paths relative to the report."""
    lines = [
        "# seasim reproduce: Robust force and impedance control of series elastic actuators",
        "",
        f"seasim {metrics['seasim_version']}, {'quick' if metrics['quick'] else 'full'} run, control rate "
        f"{metrics['rate_hz']:g} Hz, wall time {metrics.get('wall_time_s', float('nan')):.1f} s. Every number below "
        "was measured in MuJoCo with the controllers in the control callback; every verdict is computed from "
        "`metrics.json` by `seasim.reproduce.claims`.",
        "",
    ]
    src = metrics.get("sea", {}).get("source", "paper")
    if src != "paper":
        sea = metrics["sea"]
        lines += [
            f"**SEA: `{src}`** (`--sea-params`), not the paper's: m_m = {sea['m_m']:g} kg, K_s = "
            f"{sea['k_s']:g} N/m, b_m = {sea['b_m']:g} N/(m/s), F_max = {sea['f_max']:g} N. Every test "
            "ran on this SEA with controllers designed for it, so every verdict below concerns this SEA; "
            "the PID keeps the paper's gains.",
            "",
        ]
    lines += ["## Claims", "", "| weights | claim | verdict | evidence |", "| --- | --- | --- | --- |"]
    for c in metrics["claims"]:
        lines.append(
            f"| {c['weights']} | {c['text']} | **{'holds' if c['holds'] else 'does not hold'}** | {c['evidence']} |"
        )
    lines.append("")
    if "paper" in weights:
        lines += [
            "`paper` is Table 1 literally. `tuned` is seasim's weight set (see `docs/design.md`); its results "
            "are seasim's, not the paper's.",
            "",
        ]
    for W in weights:
        mW = metrics[W]
        lines += [f"## Weight set `{W}`", "", "| metric | H-infinity | PID |", "| --- | --- | --- |"]
        for test, label, key, scale in ROWS:
            if test in mW:
                lines.append(
                    f"| {label} | {_f(mW[test]['hinf'].get(key), scale)} | {_f(mW[test]['pid'].get(key), scale)} |"
                )
        for case, c in mW.get("impedance", {}).items():
            pid = c.get("pid", {})
            lines.append(
                f"| impedance {case} (disturbance at the {c.get('disturbance_at', '?')}): RMS / peak error of "
                f"x_l against x_ref + sigma Z(s) F_l (mm) | {_f(c['rms_error_mm'])} / {_f(c['peak_error_mm'])} | "
                f"{_f(pid.get('rms_error_mm'))} / {_f(pid.get('peak_error_mm'))} |"
            )
        d = mW.get("design", {})
        if d:
            keys = [k for k in d if not isinstance(d[k], (dict, list))]
            lines += [
                "",
                f"Design (`seasim design force|impedance --weights {W} --rate {metrics['rate_hz']:g}`): "
                + ", ".join(f"{k} = {_f(d[k]) if not isinstance(d[k], str) else d[k]}" for k in keys)
                + ".",
            ]
        if "faults" in mW:
            lines += [
                "",
                "### With real-device faults (nominal step, 8 corners, disturbance test)",
                "",
                "Fault presets of `seasim.controllers.faults.FAULT_PRESETS`: "
                + ", ".join(f"`{k}`" for k in mW["faults"]["rows"])
                + " (`docs/reliability.md`).",
                "",
                format_table(mW["faults"]),
            ]
        elif metrics.get("quick"):
            lines += ["", "Real-device faults: not run in `--quick` mode (the full run has the fault table)."]
        lines += ["", "### Figures", ""]
        lines += [f"![{p}]({p})" for p in figures.get(W, [])]
        lines += [
            "",
            "### Physics against theory",
            "",
            "RMS difference between the MuJoCo trace and the LTI prediction of the same sampled loop "
            "(eq. 5 plant, or the free-load plant for impedance), % of the reference amplitude "
            "(for the Bode test: max magnitude error, dB):",
            "",
            "| scenario | agreement |",
            "| --- | --- |",
        ]
        lines += [f"| {k} | {_f(v)} |" for k, v in mW["agreement"].items()]
        lines.append("")
    lines += ["## Assumptions where the paper is silent", ""] + [f"- {a}" for a in ASSUMPTIONS] + [""]
    return "\n".join(lines)
