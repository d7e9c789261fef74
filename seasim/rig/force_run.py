"""One force-control run on the fixed-load bench, and its LTI prediction.

Shared by the force scenarios (``pid_step``, ``step_uncertainty``, ``closed_loop_bode``,
``force_disturbance``), the sweep's ``step`` study and Monte Carlo workers (:func:`step_task`
is a top-level, picklable function of plain arguments). :func:`run_step` is the one force-step
run all of them use.
"""

from __future__ import annotations

import numpy as np

from ..controllers.faults import FaultyController, SensorFaults, parse_faults
from ..controllers.laws import ForceLaw
from ..controllers.safety import SafeController, SafetyLimits
from ..design.laws import force_law
from ..design.prediction import predict, sampled_force_loop
from ..metrics import step_metrics
from ..params import PAPER_SEA, SEAParams
from ..runtime import SEAChannels, simulate
from ..trace import Trace
from .model import RigOptions, load_rig

__all__ = ["run_force", "run_step", "step_task", "agreement_pct", "max_power", "resolve_faults"]


def max_power(p: SEAParams, w: np.ndarray | None = None) -> float:
    """The divergence bound on the bench's energy growth, W: (F_max + max|w|) V_max.

    A DC motor on the line F = F_max - b_m v delivers at most F_max V_max / 4 (at half speed),
    and a disturbance force w at the nut at most max|w| V_max while the nut moves no faster
    than V_max: the bound is four times the motor's most and so never trips a healthy run.
    """
    w_max = float(np.max(np.abs(w))) if w is not None and np.size(w) else 0.0
    return (p.f_max + w_max) * p.v_max


def run_force(
    law: ForceLaw,
    p: SEAParams,
    F_ref: np.ndarray,
    w: np.ndarray | None = None,
    delay: int = 1,
    observers=(),
    meta: dict | None = None,
    predict_lti: bool = True,
    integrator: str = "implicitfast",
    faults: SensorFaults | None = None,
    safety: SafetyLimits | None = None,
    log_states: bool = False,
) -> Trace:
    """Simulate ``law`` on the fixed-load bench with true parameters ``p``.

    ``F_ref`` and ``w`` are sampled at the control rate; the run lasts ``len(F_ref)`` samples. With ``predict_lti`` the trace gains
    ``sea/F_l_lti_N`` and ``sea/F_m_lti_N``: the same sampled loop through eq. 5 (python-control).

    ``faults`` (:class:`~seasim.controllers.faults.SensorFaults`) corrupts what the controller sees and caps
    the motor force (:class:`~seasim.controllers.faults.FaultyController`); the trace keeps the true F_l.
    ``safety`` (:class:`~seasim.controllers.safety.SafetyLimits`) adds the safety layer
    (:class:`~seasim.controllers.safety.SafeController`, outermost, so it sees the true sensors); its trip is
    logged in the trace (``safety/tripped``, ``meta["safety_trip"]``). The run stops with
    :class:`~seasim.errors.SimulationDiverged` if the state diverges or the energy grows beyond
    :func:`max_power`.
    """
    model = load_rig(p, RigOptions(integrator=integrator))
    channels = SEAChannels.from_model(model)
    meta = {"controller": law.label, "kind": law.kind, "weights": law.weights, "params": p.to_dict(), **(meta or {})}
    duration = len(F_ref) / law.rate_hz
    ctrl = law.runtime(channels.n, channels.f_max)
    dt = 1.0 / law.rate_hz
    if faults is not None and faults.active:
        ctrl = FaultyController(ctrl, faults, channels.spring_stiffness, dt)
        meta["faults"] = faults.to_dict()
    safe = None
    if safety is not None:
        ctrl = safe = SafeController(ctrl, safety, channels.spring_stiffness, dt, channels.names)
    trace = simulate(
        model,
        ctrl,
        duration,
        law.rate_hz,
        {"F_ref": F_ref},
        disturbance=w,
        channels=channels,
        delay_samples=delay,
        meta=meta,
        observers=observers,
        max_power_W=max_power(p, w),
        log_states=log_states,
    )
    if safe is not None:
        safe.annotate(trace)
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


def resolve_faults(faults) -> SensorFaults | None:
    """None, a preset name of :data:`~seasim.controllers.faults.FAULT_PRESETS` or a :class:`SensorFaults`."""
    if faults is None or isinstance(faults, SensorFaults):
        return faults
    return parse_faults(faults)


def run_step(law: ForceLaw, p: SEAParams, step: float, duration: float, **run) -> tuple[Trace, dict]:
    """A force step of ``step`` N for ``duration`` s: :func:`run_force` and the step's metrics.

    ``run`` goes to :func:`run_force` (``delay``, ``integrator``, ``predict_lti``, ``faults``,
    ``safety``, ``observers``, ``meta``, ``log_states``). Returns the trace and
    :func:`seasim.metrics.step_metrics` of F_l plus ``peak_motor_force_N``.
    """
    n = int(round(duration * law.rate_hz))
    tr = run_force(law, p, np.full(n, float(step)), **run)
    return tr, {**step_metrics(tr.t, tr["sea/F_l_N"], step), "peak_motor_force_N": float(np.abs(tr["sea/F_m_N"]).max())}


def step_task(
    kind: str,
    weights: str | None,
    rate_hz: float,
    scale: tuple[float, float, float],
    duration: float = 0.5,
    step: float = 10.0,
    keep_trace: bool = False,
    faults=None,
    safety: SafetyLimits | None = None,
    sea: SEAParams | None = None,
):
    """One step run with m_m, b_m, K_s of ``sea`` scaled by ``scale`` (the controller stays the nominal
    design for ``sea``; ``sea`` None is the paper's SEA).

    Returns the step metrics (``seasim.metrics.step_metrics``) and, with ``keep_trace``, the
    time and F_l arrays. ``faults`` (a preset name or :class:`SensorFaults`) and ``safety`` are
    passed to :func:`run_force`; with ``safety`` the result has ``safety_trip`` (None or the trip).
    """
    nominal = PAPER_SEA if sea is None else sea
    law = force_law(kind, weights, rate_hz, nominal)
    p = nominal.scaled(*scale)
    if safety is True:
        safety = SafetyLimits.for_sea(p)
    tr, metrics = run_step(
        law, p, step, duration, predict_lti=keep_trace, faults=resolve_faults(faults), safety=safety or None
    )
    out = {"scale_m": scale[0], "scale_b": scale[1], "scale_k": scale[2], **metrics}
    if safety:
        out["safety_trip"] = tr.meta["safety_trip"]
    if keep_trace:
        out["t_s"] = tr.t
        out["F_l_N"] = tr["sea/F_l_N"]
        out["F_l_lti_N"] = tr["sea/F_l_lti_N"]
        out["agreement_pct"] = agreement_pct(tr, step)
        out["trace"] = tr
    return out
