"""``force_disturbance`` (paper Figures 10 and 11): trapezoidal force reference, Gaussian-windowed
sinusoidal disturbance added to the controller's force.

Reference: :data:`seasim.signals.PAPER_FORCE_TRAPEZOID` (0 -> 10 N in 1 s, 3 s at 10 N,
-> -10 N in 2 s, 3 s at -10 N, -> 0 N in 1 s, 2 s at 0). Disturbance: w(t) = A exp(-(t -
t_f)^2 / (2 sigma^2)) sin(omega t), A = 50 N, omega = 2 rad/s, t_f = 5 s, sigma = 1 s, a force
at the plant input (the nut). Metrics: peak and RMS of F_ref - F_l over t_f +- 3 sigma.
"""

from __future__ import annotations

import numpy as np

from ..design.laws import force_law
from ..errors import check
from ..metrics import peak, rms
from ..rig.force_run import agreement_pct, run_force
from ..signals import PAPER_FORCE_TRAPEZOID, GaussianSine, trapezoid
from ..viz.plotting import plt, save_figure
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .force_options import ForceOptions, safety_metrics

__all__ = ["ForceDisturbanceOptions", "run", "SCENARIO"]


@options_class
class ForceDisturbanceOptions(ForceOptions):
    """Options of ``force_disturbance``."""

    amplitude: float = opt(50.0, "disturbance amplitude A, N, finite")
    omega: float = opt(2.0, "disturbance frequency, rad/s, >= 0")
    duration: float = opt(12.0, "simulated time, s, in (0, 60]")

    def validate(self):
        super().validate()
        check_finite(self, "duration")  # amplitude, omega: GaussianSine.validate
        check(0 < self.duration <= 60, "--duration", self.duration, "seconds in (0, 60]")
        GaussianSine(self.amplitude, self.omega).validate()
        check_samples("--duration", self.duration, self.duration, self.rate)
        return self

    def duration_s(self) -> float:
        return self.duration


def run(options: ForceDisturbanceOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The H-infinity and PID runs; writes Figures 10 and 11 into ``out``."""
    options, out = prepare(options, ForceDisturbanceOptions, out, "force_disturbance")
    options = options.resolved()  # the rate of a --controller file
    dist = GaussianSine(options.amplitude, options.omega).validate()
    n = int(round(options.duration * options.rate))
    t = np.arange(n) / options.rate
    ref = trapezoid(t, PAPER_FORCE_TRAPEZOID)
    w = dist(t)
    lo, hi = dist.window
    sea = options.sea_setup()[1]
    faults, safety = options.sensor_faults(), options.safety_limits(sea)
    traces, metrics = {}, {}
    for kind, weights in (("hinf", options.weights), ("pid", None)):
        law = (kind == "hinf" and options.file_law()) or force_law(kind, weights, options.rate, sea)
        tr = run_force(
            law,
            sea,
            ref,
            w,
            delay=options.delay,
            observers=observers,
            meta={"scenario": "force_disturbance", "disturbance": dist.__dict__},
            faults=faults,
            safety=safety,
        )
        e = tr["sea/F_ref_N"] - tr["sea/F_l_N"]
        win = (tr.t >= lo) & (tr.t <= hi)  # empty for a run that ends before the window: no figure
        metrics[kind] = {
            "peak_error_N": peak(e[win]) if win.any() else None,
            "rms_error_N": rms(e[win]) if win.any() else None,
            "peak_error_N_whole_run": peak(e),
            "agreement_pct": agreement_pct(tr, 10.0),
            "peak_motor_force_N": peak(tr["sea/F_m_N"]),
        }
        traces[f"disturbance_{kind}"] = tr
    metrics["window_s"] = [lo, hi]
    metrics["window_covered"] = bool(options.duration >= hi)
    metrics["faults"] = faults.to_dict() if faults is not None else None
    if safety is not None:
        metrics["safety_trip"] = safety_metrics(traces)
    metrics["weights"] = options.weights
    fig10, ax = plt.subplots(figsize=(7, 3))
    ax.plot(t, w, "C3")
    ax.axvspan(lo, hi, color="C3", alpha=0.07, label="t_f +- 3 sigma (metric window)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("disturbance w [N]")
    ax.set_title(
        f"Figure 10: w(t) = {dist.amplitude:g} exp(-(t-{dist.t_f:g})^2/(2*{dist.sigma:g}^2)) sin({dist.omega:g} t)"
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    p10 = save_figure(fig10, out / "figure10_disturbance.png")
    fig11, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(t, ref, "k--", lw=1, label="F_ref")
    for i, kind in enumerate(("hinf", "pid")):
        tr = traces[f"disturbance_{kind}"]
        label = tr.meta["controller"]
        a1.plot(tr.t, tr["sea/F_l_N"], f"C{i}", lw=1.4, label=f"{label}, MuJoCo")
        a1.plot(tr.t, tr["sea/F_l_lti_N"], f"C{i}:", lw=2, label=f"{label}, LTI prediction")
        a2.plot(tr.t, tr["sea/F_ref_N"] - tr["sea/F_l_N"], f"C{i}", lw=1.2, label=_legend(label, metrics[kind]))
    a1.set_ylabel("load force F_l [N]")
    a1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    a1.grid(True, alpha=0.3)
    a2.axvspan(lo, hi, color="C3", alpha=0.07)
    a2.set_ylabel("error F_ref - F_l [N]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    a2.grid(True, alpha=0.3)
    fig11.suptitle(f"Figure 11: trapezoidal force reference with external disturbance ({options.weights} weights)")
    p11 = save_figure(fig11, out / f"figure11_disturbance_{options.weights}.png")
    return ScenarioResult(traces, metrics, [p10, p11])


def _legend(label: str, m: dict) -> str:
    if m["peak_error_N"] is None:
        return f"{label}: the run ends before the metric window"
    return f"{label}: peak {m['peak_error_N']:.3f} N, RMS {m['rms_error_N']:.3f} N"


SCENARIO = Scenario(
    "force_disturbance",
    "Figures 10-11: trapezoidal force reference with Gaussian-windowed disturbance",
    ForceDisturbanceOptions,
    run,
    headline=(
        "weights",
        "*.peak_error_N",
        "*.rms_error_N",
        "*.peak_motor_force_N",
        "*.agreement_pct",
        "window_covered",
    ),
)
