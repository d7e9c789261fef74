"""``exo_disturbance``: standing, feet on the floor; the paper's disturbance at the knee SEAs.

The pelvis is held by the body-weight-support frame at the height where the soles, in the
standing posture (hip 0.1, knee 0.2, ankle 0.1 rad: feet flat), touch the floor with
``--preload-mm`` of penetration. The joint impedance holds that posture. The paper's
Gaussian-windowed sinusoid w(t) = A exp(-(t - t_f)^2 / (2 sigma^2)) sin(omega t) (A = 50 N,
omega = 2 rad/s, t_f = 5 s, sigma = 1 s) acts at both knee SEAs, in two runs:

- ``output``: a force along the SEA rod, between spring and joint (a push on the shank through
  the actuator's line): the joint torque r(q) w. The force loop does not see it at once, the
  joint impedance must hold it, so the desired impedance Z(s) = 1 / (B s + K) (eq. 13 at the
  joint) predicts the knee deviation dq = Z(s) r w.
- ``input``: at the plant input (the nut), where the paper's bench applies it. The force loop
  rejects it; an ideal force loop would leave the joint still (predicted dq = 0).

Each inner loop (``--inner``; with ``--compare`` the other one too) also runs undisturbed, with the
same options: the baseline. Metrics over t_f +- 3 sigma: the force error F_l - F_ref at the knee SEAs
(the paper's Figure 11 figure; ``force_error_peak_N``, ``force_error_rms_N`` per inner loop and
channel, and against the baseline's own error), the knee deviation as the difference from the
baseline run (``deviation_vs_baseline_deg``, per knee against the impedance prediction: ratio and
RMS difference), and the baseline's own drift from its pre-window posture (``baseline_drift_deg``,
the soles' creep), kept out of the deviation.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import mujoco
import numpy as np
from scipy import signal

from ..errors import check
from ..exo.checks.joint_limits import LimitRecorder
from ..exo.checks.warnings import mujoco_warnings
from ..exo.control.drives import drive_of, drive_summary
from ..exo.control.limits import safety_annotate
from ..exo.control.loops import INNER_KINDS
from ..exo.control.stack import make_controller, per_joint
from ..exo.control.world import HumanDriver, JointDisturbance
from ..exo.model.model_dir import load_model_dir
from ..exo.model.poses import pose_qpos
from ..exo.model.shipped import build_exo
from ..metrics import peak, rms
from ..runtime import SEAChannels, simulate
from ..signals import GaussianSine
from ..viz.plotting import plt, save_figure
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .exo_options import ExoImpedanceOptions

__all__ = ["ExoDisturbanceOptions", "run", "SCENARIO", "STANDING"]

STANDING = (0.1, 0.2, 0.1)
"""Standing posture hip, knee, ankle, rad (ankle = knee - hip keeps the foot flat)."""
CHANNELS = ("output", "input")


@options_class
class ExoDisturbanceOptions(ExoImpedanceOptions):
    """Options of ``exo_disturbance``."""

    amplitude: float = opt(50.0, "disturbance amplitude A, N, finite")
    omega: float = opt(2.0, "disturbance frequency, rad/s, >= 0")
    t_f: float = opt(5.0, "centre of the Gaussian window, s (t_f +- 3 sigma inside (0, --duration])")
    sigma: float = opt(1.0, "width of the Gaussian window, s, > 0")
    duration: float = opt(10.0, "simulated time, s, in (0, 60]")
    preload_mm: float = opt(1.0, "sole penetration when standing, mm, in [0, 10]")
    compare: bool = opt(
        True, "also run the other inner loop (hinf / pid) for the force-error comparison (with --outer joint_impedance)"
    )

    def validate(self):
        super().validate()
        check(isinstance(self.compare, bool), "--compare", self.compare, "True or False")
        check_finite(self, "duration", "preload_mm")  # the disturbance: GaussianSine.validate
        check(0 < self.duration <= 60, "--duration", self.duration, "seconds in (0, 60]")
        check(0 <= self.preload_mm <= 10, "--preload-mm", self.preload_mm, "millimetres in [0, 10]")
        lo, hi = GaussianSine(self.amplitude, self.omega, self.t_f, self.sigma).validate().window
        check(
            0 < lo and hi <= self.duration, "--t-f", self.t_f, "a window t_f +- 3 sigma inside the run (0, --duration]"
        )
        check_samples("--duration", self.duration, self.duration, self.rate)
        return self

    def duration_s(self) -> float:
        return self.duration


def run(options: ExoDisturbanceOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The standing runs (undisturbed baseline, disturbance at the SEA output, at its input), for ``--inner`` and,
    with ``--compare``, the other inner loop; writes the figure into ``out``."""
    options, out = prepare(options, ExoDisturbanceOptions, out, "exo_disturbance")
    dist = GaussianSine(options.amplitude, options.omega, options.t_f, options.sigma).validate()
    lo, hi = dist.window
    rate = options.rate
    n = int(round(options.duration * rate))
    t = np.arange(n) / rate
    w = dist(t)
    q0 = np.array(STANDING * 2)
    if options.model:  # an imported robot, held as imported (no floor preload)
        model, exo, _ = load_model_dir(options.model, roles_order=True)
        knees = [1, 4]  # the knee_l, knee_r roles
    else:
        model, exo = build_exo(q0[None], -1e-3 * options.preload_mm, options.sea_setup()[1])
        knees = [i for i, nm in enumerate(exo.names) if nm.startswith("knee")]
    names = exo.names
    K = per_joint(options.stiffness, "--stiffness")
    B = per_joint(options.damping, "--damping")
    control = options.control()
    # the force error F_l - F_ref needs the force loop's reference: not with the per-SEA impedance law
    force_loop = options.outer == "joint_impedance"
    kinds = [options.inner] + ([k for k in INNER_KINDS if k != options.inner] if options.compare and force_loop else [])
    setup = SimpleNamespace(model=model, exo=exo, names=names, knees=knees, q0=q0, w=w, n=n, dist=dist)
    traces, metrics, runs = {}, {}, {}
    fe_peak, fe_rms, fe_base, fd_peak, fd_rms, labels = {}, {}, {}, {}, {}, {}
    for kind in kinds:
        ctl = replace(control, inner=kind)
        main = kind == options.inner
        base, _, law = _stand(options, setup, ctl, None, observers=())
        labels[kind] = law.label
        win = (base.t >= lo) & (base.t <= hi)
        if force_loop:
            fe_base[kind] = max(peak(_force_error(base, names[i])[win]) for i in knees)
            fe_peak[kind], fe_rms[kind], fd_peak[kind], fd_rms[kind] = {}, {}, {}, {}
        if main:
            traces["exo_disturbance_baseline"] = base
            base_metrics = _baseline_metrics(base, setup, lo, hi)
        for ch in CHANNELS:
            trace, res, law = _stand(options, setup, ctl, ch, observers=observers if main and ch == "output" else ())
            if force_loop:
                fe_peak[kind][ch] = max(peak(_force_error(trace, names[i])[win]) for i in knees)
                fe_rms[kind][ch] = max(rms(_force_error(trace, names[i])[win]) for i in knees)
                # the disturbance's own share: the force error against the baseline's, sample by sample
                diff = [(_force_error(trace, names[i]) - _force_error(base, names[i]))[win] for i in knees]
                fd_peak[kind][ch] = max(peak(d) for d in diff)
                fd_rms[kind][ch] = max(rms(d) for d in diff)
            if not main:
                continue
            res.update(_deviation_metrics(trace, base, setup, ch, K, B, lo, hi))
            metrics[ch] = res
            traces[f"exo_disturbance_{ch}"] = trace
            runs[ch] = trace
    metrics["deviation_vs_baseline_deg"] = {
        ch: max(metrics[ch][names[i]]["peak_deviation_deg"] for i in knees) for ch in CHANNELS
    }
    metrics.update(base_metrics)
    if force_loop:
        metrics.update(
            {
                "force_error_peak_N": fe_peak,
                "force_error_rms_N": fe_rms,
                "baseline_force_error_peak_N": fe_base,
                "force_error_vs_baseline_peak_N": fd_peak,
                "force_error_vs_baseline_rms_N": fd_rms,
                "force_error_inner_loops": labels,
            }
        )
        if len(kinds) == 2:  # ranked by RMS over the window, raw and with the baseline's error subtracted
            metrics["hinf_better_than_pid"] = {ch: bool(fe_rms["hinf"][ch] < fe_rms["pid"][ch]) for ch in CHANNELS}
            metrics["hinf_better_than_pid_vs_baseline"] = {
                ch: bool(fd_rms["hinf"][ch] < fd_rms["pid"][ch]) for ch in CHANNELS
            }
    metrics.update(
        {
            "inner_loop": labels[options.inner],
            "window_s": [lo, hi],
            "pelvis_height_m": exo.options.base_height,
            "standing_posture_rad": list(STANDING),
            "stiffness": K[:3].tolist(),
            "damping": B[:3].tolist(),
        }
    )
    law = SimpleNamespace(label=labels[options.inner])
    fig, axes = plt.subplots(len(CHANNELS), 1, figsize=(8, 6), sharex=True)
    for ax, ch in zip(axes, CHANNELS):
        tr = runs[ch]
        for j, i in enumerate(knees):
            nm = names[i]
            ax.plot(tr.t, np.degrees(tr[f"{nm}/dq_rad"]), f"C{j}", lw=1.2, label=f"{nm} measured")
            ax.plot(
                tr.t, np.degrees(tr[f"{nm}/dq_predicted_rad"]), f"C{j}:", lw=2, label=f"{nm} Z(s) = 1/(Bs+K) prediction"
            )
        ax.axvspan(lo, hi, color="C3", alpha=0.07)
        ax.set_ylabel("knee deviation [deg]")
        ax.set_title(
            f"disturbance at the SEA {ch}" + (" (rod: joint torque r w)" if ch == "output" else " (nut)"), fontsize=9
        )
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # off the data
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(
        f"exo_disturbance, figure 1: knee deviation under a disturbance, A = {dist.amplitude:g} N, "
        f"omega = {dist.omega:g} rad/s, inner loop {law.label}",
        fontsize=10,
    )
    return ScenarioResult(traces, metrics, [save_figure(fig, out / "exo_disturbance.png")])


