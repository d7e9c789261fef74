"""The exo_walk metrics: steps, fall, body-weight support, GRF, stance slip, ZMP and CoP, saturation, energy.

Each figure is computed from what :class:`~.contact.GroundRecorder` and the control loop logged and
from the plan (:class:`~.plan.WalkPlan`); thresholds are stated here:

- a foot is *loaded* when its vertical ground force exceeds :data:`LOADED` of the supported
  weight (1 - f) W, and *unloaded* below :data:`UNLOADED` of it;
- a planned step counts as completed when the walker has not fallen by then, the foot was
  unloaded over the middle half of its planned swing, was loaded again within
  [t1 - 0.15 s, t1 + 0.25 s] of the planned touch-down t1, and in the middle of the double support
  that follows it stands the planned step ahead of (or beside) the other foot within :data:`FOOTHOLD_TOLERANCE` (the step
  is judged against the foot it steps from; the absolute drift from the planned footholds, which
  adds up over the walk, is reported as ``foothold_error_mm``); ``steps_completed`` counts the
  completed steps from the first one up to the first that is not;
- stance slip: within each interval a foot stays loaded, the largest forward/backward distance of
  its sole centre from where it was at the interval's first sample;
- ``zmp_in_support_pct``: share of the planning samples where the planned ZMP (the full model's
  dynamics along the reference) lies in the support interval of the planned stance feet;
- ``cop_zmp_rms_mm``: RMS distance between the measured centre of pressure of both feet and the
  planned ZMP over the recorded samples with the feet loaded (total vertical force above LOADED).
"""

from __future__ import annotations

import math

import numpy as np

from ...metrics import peak, rms
from ..checks.energy import energy_balance
from .zmp import in_support

__all__ = ["walk_metrics", "LOADED", "UNLOADED", "FOOTHOLD_TOLERANCE"]

LOADED = 0.10
"""A foot carries more than this fraction of the supported weight (1 - f) W: it stands."""
UNLOADED = 0.02
"""A foot carries less than this fraction of the supported weight: it is off the floor."""
FOOTHOLD_TOLERANCE = 0.03
"""A step lands within this distance of the planned step from the other foot, m."""


def _intervals(mask):
    """[start, stop) index pairs of the runs of True in ``mask``."""
    m = np.r_[False, np.asarray(mask, bool), False]
    d = np.flatnonzero(np.diff(m.astype(int)))
    return list(zip(d[::2], d[1::2]))


def step_results(rec, plan, walk, sole_offset: float) -> list:
    """Per planned step: ``{"leg", "t_liftoff_s", "t_touchdown_s", "completed", "step_error_mm", "foothold_error_mm",
    "why"}``."""
    n = rec.n
    t, fz, sole = rec.t[:n], rec.fz[:n], rec.sole[:n, :, 0]
    w_sup = (1.0 - walk.bws.fraction) * walk.weight
    out = []
    for s in plan.swings:
        leg = s.leg
        res = {
            "leg": "lr"[leg],
            "t_liftoff_s": float(s.t0),
            "t_touchdown_s": float(s.t1),
            "completed": False,
            "step_error_mm": None,
            "foothold_error_mm": None,
            "why": "",
        }
        t_check = s.t1 + 0.5 * (0.5 - plan.gait.swing_fraction) * plan.gait.period_s  # mid double support
        if t_check > t[-1] + 1e-9:
            res["why"] = "the run ended before the step"
        elif rec.fall_time is not None and rec.fall_time <= t_check:
            res["why"] = f"fell at {rec.fall_time:.3f} s"
        else:
            a, b = s.t0 + 0.25 * (s.t1 - s.t0), s.t0 + 0.75 * (s.t1 - s.t0)
            mid = (t >= a) & (t <= b)
            near = (t >= s.t1 - 0.15) & (t <= s.t1 + 0.25)
            k = int(np.searchsorted(t, t_check))
            k = min(k, n - 1)
            other = [w for w in plan.swings if w.leg != leg and w.t1 <= s.t0]
            x_other = other[-1].x1 if other else 0.0
            err = (sole[k, leg] - sole[k, 1 - leg]) - (s.x1 - x_other)
            res["step_error_mm"] = 1e3 * float(err)
            res["foothold_error_mm"] = 1e3 * float(sole[k, leg] - (s.x1 + sole_offset))
            if mid.any() and fz[mid, leg].max() > UNLOADED * w_sup:
                res["why"] = "the foot did not leave the floor"
            elif not (fz[near, leg] > LOADED * w_sup).any():
                res["why"] = "the foot did not land"
            elif abs(err) > FOOTHOLD_TOLERANCE:
                res["why"] = f"step {1e3 * err:+.1f} mm off the planned step"
            else:
                res["completed"] = True
        out.append(res)
    return out


