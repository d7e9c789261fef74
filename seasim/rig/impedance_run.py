"""One impedance-control run on the free-load bench, the desired trajectory and the LTI prediction.

The paper's impedance controller (section 4, Figure 6) makes the end-effector follow
x_d = x_ref + sigma Z(s) F_l, Z(s) = 1/(B_v s + K_v). :func:`run_impedance` simulates it in
MuJoCo, computes x_d from the *measured* F_l (Z discretised like the controller, Tustin), and
predicts the same sampled loop with python-control
(:func:`seasim.design.impedance.impedance_closed_loop`: free-load plant under a zero-order hold,
one-sample computation delay).

The disturbance w(t) acts either at the plant input (``at="input"``, a force on the nut: the
paper's "introduced in the system input") or on the load (``at="load"``, an external force on
the end-effector: what a person or an environment exerts).
"""

from __future__ import annotations

import control
import numpy as np

from ..controllers.laws import ImpedanceLaw
from ..design.impedance import impedance_closed_loop, impedance_tf
from ..design.prediction import discrete_response
from ..errors import check
from ..metrics import peak, rms
from ..model import names as N
from ..params import PAPER_SEA, SEAParams
from ..runtime import SEAChannels, simulate
from ..trace import Trace
from .model import RigOptions, load_rig

__all__ = ["run_impedance", "impedance_metrics", "DISTURBANCE_AT"]

DISTURBANCE_AT = {"input": N.DISTURBANCE, "load": N.LOAD_FORCE}


def run_impedance(
    law: ImpedanceLaw,
    x_ref: np.ndarray,
    w: np.ndarray | None = None,
    at: str = "input",
    p: SEAParams = PAPER_SEA,
    delay: int = 1,
    observers=(),
    meta: dict | None = None,
) -> Trace:
    """Simulate ``law`` on the free-load bench; ``x_ref`` [m] and ``w`` [N] sampled at the control rate.

    The trace gains ``sea/x_d_m`` (desired trajectory from the measured F_l) and ``sea/x_l_lti_m``,
    ``sea/F_l_lti_N`` (LTI prediction).
    """
    check(at in DISTURBANCE_AT, "disturbance location", at, "one of " + ", ".join(DISTURBANCE_AT))
    model = load_rig(p, RigOptions(load="free"))
    channels = SEAChannels.from_model(model, disturbance=DISTURBANCE_AT[at])
    dt = 1.0 / law.rate_hz
    meta = {
        "controller": law.label,
        "kind": law.kind,
        "weights": law.weights,
        "disturbance_at": at,
        "params": p.to_dict(),
        "spec": law.spec.to_dict(),
        **(meta or {}),
    }
    trace = simulate(
        model,
        law.runtime(channels.n),
        len(x_ref) * dt,
        law.rate_hz,
        {"x_ref": x_ref},
        disturbance=w,
        channels=channels,
        delay_samples=delay,
        meta=meta,
        observers=observers,
        log_states=bool(observers),
    )
    assert len(trace) == len(x_ref)
    t = np.arange(len(trace)) * dt
    zd = control.c2d(control.ss(impedance_tf(law.spec)), dt, "tustin")
    zf = discrete_response(zd, t, trace["sea/F_l_N"])
    trace.columns["sea/x_d_m"] = trace["sea/x_ref_m"] + law.spec.z_sign * np.array(zf, dtype=float).ravel()
    loop = impedance_closed_loop(p, law.ss, dt, delay)
    w_arr = np.zeros(len(x_ref)) if w is None else np.asarray(w, float)
    u = np.vstack([x_ref, w_arr if at == "load" else 0 * w_arr, w_arr if at == "input" else 0 * w_arr])
    rho = float(np.max(np.abs(np.linalg.eigvals(loop.A)))) if loop.nstates else 0.0
    if rho >= 1.0:
        # an unstable sampled loop has no bounded LTI prediction (it would overflow to inf): say so instead
        trace.columns["sea/x_l_lti_m"] = np.full(len(t), np.nan)
        trace.columns["sea/F_l_lti_N"] = np.full(len(t), np.nan)
        trace.meta["lti_prediction"] = f"none: the sampled LTI loop is unstable (spectral radius {rho:.6g})"
        return trace
    y = discrete_response(loop, t, u)
    trace.columns["sea/x_l_lti_m"] = np.array(y[0], dtype=float)
    trace.columns["sea/F_l_lti_N"] = np.array(y[1], dtype=float)
    return trace


def impedance_metrics(trace: Trace, window: tuple[float, float] | None = None) -> dict:
    """Tracking of x_d by x_l (mm), and MuJoCo against LTI (% of the larger of |x_d| and |x_ref| peaks)."""
    sel = np.ones(len(trace), bool) if window is None else (trace.t >= window[0]) & (trace.t <= window[1])
    e = (trace["sea/x_l_m"] - trace["sea/x_d_m"])[sel]
    scale = max(peak(trace["sea/x_d_m"]), peak(trace["sea/x_ref_m"]), 1e-12)
    return {
        "peak_error_mm": 1e3 * peak(e),
        "rms_error_mm": 1e3 * rms(e),
        "desired_peak_mm": 1e3 * peak(trace["sea/x_d_m"][sel]),
        "rms_error_pct": 100 * rms(e) / scale,
        "peak_F_l_N": peak(trace["sea/F_l_N"]),
        "peak_motor_force_N": peak(trace["sea/F_m_N"]),
        "agreement_pct": 100 * rms(trace["sea/x_l_m"] - trace["sea/x_l_lti_m"]) / scale,
        "window_s": None if window is None else list(window),
    }