def _stand(options, setup, control, ch, observers=()):
    """One standing run: ``ch`` None (undisturbed baseline), ``"output"`` or ``"input"``; ``(trace, metrics, law)``."""
    model, exo, names, knees, n = setup.model, setup.exo, setup.names, setup.knees, setup.n
    data = mujoco.MjData(model)
    pose_qpos(model, exo, dict(zip(names, setup.q0)), data)
    channels = SEAChannels.from_model(model, names, exo.prefixes)
    world = (
        JointDisturbance(model, data, exo, [names[i] for i in knees], np.repeat(setup.w[:, None], 2, 1))
        if ch == "output"
        else None
    )
    wt = None
    if ch == "input":
        wt = np.zeros((n, len(names)))
        wt[:, knees] = setup.w[:, None]
    if exo.has_person:
        HumanDriver(model, data, names, relaxed=True)  # the person stands relaxed (servos off)
    ctrl, law = make_controller(control, model, data, exo, channels, setup.q0, world=world, n_log=n)
    limits = LimitRecorder(model)
    trace = simulate(
        model,
        ctrl,
        options.duration,
        options.rate,
        {},
        disturbance=wt,
        channels=channels,
        data=data,
        meta={
            "scenario": "exo_disturbance",
            "channel": ch or "baseline",
            "disturbance": setup.dist.__dict__ if ch else None,
            "inner": law.label,
        },
        log_states=options.log_states,
        observers=[*observers, limits],
    )
    trace.columns.update(ctrl.columns(len(trace)))
    trip = safety_annotate(ctrl, trace)
    res = {"mujoco_warnings": mujoco_warnings(data), "floor_contacts": int(data.ncon), **limits.metrics()}
    if options.safety:
        res["safety_trip"] = trip
    if drive_of(ctrl) is not None:
        res["drive"] = drive_summary(ctrl, trace, names)
    return trace, res, law


