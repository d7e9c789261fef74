"""Loop analysis shared by the H-infinity and PID designs: norms, weight bounds, bandwidth,
margins, step metrics, disturbance rejection and the +-50 % parameter corners.

Methods (python-control/scipy everywhere):

- H-infinity norms: :func:`control.norm` with ``'inf'`` (slycot ``ab13dd``), infinite for an
  unstable system;
- weight bounds (Figure 7), bandwidth and peak values on a plot: a dense logarithmic frequency
  grid (:data:`OMEGA`, 2000 points per 9 decades; discrete systems up to Nyquist);
- bandwidth: first frequency where |T| falls 3 dB below |T(0)|, log-interpolated on the grid;
- margins: :func:`control.stability_margins` (gain margin in dB, phase margin in degrees);
- step metrics: :func:`control.step_response` on two windows (a fast one for the rise, a slow one
  sized by the slowest closed-loop pole for late overshoot); overshoot relative to the DC gain.
  Discrete systems are evaluated at the sampling instants.
"""

from __future__ import annotations

import itertools
import math
import warnings
from typing import Any

import control
import numpy as np
from scipy.optimize import minimize_scalar

from ..params import SEAParams
from .response import discrete_response
from .weights import Weights

__all__ = [
    "OMEGA",
    "DISTURBANCE",
    "is_stable",
    "hinf_norm",
    "loop_functions",
    "weight_check",
    "bandwidth",
    "margins",
    "lti_step_metrics",
    "disturbance_metrics",
    "corner_scales",
    "corners",
    "delay",
    "sampled_loop",
    "finite_or_none",
]

OMEGA = np.logspace(-2, 7, 2000)
"""Dense frequency grid for bounds and peaks, rad/s."""

DISTURBANCE = {"amplitude": 50.0, "omega": 2.0, "t_f": 5.0, "sigma": 1.0, "duration": 10.0}
"""The paper's section 5 input disturbance w(t) = A exp(-(t - t_f)^2 / (2 sigma^2)) sin(omega t)."""


def finite_or_none(x: float) -> float | None:
    """``float(x)`` if finite, else None (JSON has no infinity; None means infinite/undefined)."""
    x = float(x)
    return x if math.isfinite(x) else None


def is_stable(sys: control.LTI) -> bool:
    """All poles strictly inside the stability region (open left half plane / unit disc)."""
    p = control.ss(sys).poles() if control.ss(sys).nstates else np.array([])
    if control.isdtime(sys, strict=True):
        return bool(np.all(np.abs(p) < 1.0))
    return bool(np.all(np.real(p) < 0.0))


def hinf_norm(sys: control.LTI) -> float:
    """||sys||_inf; ``inf`` if unstable.

    Continuous systems: :func:`control.norm` (slycot ab13dd). Discrete systems: the peak on a grid
    (1500 log-spaced points from 1e-3 rad/s to Nyquist, 200 per decade) refined by a bounded scalar
    search around the largest point, because ab13dd returns inf for the sampled loops'
    near-integrator poles at z = 1 - 1e-7.
    """
    if not is_stable(sys):
        return math.inf
    if control.isdtime(sys, strict=True):
        s = control.ss(sys)
        top = math.log10(math.pi / s.dt)
        lw = np.linspace(-3.0, top, 1500)

        def mag(x: float) -> float:
            return float(abs(complex(np.squeeze(s(np.exp(1j * 10.0**x * s.dt))))))

        m = np.abs(np.squeeze(s(np.exp(1j * 10.0**lw * s.dt))))
        i = int(np.argmax(m))
        lo, hi = lw[max(i - 1, 0)], lw[min(i + 1, lw.size - 1)]
        best = float(m[i])
        if hi > lo:
            res = minimize_scalar(lambda x: -mag(x), bounds=(lo, hi), method="bounded", options={"xatol": 1e-7})
            best = max(best, -float(res.fun))
        return best
    return float(control.norm(control.ss(sys), "inf"))


