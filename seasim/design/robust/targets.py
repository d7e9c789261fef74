"""The issue's force targets measured on one exact sampled-data loop (2-DOF runtime law + plant)."""

from __future__ import annotations

from typing import Any

import control
import numpy as np

from ...params import SEAParams
from ..analysis import bandwidth, disturbance_metrics, is_stable, lti_step_metrics
from ..prediction import sampled_force_loop

__all__ = ["force_loop_targets"]


def force_loop_targets(
    runtime: control.StateSpace, p: SEAParams, delay_samples: int = 1, disturbance_peak: bool = False
) -> dict[str, Any] | None:
    """Bandwidth, overshoot, rise time, disturbance gain (and peak) and motor force of one loop.

    ``runtime``: discrete law (F_ref, F_l) -> F_m; ``p``: the true plant. The loop is the runtime's
    (ZOH plant, ``delay_samples``). None if unstable. ``disturbance_peak`` simulates the paper's
    w(t) (10 s at the control rate: slow).
    """
    loop = sampled_force_loop(p, runtime, delay_samples)
    if not is_stable(loop):
        return None
    dt = loop.dt
    t_sys = control.ss(loop.A, loop.B[:, :1], loop.C[:1], loop.D[:1, :1], dt)
    g_sys = control.ss(loop.A, loop.B[:, 1:2], loop.C[:1], loop.D[:1, 1:2], dt)
    bw = bandwidth(t_sys, dt)
    st = lti_step_metrics(t_sys, dt, bw)
    t = np.arange(0.0, 0.05, dt)
    um = control.step_response(control.ss(loop.A, loop.B[:, :1], loop.C[1:2], loop.D[1:2, :1], dt), t).outputs
    dm = disturbance_metrics(g_sys, dt, simulate=disturbance_peak)
    return {
        "bandwidth_rad_s": bw,
        "overshoot_pct": st["overshoot_pct"],
        "rise_time_s": st["rise_time_s"],
        "disturbance_gain_at_2rad_s": dm["gain_at_2rad_s"],
        "disturbance_peak_N": dm["peak_response"],
        "peak_motor_force_10N_N": 10.0 * float(np.max(np.abs(um))),
    }