def _force_error(trace, name: str) -> np.ndarray:
    """F_l - F_ref of SEA ``name`` along a run, N (the paper's Figure 11 force error)."""
    return trace[f"{name}/F_l_N"] - trace[f"{name}/F_ref_N"]


def _baseline_metrics(base, setup, lo: float, hi: float) -> dict:
    """The undisturbed run's own drift: knee angle over the window against its pre-window mean (sole creep)."""
    tt = base.t
    pre = _pre(tt, lo)
    win = (tt >= lo) & (tt <= hi)
    drift = {}
    for i in setup.knees:
        q = base[f"{setup.names[i]}/q_rad"]
        drift[setup.names[i]] = math.degrees(peak(q[win] - q[pre].mean()))
    return {"baseline_drift_deg": max(drift.values()), "baseline_drift_per_knee_deg": drift}


def _pre(tt, lo):
    pre = (tt >= max(0.0, lo - 1.0)) & (tt < lo)
    return pre if pre.any() else tt < lo


def _deviation_metrics(trace, base, setup, ch, K, B, lo: float, hi: float) -> dict:
    """Per knee: the deviation from the baseline run (same seed, options) against Z(s) = 1 / (B s + K)."""
    tt = trace.t
    pre, win = _pre(tt, lo), (tt >= lo) & (tt <= hi)
    res = {}
    for i in setup.knees:
        nm = setup.names[i]
        q = trace[f"{nm}/q_rad"]
        dq = q - base[f"{nm}/q_rad"][: len(q)]
        r = _r_at(setup.exo, q, i)
        tau = r * setup.w[: len(tt)] if ch == "output" else np.zeros(len(tt))
        # desired joint impedance Z(s) = 1 / (B s + K) driven by the disturbance torque
        _, pred, _ = signal.lsim(signal.lti([1.0], [B[i], K[i]]), tau, tt)
        pred = np.asarray(pred, float)
        res[nm] = {
            "peak_deviation_deg": math.degrees(peak(dq[win])),
            "predicted_peak_deviation_deg": math.degrees(peak(pred[win])),
            "rms_deviation_deg": math.degrees(rms(dq[win])),
            "predicted_rms_deviation_deg": math.degrees(rms(pred[win])),
            "rms_difference_deg": math.degrees(rms(dq[win] - pred[win])),
            "peak_disturbance_torque_Nm": peak(tau),
            "offset_from_posture_deg": math.degrees(float(q[pre].mean() - setup.q0[i])),
        }
        if res[nm]["predicted_peak_deviation_deg"] > 0:
            res[nm]["ratio_measured_to_predicted"] = (
                res[nm]["peak_deviation_deg"] / res[nm]["predicted_peak_deviation_deg"]
            )
        trace.columns[f"{nm}/dq_rad"] = dq
        trace.columns[f"{nm}/dq_predicted_rad"] = pred
    return res


def _r_at(exo, q_joint: np.ndarray, i: int) -> np.ndarray:
    """r(q) of SEA ``i`` along a trajectory of its own joint angle."""
    Q = np.zeros((len(q_joint), len(exo.mounts)))
    Q[:, i] = q_joint
    return exo.arms.r(Q)[:, i]


SCENARIO = Scenario(
    "exo_disturbance",
    "standing exo; the paper's Gaussian-windowed disturbance at the knee SEAs",
    ExoDisturbanceOptions,
    run,
    headline=(
        "inner_loop",
        "deviation_vs_baseline_deg.*",
        "*.knee_?.ratio_measured_to_predicted",
        "force_error_vs_baseline_peak_N.*.*",
        "force_error_vs_baseline_rms_N.*.*",
        "hinf_better_than_pid_vs_baseline.*",
        "baseline_drift_deg",
    ),
)
