"""``pid_step``: a 10 N force step on the fixed-load bench under the paper's PID.

The MuJoCo trace is compared sample by sample with the closed loop that python-control
predicts for the same discrete PID, the same computation delay and the LTI plant of eq. 5
(:func:`seasim.design.prediction.sampled_force_loop`); the RMS difference is reported in % of the step.
"""

from __future__ import annotations

import numpy as np

from ..design.laws import force_law
from ..errors import check
from ..rig.force_run import agreement_pct, run_step
from ..rig.model import DEFAULT_TIMESTEP, INTEGRATORS
from ..viz.plotting import plt, save_figure
from .base import Scenario, ScenarioOptions, ScenarioResult, check_rate, check_samples, prepare
from .cli_options import check_finite, opt, options_class

__all__ = ["PidStepOptions", "run", "SCENARIO"]


@options_class
class PidStepOptions(ScenarioOptions):
    """Options of ``pid_step``."""

    step: float = opt(10.0, "force step F_ref, N, 0 < |step| <= 1000")
    duration: float = opt(1.0, "simulated time, s, in (0, 60]")
    rate: float = opt(2000.0, "control rate, Hz, in [10, 100000] (a whole number of physics steps)")
    delay: int = opt(1, "computation delay, samples", choices=(0, 1))
    integrator: str = opt("implicitfast", "MuJoCo integrator", choices=INTEGRATORS)

    def validate(self):
        super().validate()
        check_finite(self, "step", "duration")
        check(0 < abs(self.step) <= 1000, "--step", self.step, "a force in newtons, 0 < |step| <= 1000")
        check(0 < self.duration <= 60, "--duration", self.duration, "seconds in (0, 60]")
        check_rate(self)
        check(self.delay in (0, 1) and not isinstance(self.delay, bool), "--delay", self.delay, "0 or 1 samples")
        check(self.integrator in INTEGRATORS, "--integrator", self.integrator, "one of " + ", ".join(INTEGRATORS))
        check_samples("--duration", self.duration, self.duration, self.rate)
        return self

    def duration_s(self) -> float:
        return self.duration


def run(options: PidStepOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The PID step and its LTI prediction; writes ``pid_step.png`` into ``out``."""
    options, out = prepare(options, PidStepOptions, out, "pid_step")
    sea_label, sea = options.sea_setup()[:2]
    trace, step = run_step(
        force_law("pid", None, options.rate),
        sea,
        options.step,
        options.duration,
        delay=options.delay,
        integrator=options.integrator,
        observers=observers,
        meta={"scenario": "pid_step", "step_N": options.step, "sea": sea_label},
        log_states=options.log_states,
    )
    ref = np.full(len(trace), float(options.step))
    F_l = trace["sea/F_l_N"]
    pred = {"F_l_N": trace["sea/F_l_lti_N"]}
    metrics = {
        "agreement_rms_pct_of_step": agreement_pct(trace, options.step),
        **step,
        "rate_hz": options.rate,
        "timestep_s": DEFAULT_TIMESTEP,
    }
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    ax1.plot(trace.t, ref[: len(trace)], "k--", lw=1, label="F_ref")
    ax1.plot(trace.t, F_l, lw=2, label="F_l (MuJoCo)")
    ax1.plot(trace.t, pred["F_l_N"], ":", lw=2, label="F_l (LTI prediction, eq. 5)")
    ax1.set_ylabel("force F_l [N]")
    ax1.set_title(
        f"PID force step on the fixed-load bench (RMS MuJoCo - LTI: {metrics['agreement_rms_pct_of_step']:.3f} % of step)"
    )
    ax1.legend(loc="lower right")
    ax1.grid(True, alpha=0.3)
    ax2.plot(trace.t, trace["sea/F_m_N"], lw=1.5, label="F_m applied")
    ax2.set_ylabel("motor force F_m [N]")
    ax2.set_xlabel("time [s]")
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="upper right")
    fig_path = save_figure(fig, out / "pid_step.png")
    return ScenarioResult({"pid_step": trace}, metrics, [fig_path])


SCENARIO = Scenario(
    "pid_step",
    "10 N force step on the fixed-load bench under the paper's PID",
    PidStepOptions,
    run,
    headline=(
        "overshoot_pct",
        "rise_time_s",
        "settling_time_s",
        "final_value",
        "stable",
        "peak_motor_force_N",
        "agreement_rms_pct_of_step",
    ),
)
