"""``closed_loop_bode`` (paper Figure 9): closed-loop F_l/F_ref measured in MuJoCo.

The reference is a Schroeder-phased multisine (harmonics of ``w0`` from 2 rad/s to
:data:`W_MAX` or 3/4 of the Nyquist frequency, whichever is lower); after a settling time the response is fitted by least squares at
each frequency and drawn over the LTI prediction of the same sampled loop (eq. 5 plant,
zero-order hold, computation delay). -3 dB bandwidth from both.
"""

from __future__ import annotations

import control
import numpy as np

from ..design.laws import force_law
from ..design.prediction import sampled_force_loop
from ..errors import check
from ..rig.force_run import run_force
from ..rig.validate import phasors
from ..signals import harmonic_grid, multisine
from ..viz.plotting import plt, save_figure
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .force_options import ForceOptions, safety_metrics

__all__ = ["W_MAX", "ClosedLoopBodeOptions", "run", "SCENARIO"]


W_MAX = 5000.0
"""Highest excitation frequency, rad/s: 25 times the highest closed-loop bandwidth here, and within a decade of
the band where the bench physics is validated against eq. 5 (1-1000 rad/s); above it the comparison measures
the integrator (dt = 1e-4 s), not the controllers."""


W0 = 2.0
"""Fundamental of the multisine, rad/s: the run lasts the settling time plus one period 2 pi / W0."""


@options_class
class ClosedLoopBodeOptions(ForceOptions):
    """Options of ``closed_loop_bode``."""

    frequencies: int = opt(20, "number of excitation frequencies, in [15, 200]")
    amplitude: float = opt(0.5, "amplitude per frequency, N, in (0, 5]")
    settle: float = opt(1.0, "settling time before the fit, s, in [0.2, 60]")

    def validate(self):
        super().validate()
        check_finite(self, "amplitude", "settle")
        check(
            isinstance(self.frequencies, int)
            and not isinstance(self.frequencies, bool)
            and 15 <= self.frequencies <= 200,
            "--frequencies",
            self.frequencies,
            "an integer in [15, 200]",
        )
        check(0 < self.amplitude <= 5, "--amplitude", self.amplitude, "a force in (0, 5] N")
        check(0.2 <= self.settle <= 60, "--settle", self.settle, "a time in [0.2, 60] s")
        check_samples("--settle", self.settle, self.run_time_s(), self.rate)
        return self

    def run_time_s(self) -> float:
        """Simulated time of each run, s: the settling time and one period of the fundamental."""
        return self.settle + 2 * np.pi / W0


def bandwidth_from_samples(w: np.ndarray, mag_db: np.ndarray, drop_db: float = -3.0) -> float:
    """First frequency where the magnitude falls below ``drop_db`` (log-linear interpolation)."""
    below = np.flatnonzero(mag_db < drop_db)
    if below.size == 0:
        return float("nan")
    i = below[0]
    if i == 0:
        return float(w[0])
    x0, x1 = np.log(w[i - 1]), np.log(w[i])
    y0, y1 = mag_db[i - 1], mag_db[i]
    return float(np.exp(x0 + (drop_db - y0) * (x1 - x0) / (y1 - y0)))


def lti_bandwidth(loop: control.StateSpace, w_max: float) -> float:
    w = np.geomspace(0.1, w_max, 4000)
    mag = np.abs(control.frequency_response(loop[0, 0], w).complex.ravel())
    return bandwidth_from_samples(w, 20 * np.log10(mag))


