"""Options and shared body of the two impedance scenarios (paper Figures 12 and 13)."""

from __future__ import annotations

import numpy as np

from ..design.laws import impedance_law
from ..errors import check
from ..rig.impedance_run import DISTURBANCE_AT, impedance_metrics, run_impedance
from ..signals import GaussianSine, trapezoid
from ..viz.plotting import plt, save_figure
from .base import ScenarioResult, check_samples
from .cli_options import check_finite, opt, options_class
from .force_options import ForceOptions

__all__ = ["POSITION_TRAPEZOID_MM", "DISTURBANCES", "DISTURBANCE_AT_HELP", "ImpedanceOptions", "run_case"]

DISTURBANCES = tuple(DISTURBANCE_AT)
"""Where the disturbance w(t) can act."""
DISTURBANCE_AT_HELP = "where w(t) acts: input (on the nut, as printed) or load"

POSITION_TRAPEZOID_MM = ((0.0, 0.0), (1.0, 5.0), (4.0, 5.0), (6.0, -5.0), (9.0, -5.0), (10.0, 0.0), (12.0, 0.0))
"""Trapezoidal position reference of Figure 12, (s, mm): the force profile's shape at 5 mm (the paper gives
no amplitude)."""


@options_class
class ImpedanceOptions(ForceOptions):
    """Options of the impedance scenarios (the force options, the disturbance, the run time)."""

    CONTROLLER_KIND = "impedance"

    amplitude: float = opt(50.0, "disturbance amplitude A, N, finite")
    disturbance_at: str = opt("input", DISTURBANCE_AT_HELP, choices=DISTURBANCES)
    duration: float = opt(12.0, "simulated time, s, in (0, 60]")

    def validate(self):
        super().validate()
        check_finite(self, "duration")  # amplitude: GaussianSine.validate
        check(
            self.disturbance_at in DISTURBANCE_AT,
            "--disturbance-at",
            self.disturbance_at,
            "one of " + ", ".join(DISTURBANCE_AT),
        )
        check(0 < self.duration <= 60, "--duration", self.duration, "seconds in (0, 60]")
        GaussianSine(self.amplitude).validate()
        check_samples("--duration", self.duration, self.duration, self.rate)
        return self

    def duration_s(self) -> float:
        return self.duration


def run_case(
    options: ImpedanceOptions, out, observers, case: str, reference: bool, fig_no: int, title: str
) -> ScenarioResult:
    """The H-infinity and PID impedance runs of ``case``; writes the figure into ``out``."""
    at = options.disturbance_at
    dist = GaussianSine(options.amplitude).validate()
    n = int(round(options.duration * options.rate))
    t = np.arange(n) / options.rate
    x_ref = trapezoid(t, POSITION_TRAPEZOID_MM) * 1e-3 if reference else np.zeros(n)
    w = dist(t)
    traces, per = {}, {}
    sea = options.sea_setup()[1]
    for kind in ("hinf", "pid"):
        law = (kind == "hinf" and options.file_law()) or impedance_law(kind, options.weights, options.rate, sea)
        obs = observers if kind == "hinf" else ()
        tr = run_impedance(
            law,
            x_ref,
            w,
            at,
            p=sea,
            delay=options.delay,
            observers=obs,
            meta={"scenario": f"impedance_{case}", "disturbance": dist.__dict__},
        )
        traces[f"impedance_{case}_{kind}"] = tr
        per[kind] = impedance_metrics(tr)
    metrics = {
        "impedance": {**per["hinf"], "disturbance_at": at},
        "pid": per["pid"],
        "agreement_pct": per["hinf"]["agreement_pct"],
        "weights": options.weights,
        "sign_sigma": (options.file_law() or impedance_law("hinf", options.weights, options.rate, sea)).spec.z_sign,
    }
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.2), sharex=True)
    if reference:
        a1.plot(t, 1e3 * x_ref, "k--", lw=1, label="x_ref")
    for i, kind in enumerate(("hinf", "pid")):
        tr = traces[f"impedance_{case}_{kind}"]
        label = tr.meta["controller"]
        x_l, x_d, x_lti = (1e3 * tr[c] for c in ("sea/x_l_m", "sea/x_d_m", "sea/x_l_lti_m"))
        bound = 10 * max(1.0, np.abs(x_d).max(), 1e3 * np.abs(x_ref).max())
        if np.abs(x_l).max() < bound:
            a1.plot(tr.t, x_l, f"C{i}", lw=1.4, label=f"{label}: x_l, MuJoCo")
            a1.plot(tr.t, x_d, f"C{i}--", lw=1, label=f"{label}: x_ref + sigma Z(s) F_l (desired)")
            if np.all(np.isfinite(x_lti)) and np.abs(x_lti).max() < bound:
                a1.plot(tr.t, x_lti, f"C{i}:", lw=2, label=f"{label}: x_l, LTI prediction")
            a2.plot(tr.t, x_l - x_d, f"C{i}", lw=1.2, label=f"{label}: RMS {per[kind]['rms_error_mm']:.3f} mm")
        else:
            a1.plot([], [], f"C{i}", label=f"{label}: ran away (max |x_l| = {np.abs(x_l).max():.0f} mm), not drawn")
    a1.set_ylabel("end-effector position [mm]")
    a1.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    a1.grid(True, alpha=0.3)
    a2.set_ylabel("x_l - desired [mm]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    a2.grid(True, alpha=0.3)
    fig.suptitle(f"Figure {fig_no}: {title} ({options.weights} weights, disturbance at the {at})")
    path = save_figure(fig, out / f"figure{fig_no}_impedance_{case}_{options.weights}.png")
    return ScenarioResult(traces, metrics, [path])
