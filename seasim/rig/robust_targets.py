"""The issue's targets for the ``robust`` designs, checked in MuJoCo (issue 15, point 4).

Force: a 10 N step (0.5 s) of the design and of the paper PID on the same plant, at the nominal
plant, the 8 +-50 % corners and ``n_mc`` seeded Monte Carlo plants (m_m, b_m, K_s uniform in
+-50 %): overshoot and 10-90 % rise time from the MuJoCo traces. The -3 dB bandwidth and the
disturbance peak at the same plants are the exact sampled-loop values
(:func:`seasim.design.robust.targets.force_loop_targets`; MuJoCo equals them to 0.06 %, see
``docs/design.md``), so they are labelled ``lti``.

Impedance: a 1 mm step of x_ref (1 s) at the 8 corners, the load masses 0, 1, 5, 10, 20 kg, the
2 K_v environment and ``n_mc`` plants of the 5-parameter box; a run is unstable if it diverges or
its oscillation grows (:func:`seasim.rig.robust_check.run_plant`).
"""

from __future__ import annotations

import numpy as np

from ..design.analysis import corner_scales
from ..design.robust.targets import force_loop_targets
from ..params import PAPER_SEA
from .force_run import step_task
from .robust_check import run_plant

__all__ = ["force_targets_mujoco", "impedance_targets_mujoco"]


def _force_task(task):
    weights, rate, scale = task
    h = step_task("hinf", weights, rate, scale)
    q = step_task("pid", None, rate, scale)
    return {
        "scale": list(scale),
        "hinf_overshoot_pct": h["overshoot_pct"],
        "hinf_rise_time_s": h["rise_time_s"],
        "pid_overshoot_pct": q["overshoot_pct"],
        "pid_rise_time_s": q["rise_time_s"],
        "hinf_stable": bool(h.get("stable", True)),
        "hinf_peak_motor_force_N": h["peak_motor_force_N"],
    }


def force_targets_mujoco(design, n_mc: int = 200, seed: int = 0, map_fn=None) -> dict:
    """MuJoCo step checks of a force design against the PID (see the module doc)."""
    from ..controllers.pid import PAPER_PID, pid_runtime_ss

    rate = design.rate_hz
    rng = np.random.default_rng(seed)
    scales = [(1.0, 1.0, 1.0)] + list(corner_scales()) + [tuple(x) for x in rng.uniform(0.5, 1.5, (n_mc, 3))]
    labels = ["nominal"] + [f"corner {i + 1}" for i in range(8)] + [f"mc {i}" for i in range(n_mc)]
    rows = list((map_fn or map)(_force_task, [(design.weights.name, rate, s) for s in scales]))
    pid = pid_runtime_ss(PAPER_PID, 1.0 / rate)
    for label, s, r in zip(labels, scales, rows):
        p = PAPER_SEA.scaled(*s)
        if label == "nominal" or label.startswith("corner"):
            h, q = (
                force_loop_targets(design.runtime, p, disturbance_peak=True),
                force_loop_targets(pid, p, disturbance_peak=True),
            )
        else:
            h, q = force_loop_targets(design.runtime, p), force_loop_targets(pid, p)
        r["plant"] = label
        r["hinf_bandwidth_lti_rad_s"] = h and h["bandwidth_rad_s"]
        r["pid_bandwidth_lti_rad_s"] = q and q["bandwidth_rad_s"]
        r["hinf_disturbance_peak_lti_N"] = h and h["disturbance_peak_N"]
        r["pid_disturbance_peak_lti_N"] = q and q["disturbance_peak_N"]
    cr = rows[:9]

    def frac(key_h, key_p, less=True, subset=rows):
        ok = [
            (a[key_h] < a[key_p]) if less else (a[key_h] > a[key_p])
            for a in subset
            if a[key_h] is not None and a[key_p] is not None
        ]
        return sum(ok), len(subset)

    worst = max(r["hinf_overshoot_pct"] for r in rows)
    out = {
        "n_plants": len(rows),
        "n_mc": n_mc,
        "seed": seed,
        "worst_overshoot_pct": worst,
        "worst_overshoot_corners_pct": max(r["hinf_overshoot_pct"] for r in cr),
        "pid_worst_overshoot_pct": max(r["pid_overshoot_pct"] for r in rows),
        "overshoot_target_met": worst <= 10.0,
        "rise_faster_than_pid": frac("hinf_rise_time_s", "pid_rise_time_s"),
        "bandwidth_above_pid": frac("hinf_bandwidth_lti_rad_s", "pid_bandwidth_lti_rad_s", less=False),
        "disturbance_peak_below_pid_corners": frac(
            "hinf_disturbance_peak_lti_N", "pid_disturbance_peak_lti_N", subset=cr
        ),
        "all_stable": all(r["hinf_stable"] for r in rows),
        "rows": rows,
    }
    out["rise_target_met"] = out["rise_faster_than_pid"][0] == len(rows)
    out["bandwidth_target_met"] = out["bandwidth_above_pid"][0] == len(rows)
    out["disturbance_target_met"] = out["disturbance_peak_below_pid_corners"][0] == 9
    return out


def _imp_task(task):
    mats, spec, p, rate = task
    import control

    a, b, c, d, dt = mats
    r = run_plant("impedance", control.ss(a, b, c, d, dt), spec, p, 1.0, rate)
    return {"unstable": r["unstable"], "diverged": r["diverged"], "growth_per_s": r["growth_per_s"]}


def impedance_targets_mujoco(design, up, n_mc: int = 200, seed: int = 0, map_fn=None) -> dict:
    """MuJoCo stability of an impedance design at corners, loads, 2 K_v and ``n_mc`` box plants."""
    import control

    p0 = design.params
    plants = [(f"corner m{s[0]:g} b{s[1]:g} k{s[2]:g}", p0.scaled(*s)) for s in corner_scales()]
    plants += [(f"load {m:g} kg", p0.replace(load_mass=float(m))) for m in (0.0, 1.0, 5.0, 10.0, 20.0)]
    plants += [("environment 2 K_v", p0.replace(env_stiffness=2 * design.spec.k_v))]
    rng = np.random.default_rng(seed)
    plants += [(f"mc {i}", up.sea_params(d)) for i, d in enumerate(rng.uniform(-1, 1, (n_mc, up.n_delta)))]
    k = control.ss(design.runtime)
    mats = (k.A, k.B, k.C, k.D, float(k.dt))
    rows = list((map_fn or map)(_imp_task, [(mats, design.spec, p, design.rate_hz) for _l, p in plants]))
    for (label, _p), r in zip(plants, rows):
        r["plant"] = label
    unstable = [r["plant"] for r in rows if r["unstable"]]
    return {
        "n_plants": len(rows),
        "n_mc": n_mc,
        "unstable": unstable,
        "stable_everywhere": not unstable,
        "rows": rows,
        "z_fit_rad_s": (design.report or {}).get("z_fit_rad_s"),
    }