def run(options: ClosedLoopBodeOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """Multisine runs of the H-infinity and PID loops; writes Figure 9 into ``out``."""
    options, out = prepare(options, ClosedLoopBodeOptions, out, "closed_loop_bode")
    options = options.resolved()  # the rate of a --controller file
    w0 = W0
    nyquist = np.pi * options.rate
    w = harmonic_grid(options.frequencies, w0, w0, min(0.75 * nyquist, W_MAX))
    duration = options.run_time_s()
    n = int(round(duration * options.rate))
    t = np.arange(n) / options.rate
    ref = multisine(t, w, options.amplitude)
    sea = options.sea_setup()[1]
    faults, safety = options.sensor_faults(), options.safety_limits(sea)
    traces, metrics, curves = {}, {}, {}
    w_dense = np.geomspace(1.0, 0.99 * nyquist, 600)
    for kind, weights in (("hinf", options.weights), ("pid", None)):
        law = (kind == "hinf" and options.file_law()) or force_law(kind, weights, options.rate, sea)
        tr = run_force(
            law,
            sea,
            ref,
            delay=options.delay,
            observers=observers,
            meta={"scenario": "closed_loop_bode"},
            faults=faults,
            safety=safety,
        )
        sl = tr.t >= options.settle
        H = phasors(tr.t[sl], tr["sea/F_l_N"][sl], w) / phasors(tr.t[sl], ref[sl], w)
        loop = sampled_force_loop(sea, law.ss, options.delay)
        H_lti = control.frequency_response(loop[0, 0], w).complex.ravel()
        H_dense = control.frequency_response(loop[0, 0], w_dense).complex.ravel()
        err_db = 20 * np.log10(np.abs(H / H_lti))
        metrics[kind] = {
            "lti_rad_s": lti_bandwidth(loop, 0.99 * nyquist),
            "sim_rad_s": bandwidth_from_samples(w, 20 * np.log10(np.abs(H))),
            "max_err_db": float(np.abs(err_db).max()),
            "max_err_deg": float(np.abs(np.degrees(np.angle(H / H_lti))).max()),
            "peak_gain_db": float(20 * np.log10(np.abs(H_dense).max())),
            "frequencies_rad_s": [float(x) for x in w],
            "sim_mag_db": [float(x) for x in 20 * np.log10(np.abs(H))],
            "sim_phase_deg": [float(x) for x in np.degrees(np.unwrap(np.angle(H)))],
        }
        traces[f"bode_{kind}"] = tr
        curves[kind] = (law.label, H, H_dense)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    for i, kind in enumerate(curves):
        label, H, H_dense = curves[kind]
        c = f"C{i}"
        ax1.semilogx(w_dense, 20 * np.log10(np.abs(H_dense)), c, lw=1.2, label=f"{label}, LTI prediction")
        ax1.semilogx(w, 20 * np.log10(np.abs(H)), c + "o", ms=5, mfc="none", label=f"{label}, MuJoCo")
        ax2.semilogx(w_dense, np.degrees(np.unwrap(np.angle(H_dense))), c, lw=1.2)
        ax2.semilogx(w, np.degrees(np.unwrap(np.angle(H))), c + "o", ms=5, mfc="none")
        ax1.axvline(metrics[kind]["sim_rad_s"], color=c, ls=":", lw=1)
    ax1.axhline(-3, color="k", ls="--", lw=0.8)
    ax1.set_ylabel("|F_l / F_ref| [dB]")
    ax1.set_ylim(-40, 15)
    ax1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax1.grid(True, which="both", alpha=0.3)
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [rad/s]")
    ax2.grid(True, which="both", alpha=0.3)
    fig.suptitle(
        f"Figure 9: closed-loop frequency response (-3 dB: H-inf {metrics['hinf']['sim_rad_s']:.0f}, "
        f"PID {metrics['pid']['sim_rad_s']:.0f} rad/s)"
    )
    fig_path = save_figure(fig, out / f"figure9_bode_{options.weights}.png")
    metrics["weights"] = options.weights
    metrics["faults"] = faults.to_dict() if faults is not None else None
    if safety is not None:
        metrics["safety_trip"] = safety_metrics(traces)
    return ScenarioResult(traces, metrics, [fig_path])


SCENARIO = Scenario(
    "closed_loop_bode",
    "Figure 9: closed-loop F_l/F_ref by multisine excitation in MuJoCo",
    ClosedLoopBodeOptions,
    run,
    headline=("weights", "*.sim_rad_s", "*.lti_rad_s", "*.peak_gain_db", "*.max_err_db"),
)