def stance_slip(rec, walk) -> dict:
    """Largest sole-centre travel within a loaded stance interval, per foot, m."""
    n = rec.n
    w_sup = (1.0 - walk.bws.fraction) * walk.weight
    out = {}
    for leg, side in enumerate("lr"):
        worst = 0.0
        for a, b in _intervals(rec.fz[:n, leg] > LOADED * w_sup):
            x = rec.sole[a:b, leg, 0]
            worst = max(worst, float(np.abs(x - x[0]).max()))
        out[side] = worst
    return out


def walk_metrics(trace, rec, plan, walk, exo, sole_offset: float, warnings) -> dict:
    """All exo_walk metrics (module docstring) of one run."""
    names = exo.names
    n = rec.n
    w_sup = (1.0 - walk.bws.fraction) * walk.weight
    steps = step_results(rec, plan, walk, sole_offset)
    completed = 0
    for s in steps:
        if not s["completed"]:
            break
        completed += 1
    fz_tot = rec.fz[:n].sum(axis=1)
    zmp_rec = np.interp(rec.t[:n], plan.t, plan.dyn.zmp_x)
    loaded = fz_tot > LOADED * w_sup
    cop = rec.cop_total
    dev = (cop - zmp_rec)[loaded & np.isfinite(cop)]
    inside = in_support(plan.dyn.zmp_x, plan.support)
    margin = np.minimum(plan.dyn.zmp_x - plan.support[:, 0], plan.support[:, 1] - plan.dyn.zmp_x)
    slip = stance_slip(rec, walk)
    joints, sat = {}, {}
    for i, name in enumerate(names):
        e = trace[f"{name}/q_rad"] - trace[f"{name}/q_ref_rad"]
        fmax = exo.mounts[i].params.f_max
        s = np.abs(trace[f"{name}/F_m_cmd_N"]) >= fmax
        sat[name] = 100.0 * float(s.mean())
        joints[name] = {
            "rms_error_deg": math.degrees(rms(e)),
            "peak_error_deg": math.degrees(peak(e)),
            "peak_F_l_N": peak(trace[f"{name}/F_l_N"]),
            "saturation_pct": sat[name],
            "peak_nut_speed_m_per_s": peak(trace[f"{name}/v_m_m_per_s"]),
            "peak_spring_deflection_pct_of_travel": 100.0
            * peak(trace[f"{name}/F_l_N"])
            / exo.mounts[i].params.k_s
            / exo.mounts[i].params.spring_travel,
        }
    energy = energy_balance(trace, names, exo.mounts[0].params)
    pel = rec.pelvis[:n]
    return {
        "steps_planned": len(plan.swings),
        "steps_completed": completed,
        "steps": steps,
        "fell": rec.fall_time is not None,
        "fall_time_s": rec.fall_time,
        "foothold_error_mm": [s["foothold_error_mm"] for s in steps],
        "fall_reason": rec.fall_reason,
        "fall_rule": f"pelvis (hip joint centre) below {rec.fall_height} m, or a floor contact of a geom "
        "that is not part of a foot",
        "bws_fraction": float(rec.bws[:n].mean() / walk.weight),
        "bws_fraction_nominal": walk.bws.fraction,
        "bws_force_range_N": [float(rec.bws[:n].min()), float(rec.bws[:n].max())],
        "body_weight_N": walk.weight,
        "body_mass_kg": walk.mass,
        "peak_vertical_grf_ratio": float(fz_tot.max() / w_sup),
        "mean_vertical_grf_ratio": float(fz_tot.mean() / w_sup),
        "max_stance_slip_mm": 1e3 * max(slip.values()),
        "stance_slip_mm": {k: 1e3 * v for k, v in slip.items()},
        "zmp_in_support_pct": 100.0 * float(inside.mean()),
        "zmp_support_margin_min_mm": 1e3 * float(margin.min()),
        "zmp_plan_error_vs_desired_mm": 1e3 * float(plan.iterations[-1]),
        "cop_zmp_rms_mm": 1e3 * rms(dev) if len(dev) else None,
        "cop_zmp_peak_mm": 1e3 * peak(dev) if len(dev) else None,
        "saturation_pct": sat,
        "joints": joints,
        "energy_residual_pct": energy["total"]["residual_pct_of_motor_positive_work"],
        "energy": energy["total"],
        "distance_walked_m": float(pel[-1, 0] - pel[0, 0]),
        "planned_distance_m": float(plan.pelvis[-1, 0] - plan.pelvis[0, 0]),
        "mean_speed_m_per_s": float((pel[-1, 0] - pel[0, 0]) / max(rec.t[n - 1], 1e-9)),
        "pelvis_pitch_peak_deg": math.degrees(float(np.abs(pel[:, 2]).max())),
        "mujoco_warnings": list(warnings),
    }
