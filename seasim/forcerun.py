"""One force-control run on the fixed-load bench, and its LTI prediction.

Shared by the force scenarios (``step_uncertainty``, ``closed_loop_bode``,
``force_disturbance``) and by Monte Carlo workers (:func:`step_task` is a top-level,
picklable function of plain arguments).
"""

from __future__ import annotations

import numpy as np

from .controllers import ForceLaw, force_law
from .lti import predict, sampled_force_loop
from .metrics import step_metrics
from .model import BenchOptions, load_bench
from .params import PAPER_SEA, SEAParams
from .runtime import SEAChannels, simulate
from .trace import Trace

__all__ = ["run_force", "step_task", "agreement_pct"]


def run_force(law: ForceLaw, p: SEAParams, F_ref: np.ndarray, w: np.ndarray | None = None,
              delay: int = 1, observers=(), meta: dict | None = None, predict_lti: bool = True,
              integrator: str = "implicitfast") -> Trace:
    """Simulate ``law`` on the fixed-load bench with true parameters ``p``.

    ``F_ref`` and ``w`` are sampled at the control rate; the run lasts ``len(F_ref)`` samples. With ``predict_lti`` the trace gains
    ``sea/F_l_lti_N`` and ``sea/F_m_lti_N``: the same sampled loop through eq. 5 (python-control).
    """
    model = load_bench(p, BenchOptions(integrator=integrator))
    channels = SEAChannels.from_model(model)
    meta = {"controller": law.label, "kind": law.kind, "weights": law.weights, "params": p.to_dict(),
            **(meta or {})}
    duration = len(F_ref) / law.rate_hz
    trace = simulate(model, law.runtime(channels.n, channels.f_max), duration, law.rate_hz, {"F_ref": F_ref},
                     disturbance=w, channels=channels, delay_samples=delay, meta=meta, observers=observers)
    if predict_lti:
        assert len(trace) == len(F_ref), (len(trace), len(F_ref))
        pred = predict(sampled_force_loop(p, law.ss, delay), F_ref, w)
        trace.columns["sea/F_l_lti_N"] = pred["F_l_N"]
        trace.columns["sea/F_m_lti_N"] = pred["F_m_N"]
    return trace


def agreement_pct(trace: Trace, amplitude: float) -> float:
    """RMS of MuJoCo minus LTI F_l, in % of ``amplitude`` (the reference amplitude)."""
    d = trace["sea/F_l_N"] - trace["sea/F_l_lti_N"]
    return float(100 * np.sqrt(np.mean(d**2)) / abs(amplitude))


def step_task(kind: str, weights: str | None, rate_hz: float, scale: tuple[float, float, float],
              duration: float = 0.5, step: float = 10.0, keep_trace: bool = False):
    """One step run with m_m, b_m, K_s scaled by ``scale`` (the controller stays nominal).

    Returns the step metrics (``seasim.metrics.step_metrics``) and, with ``keep_trace``, the
    time and F_l arrays.
    """
    law = force_law(kind, weights, rate_hz)
    p = PAPER_SEA.scaled(*scale)
    n = int(round(duration * rate_hz))
    ref = np.full(n, float(step))
    tr = run_force(law, p, ref, predict_lti=keep_trace)
    out = {"scale_m": scale[0], "scale_b": scale[1], "scale_k": scale[2],
           **step_metrics(tr.t, tr["sea/F_l_N"], step),
           "peak_motor_force_N": float(np.abs(tr["sea/F_m_N"]).max())}
    if keep_trace:
        out["t_s"] = tr.t
        out["F_l_N"] = tr["sea/F_l_N"]
        out["F_l_lti_N"] = tr["sea/F_l_lti_N"]
        out["agreement_pct"] = agreement_pct(tr, step)
        out["trace"] = tr
    return out