def _freqresp(sys: control.LTI, omega: np.ndarray, dt: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    sys = control.ss(sys)
    if dt:
        omega = omega[omega < math.pi / dt]
        return omega, np.squeeze(sys(np.exp(1j * omega * dt)))
    return omega, np.squeeze(sys(1j * omega))


def loop_functions(g: control.LTI, k: control.LTI) -> dict[str, control.StateSpace]:
    """L = G K, S = 1/(1+L), T = L/(1+L), KS, GS for ``u = K (r - y)`` (K on e = r - y)."""
    g, k = control.ss(g), control.ss(k)
    l = g * k
    one = control.ss([], [], [], [[1.0]], g.dt if control.isdtime(g, strict=True) else 0)
    return {
        "L": l,
        "S": control.feedback(one, l),
        "T": control.feedback(l, 1),
        "KS": control.feedback(k, g),
        "GS": control.feedback(g, k),
    }


def weight_check(
    s_sys: control.LTI, ks_sys: control.LTI, weights: Weights, omega: np.ndarray = OMEGA
) -> dict[str, Any]:
    """Figure 7 on a dense grid: does |S| <= |W_e^-1| and |KS| <= |W_u^-1| hold everywhere?

    Returns the booleans and the smallest distance to each bound in dB (negative: violated).
    """
    _, s = _freqresp(s_sys, omega)
    _, ks = _freqresp(ks_sys, omega)
    we_inv = np.abs(np.squeeze(weights.we_inv()(1j * omega)))
    wu_inv = np.abs(np.squeeze(weights.wu_inv()(1j * omega)))
    s_margin = float(np.min(20 * np.log10(we_inv / np.maximum(np.abs(s), 1e-300))))
    ks_margin = float(np.min(20 * np.log10(wu_inv / np.maximum(np.abs(ks), 1e-300))))
    return {
        "S_below_We_inv": s_margin >= 0.0,
        "KS_below_Wu_inv": ks_margin >= 0.0,
        "S_margin_db": s_margin,
        "KS_margin_db": ks_margin,
        "weights_met": s_margin >= 0.0 and ks_margin >= 0.0,
    }


def bandwidth(t_sys: control.LTI, dt: float | None = None, omega: np.ndarray | None = None) -> float:
    """-3 dB bandwidth of ``t_sys`` relative to its DC gain, rad/s (inf if never below).

    The first crossing on a logarithmic grid (``omega``, default 400 points from 1e-2 rad/s to
    1e7 rad/s or Nyquist) is refined by bisection in log-frequency to 1e-6 relative.
    """
    if omega is None:
        top = math.log10(math.pi / dt) if dt else 7.0
        omega = np.logspace(-2, top, 400)[:-1]
    omega, h = _freqresp(t_sys, omega, dt)
    mag = np.abs(h)
    ref = abs(float(np.real(np.squeeze(control.dcgain(t_sys)))))
    level = ref / math.sqrt(2.0)
    below = np.nonzero(mag < level)[0]
    if ref == 0.0 or below.size == 0:
        return math.inf
    i = int(below[0])
    if i == 0:
        return float(omega[0])
    lo, hi = math.log(omega[i - 1]), math.log(omega[i])
    sys = control.ss(t_sys)
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        w = math.exp(mid)
        m = abs(complex(np.squeeze(sys(np.exp(1j * w * dt) if dt else 1j * w))))
        lo, hi = (mid, hi) if m >= level else (lo, mid)
    return float(math.exp(0.5 * (lo + hi)))


def margins(l_sys: control.LTI) -> dict[str, float]:
    """Gain margin (dB), phase margin (deg) and their frequencies, from control.stability_margins.

    Loops of more than 6 states are evaluated with python-control's ``frd`` method on a dense grid
    (5000 points, 1e-3 rad/s to 1e7 rad/s or Nyquist): its polynomial method overflows or silently
    finds no crossover on the 12-state impedance loops (measured). ``epsw`` keeps an integrator's
    phase at omega -> 0 from counting as a crossover.
    """
    l_sys = control.ss(l_sys)
    with warnings.catch_warnings():  # discrete loops: python-control notes its switch to the frd method
        warnings.simplefilter("ignore", UserWarning)
        warnings.simplefilter("ignore", RuntimeWarning)
        if l_sys.nstates > 6:
            dt = l_sys.dt if control.isdtime(l_sys, strict=True) else None
            top = math.log10(0.999 * math.pi / dt) if dt else 7.0
            data = control.frd(l_sys, np.logspace(-3, top, 5000))
        else:
            data = l_sys
        gm, pm, _sm, wpc, wgc, _wms = control.stability_margins(data, epsw=1e-6)
    gm_db = 20.0 * math.log10(gm) if (gm is not None and math.isfinite(gm) and gm > 0) else math.inf
    return {
        "gain_margin_db": gm_db,
        "phase_margin_deg": float(pm) if math.isfinite(pm) else math.inf,
        "w_phase_crossover": float(wpc) if math.isfinite(wpc) else math.nan,
        "w_gain_crossover": float(wgc) if math.isfinite(wgc) else math.nan,
    }


def _step(sys: control.LTI, tend: float, dt: float | None, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(0.0, tend, dt) if dt else np.linspace(0.0, tend, n)
    r = control.step_response(sys, t)
    return t, np.squeeze(np.asarray(r.outputs, dtype=float))


def lti_step_metrics(t_sys: control.LTI, dt: float | None = None, bw: float | None = None) -> dict:
    """Overshoot (%), 10-90 % rise time and 2 % settling time (s) of an LTI system's unit step response.

    (A simulated trace's step metrics are :func:`seasim.metrics.step_metrics`.)

    The final value is the DC gain (so a slow tail counts). Two windows: ``40/bandwidth`` for the
    rise and ``6/|slowest pole|`` (capped at 20 s; discrete: at most 3000 and 6000 samples) for
    late peaks.
    """
    yf = float(np.real(np.squeeze(control.dcgain(t_sys))))
    bw = bandwidth(t_sys, dt) if bw is None else bw
    bw = bw if math.isfinite(bw) and bw > 0 else 1e4
    p = control.ss(t_sys).poles()
    if dt:
        p = np.log(np.maximum(np.abs(p), 1e-300)) / dt
    slow = float(np.min(np.abs(np.real(p)))) if p.size else 1.0
    t_fast = min(max(40.0 / bw, 0.02), 2.0)
    t_slow = min(max(6.0 / max(slow, 1e-6), t_fast), 20.0)
    if dt:
        t_fast = min(max(t_fast, 200 * dt), 3000 * dt)
        t_slow = min(max(t_slow, t_fast), 6000 * dt)
    t1, y1 = _step(t_sys, t_fast, dt)
    t2, y2 = _step(t_sys, t_slow, dt)
    peak = max(float(y1.max()), float(y2.max()))
    overshoot = max(0.0, (peak - yf) / abs(yf) * 100.0) if yf != 0 else math.inf
    i10 = np.nonzero(y1 >= 0.1 * yf)[0]
    i90 = np.nonzero(y1 >= 0.9 * yf)[0]
    rise = float(t1[i90[0]] - t1[i10[0]]) if i90.size and i10.size else math.nan
    out = np.nonzero(np.abs(y2 - yf) > 0.02 * abs(yf))[0]
    settling = float(t2[min(out[-1] + 1, t2.size - 1)]) if out.size else 0.0
    return {
        "overshoot_pct": overshoot,
        "rise_time_s": rise,
        "settling_time_s": settling,
        "final_value": yf,
        "peak": peak,
    }


def disturbance_metrics(gs_sys: control.LTI, dt: float | None = None, simulate: bool | None = None) -> dict:
    """Input disturbance -> output: |GS(j 2)| and the peak response to the paper's w(t).

    ``gs_sys`` maps the disturbance added to the motor force [N] to the regulated output. The
    response is simulated on a 5 ms grid (exact for the piecewise-linear input; w(t) is a 2 rad/s
    signal) for continuous systems; discrete ones are only simulated if ``simulate`` (slow:
    10 s at the control rate), else ``peak_response`` is None.
    """
    d = DISTURBANCE
    h = np.squeeze(control.ss(gs_sys)(np.exp(1j * d["omega"] * dt) if dt else 1j * d["omega"]))
    if dt and not simulate:
        return {"gain_at_2rad_s": float(abs(h)), "peak_response": None}
    step = dt if dt else 5e-3
    t = np.arange(0.0, d["duration"], step)
    w = d["amplitude"] * np.exp(-((t - d["t_f"]) ** 2) / (2 * d["sigma"] ** 2)) * np.sin(d["omega"] * t)
    y = np.squeeze(discrete_response(gs_sys, t, w))  # forced_response's numbers; fast when discrete
    return {"gain_at_2rad_s": float(abs(h)), "peak_response": float(np.max(np.abs(y)))}


def corner_scales(frac: float = 0.5) -> list[tuple[float, float, float]]:
    """The 8 corners of the paper's uncertainty box: (m_m, b_m, K_s) scale factors, each 1 -+ ``frac``.

    The one source of the +-50 % corners (design reports, the step scenario, the fault table);
    order: m slowest, k fastest, minus before plus (``(0.5, 0.5, 0.5), (0.5, 0.5, 1.5), ...``).
    """
    return [(1.0 + a * frac, 1.0 + b * frac, 1.0 + c * frac) for a, b, c in itertools.product((-1, 1), repeat=3)]


def corners(p: SEAParams, frac: float = 0.5) -> list[tuple[str, SEAParams]]:
    """The 8 corners of m_m, b_m, K_s each scaled by (1 -+ frac), labelled like ``m-b+k-``."""
    out = []
    for scale in corner_scales(frac):
        label = "m%sb%sk%s" % tuple("+" if s > 1.0 else "-" for s in scale)
        out.append((label, p.scaled(m=scale[0], b=scale[1], k=scale[2])))
    return out


def delay(dt: float, samples: int = 1) -> control.StateSpace:
    """z^-samples as a discrete state space (the runtime's computation delay)."""
    if samples == 0:
        return control.ss([], [], [], [[1.0]], dt)
    a = np.eye(samples, k=-1)
    b = np.zeros((samples, 1))
    b[0, 0] = 1.0
    c = np.zeros((1, samples))
    c[0, -1] = 1.0
    return control.ss(a, b, c, [[0.0]], dt)


def sampled_loop(
    g_cont: control.LTI,
    k_disc: control.LTI,
    dt: float,
    delay_samples: int = 1,
    g_disc: control.StateSpace | None = None,
) -> dict[str, control.StateSpace]:
    """Loop functions of the sampled-data loop: ZOH plant, controller ``k_disc`` on e, delay.

    The plant is discretised exactly for a zero-order-hold input (``c2d(..., 'zoh')``); the
    controller output computed from the samples at k is applied at k + ``delay_samples``.
    ``g_disc`` may pass that ZOH plant when it is already known.
    """
    gd = g_disc if g_disc is not None else control.c2d(control.ss(g_cont), dt, "zoh")
    gdel = gd * delay(dt, delay_samples)
    return loop_functions(gdel, control.ss(k_disc))
