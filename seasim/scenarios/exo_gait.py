"""``exo_gait``: the exo with the person inside tracks a CPG walking reference for N gait cycles.

The pelvis is held by the body-weight-support frame (the exo's root link is fixed to the world)
at a height where the lowest sole point over the reference clears the floor by ``--clearance``:
the legs step in the air above the floor, as in a gait trainer's air-stepping; there is no
ground reaction. The person is relaxed (the human joint servos are off): the exo carries and
moves the legs through the cuffs.

Control per joint (:class:`seasim.exo.control.cascade.ExoController`): joint impedance (``--stiffness``,
``--damping``) about the CPG reference (:mod:`seasim.exo.control.gait`, synthetic, not data), plus an
optional model-based gravity feed-forward (``--gravity-ff``), mapped to a force reference by
r(q); each SEA runs the inner force loop ``--inner`` (the paper's PID or the H-infinity design).

Metrics: joint-angle RMS error per joint (after the first gait cycle), peak SEA and motor
forces, spring deflection against its travel, time in motor saturation, peak cuff interaction
forces, the SEAs' energy balance (:mod:`seasim.exo.checks.energy`), MuJoCo warnings, and the real-time
factor (simulated s per wall s) with the controllers and without them on the same trajectory: the
applied commands of the first ``--rtf-s`` s (default: the whole run) replayed through the same
:func:`~seasim.runtime.simulate` (:func:`seasim.runtime.replay.replay`: the same divergence checks,
recording and trace, only the controller replaced by a feed-through of its recorded commands;
``replay_max_force_deviation_N`` says how far the replayed motion is from the recorded one, 0 when
it is the same). ``controller_cost_ratio`` is the factor without over the factor with, over the same
span (wall clock); ``controller_cost_ratio_cpu`` the same from this thread's CPU time, which leaves
out the time other processes held the core. With observers (video, rerun, viewer) the run with
controllers also renders or logs: no ratio then (``controller_cost_note`` says why).
"""

from __future__ import annotations

import math
import time

import mujoco
import numpy as np

from ..controllers.drive import drive_metrics
from ..errors import check
from ..exo.checks.energy import energy_balance
from ..exo.checks.joint_limits import LimitRecorder
from ..exo.checks.warnings import mujoco_warnings
from ..exo.control.cuffs import cuff_forces
from ..exo.control.drives import drive_of
from ..exo.control.feedforward import gravity_torque
from ..exo.control.gait import CPG, gait_reference
from ..exo.control.limits import safety_annotate
from ..exo.control.stack import make_controller
from ..exo.control.world import HumanDriver
from ..exo.model.model_dir import load_model_dir
from ..exo.model.myoleg import PERSON_KINDS, import_myo_sim, knee_misalignment, measure_bones
from ..exo.model.poses import pose_qpos
from ..exo.model.shipped import EXO_SEA_NAMES, build_exo
from ..metrics import peak, rms
from ..runtime import SEAChannels, simulate
from ..runtime.replay import replay
from ..viz.force_arrows import log_force_arrows, log_force_magnitudes, rerun_sinks
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .exo_arrows import ARROW_SCALE_M_PER_N, GRF_SCALE_M_PER_N, CuffRecorder, GroundArrowRecorder
from .exo_gait_figures import by_cycle, gait_figures
from .exo_options import ExoImpedanceOptions

__all__ = ["ExoGaitOptions", "run", "gait_metrics", "gait_figures", "by_cycle", "SCENARIO"]


@options_class
class ExoGaitOptions(ExoImpedanceOptions):
    """Options of ``exo_gait``."""

    cycles: float = opt(10.0, "gait cycles to walk, in (0, 100]")
    period: float = opt(1.6, "gait cycle period, s, in [0.4, 10]")
    clearance: float = opt(0.02, "lowest sole point above the floor over the reference, m, in [0, 0.3]")
    gravity_ff: bool = opt(True, "model-based gravity feed-forward (off: --no-gravity-ff)")
    person: str = opt(
        "rigid",
        "the person inside: rigid (Winter segments) or myoleg (MyoLeg of the myo-sim package, the exo "
        "fitted to its bones, muscles unactivated; docs/person.md)",
        choices=PERSON_KINDS,
    )
    rtf_s: float = opt(
        1000.0,
        "simulated seconds of the applied commands replayed without controllers (the same "
        "trajectory), for the real-time factor without them, in [0, 1000], capped at the run's "
        "duration (default: the whole run; 0: no replay)",
    )

    def validate(self):
        super().validate()
        check_finite(self, "cycles", "period", "clearance", "rtf_s")
        check(0 < self.cycles <= 100, "--cycles", self.cycles, "a number of gait cycles in (0, 100]")
        CPG(self.period).validate()
        check(0.0 <= self.clearance <= 0.3, "--clearance", self.clearance, "metres in [0, 0.3]")
        check(isinstance(self.gravity_ff, bool), "--gravity-ff", self.gravity_ff, "True or False")
        check(0 <= self.rtf_s <= 1000, "--rtf-s", self.rtf_s, "seconds in [0, 1000]")
        check_samples("--cycles", self.cycles, self.cycles * self.period, self.rate)
        check(self.person in PERSON_KINDS, "--person", self.person, "one of " + ", ".join(PERSON_KINDS))
        check(self.person == "rigid" or self.model is None, "--person", self.person, "rigid with --model")
        if self.person == "myoleg":
            import_myo_sim()
        return self


def run(options: ExoGaitOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The gait run (and the controller-free run for the real-time factor); writes figures 1-4
    (:mod:`seasim.scenarios.exo_gait_figures`) into ``out``."""
    options, out = prepare(options, ExoGaitOptions, out, "exo_gait")
    cpg = CPG(options.period).validate()
    duration = options.cycles * options.period
    rate = options.rate
    n = int(round(duration * rate))
    roles = EXO_SEA_NAMES
    q_ref, qd_ref = gait_reference(n, rate, cpg, roles)
    bones = None
    if options.model:
        model, exo, _ = load_model_dir(options.model, roles_order=True)  # SEA joints in role order
        names = exo.names
    elif options.person == "myoleg":
        from ..exo.model.myoleg_build import build_myoleg_exo

        bones = measure_bones()
        model, exo = build_myoleg_exo(
            q_ref[:: max(1, int(rate * options.period / 200))], options.clearance, options.sea_setup()[1]
        )
        names = roles
    else:
        model, exo = build_exo(
            q_ref[:: max(1, int(rate * options.period / 200))], options.clearance, options.sea_setup()[1]
        )
        names = roles
    check(exo.names == names, "exo SEAs", exo.names, ", ".join(names))
    data = mujoco.MjData(model)
    pose_qpos(model, exo, dict(zip(names, q_ref[0])), data)
    if bones is not None:
        from ..exo.model.myoleg_build import myoleg_pose

        myoleg_pose(model, exo, dict(zip(names, q_ref[0])), data)
    channels = SEAChannels.from_model(model, exo.names, exo.prefixes)
    tau_ff = None
    if options.gravity_ff:
        stride = 10
        tau_ff = np.repeat(gravity_torque(model, exo, q_ref[::stride]), stride, axis=0)[:n]
    human = HumanDriver(model, data, names, relaxed=True) if exo.has_person else None
    ctrl, law = make_controller(
        options.control(), model, data, exo, channels, q_ref, qd_ref, tau_ff, world=human, n_log=n
    )
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    cuffs = CuffRecorder(model, exo) if exo.has_person and rerun_sinks(observers) else None
    ground = GroundArrowRecorder(model) if rerun_sinks(observers) else None
    shown = bool(observers)  # video, rerun, viewer: the caller's observers
    # end stops, sampled at 1 kHz (the replay below samples them too: the same loop work in both runs)
    observers = [*observers, *(r for r in (cuffs, ground) if r is not None), LimitRecorder(model)]
    limits = observers[-1]
    wall, cpu = time.perf_counter(), time.thread_time()
    trace = simulate(
        model,
        ctrl,
        duration,
        rate,
        {},
        channels=channels,
        data=data,
        meta={
            "scenario": "exo_gait",
            "period_s": options.period,
            "cycles": options.cycles,
            "inner": law.label,
            "reference": "CPG (synthetic, seasim.exo.control.gait)",
        },
        log_states=options.log_states,
        observers=observers,
    )
    wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
    if cuffs is not None:
        log_force_arrows(observers, cuffs.t, cuffs.arrows(), scale=ARROW_SCALE_M_PER_N, color=(40, 140, 230))
        log_force_magnitudes(observers, cuffs.t, cuffs.arrows(), "Cuff forces [N]")
    if ground is not None:  # the feet step in the air (--clearance): zero arrows unless a sole touches
        log_force_arrows(observers, ground.t, ground.arrows(), scale=GRF_SCALE_M_PER_N, color=(230, 80, 40))
        log_force_magnitudes(observers, ground.t, ground.arrows(), "Ground reaction forces [N]")
    warnings = mujoco_warnings(data)
    trace.columns.update(ctrl.columns(len(trace)))
    trip = safety_annotate(ctrl, trace)
    # the same trajectory and the same loop work without any controller: the applied commands replayed
    # through simulate (C callback when a compiler is found, whatever --native says: the cost of a
    # Python callback is the Python controller's)
    replayed = (
        replay(model, state0, trace, channels, options.rtf_s, native="auto", observers=(LimitRecorder(model),))
        if options.rtf_s > 0
        else None
    )
    rtf_on, rtf_on_cpu = duration / wall, duration / cpu if cpu > 0 else None
    cost = cost_cpu = None
    note = "no replay (--rtf-s 0)" if replayed is None else "the replay covers the whole run"
    if replayed is not None:
        if replayed["seconds"] < duration - 0.5 / rate:
            note = (
                f"the replay covers the first {replayed['seconds']:g} s of the {duration:g} s run "
                f"(--rtf-s): the factors are over different spans"
            )
        if shown:
            note = "observers (video, rerun, viewer) ran in the run with controllers: no cost ratio"
        else:
            cost = replayed["real_time_factor"] / rtf_on
            if rtf_on_cpu and replayed["real_time_factor_cpu"]:
                cost_cpu = replayed["real_time_factor_cpu"] / rtf_on_cpu
    metrics = gait_metrics(trace, exo, names, options.period, law.label)
    metrics["sea"] = options.sea_setup()[0]
    metrics.update(limits.metrics())
    if drive_of(ctrl) is not None:
        add_drive_metrics(metrics, trace, names, drive_of(ctrl).drives)
    metrics.update(
        {
            "real_time_factor_with_controllers": rtf_on,
            "real_time_factor_without_controllers": None if replayed is None else replayed["real_time_factor"],
            "controller_cost_ratio": cost,
            "real_time_factor_with_controllers_cpu": rtf_on_cpu,
            "real_time_factor_without_controllers_cpu": None if replayed is None else replayed["real_time_factor_cpu"],
            "controller_cost_ratio_cpu": cost_cpu,
            "controller_cost_note": note,
            "replay_s": None if replayed is None else replayed["seconds"],
            "replay_native": None if replayed is None else replayed["native"],
            "replay_max_force_deviation_N": None if replayed is None else replayed["max_force_deviation_N"],
            "mujoco_warnings": warnings,
            "duration_s": duration,
            "period_s": options.period,
            "cycles": options.cycles,
            "pelvis_height_m": exo.options.base_height,
            "gravity_feedforward": bool(options.gravity_ff),
            "floor_contacts_at_end": int(data.ncon),
        }
    )
    if options.safety:
        metrics["safety_trip"] = trip
    metrics["person"] = options.person
    if bones is not None:
        metrics["knee_misalignment_mm"] = misalignment_metrics(bones, trace, q_ref, names, n, options)
    figures = gait_figures(trace, exo, names, metrics, out)
    return ScenarioResult({"exo_gait": trace}, metrics, figures)


def gait_metrics(trace, exo, names, period: float, label: str) -> dict:
    """The exo_gait metrics of ``trace`` (see the module docstring)."""
    t = trace.t
    after = t >= min(period, 0.5 * t[-1])  # skip the first cycle (start-up ramp)
    p = exo.mounts[0].params
    joints, cuffs = {}, {}
    for i, name in enumerate(names):
        e = trace[f"{name}/q_rad"] - trace[f"{name}/q_ref_rad"]
        F_cmd, F_l = trace[f"{name}/F_m_cmd_N"], trace[f"{name}/F_l_N"]
        fmax = exo.mounts[i].params.f_max
        travel = exo.mounts[i].params.spring_travel
        sat = np.abs(F_cmd) >= fmax
        if f"{name}/drive_limited" in trace.columns:  # the drive narrowed the command
            sat = sat | (np.nan_to_num(trace[f"{name}/drive_limited"]) > 0)
        joints[name] = {
            "rms_error_deg": math.degrees(rms(e[after])),
            "peak_error_deg": math.degrees(peak(e[after])),
            "rms_error_deg_whole_run": math.degrees(rms(e)),
            "peak_F_l_N": peak(F_l),
            "peak_F_m_N": peak(trace[f"{name}/F_m_N"]),
            "peak_spring_deflection_mm": 1e3 * peak(F_l) / exo.mounts[i].params.k_s,
            "spring_travel_mm": 1e3 * travel,
            "spring_deflection_pct_of_travel": 100 * peak(F_l) / exo.mounts[i].params.k_s / travel,
            "saturation_time_s": float(sat.sum() / trace.meta["rate_hz"]),
            "saturation_pct": 100.0 * float(sat.mean()),
            "peak_nut_speed_m_per_s": peak(trace[f"{name}/v_m_m_per_s"]),
            "peak_joint_speed_rad_per_s": peak(trace[f"{name}/qd_rad_per_s"]),
        }
    for cuff, f in cuff_forces(trace.columns, exo).items():
        cuffs[cuff] = {"peak_N": float(f.max()), "rms_N": rms(f)}
    energy = energy_balance(trace, names, p)
    return {
        "inner_loop": label,
        "joints": joints,
        "cuffs": cuffs,
        "energy": energy,
        "rms_error_deg": {n: joints[n]["rms_error_deg"] for n in names},
        "peak_F_l_N_max": max(j["peak_F_l_N"] for j in joints.values()),
        "peak_cuff_force_N_max": max((c["peak_N"] for c in cuffs.values()), default=None),
        "motor_work_J": energy["total"]["motor_work_J"],
        "motor_dissipation_J": energy["total"]["motor_dissipation_J"],
        "work_on_joints_J": energy["total"]["work_on_joint_J"],
        "energy_residual_pct": energy["total"]["residual_pct_of_motor_positive_work"],
        "v_max_m_per_s": p.v_max,
    }


def misalignment_metrics(bones, trace, q_ref, names, n: int, options) -> dict:
    """``knee_misalignment_mm``: MyoLeg's moving knee centre from the exo's knee hinge axis, mm, per
    side, over the last reference gait cycle's knee angles and over the person's simulated knee angles."""
    out: dict = {}
    one = max(1, min(n, int(round(options.period * options.rate))))
    for side in "lr":
        k = names.index(f"knee_{side}")
        q = q_ref[-one:, k]
        d = 1e3 * knee_misalignment(bones, q, side)
        entry = {
            "max": float(d.max()),
            "rms": float(np.sqrt(np.mean(d**2))),
            "knee_range_deg": [math.degrees(float(q.min())), math.degrees(float(q.max()))],
        }
        col = f"sensor/human_knee_{side}_pos"
        if col in trace.columns:
            ds = 1e3 * knee_misalignment(bones, trace[col], side)
            entry.update({"max_simulated": float(ds.max()), "rms_simulated": float(np.sqrt(np.mean(ds**2)))})
        out[side] = entry
    out["max"] = max(out[s]["max"] for s in "lr")
    out["rms"] = max(out[s]["rms"] for s in "lr")
    return out


def add_drive_metrics(metrics: dict, trace, names, drives) -> dict:
    """The drive's figures into ``metrics``: per joint (``peak_current_A``, ``rms_current_A``,
    ``winding_temp_rise_K``, ``copper_loss_J``, ...) and their maxima / totals at the top level."""
    dm = drive_metrics(trace, names, drives)
    for name in names:
        if name in metrics.get("joints", {}):
            metrics["joints"][name].update(dm[name])
    metrics["drive"] = {
        "motor": drives[0].motor,
        "controller": drives[0].controller,
        "mode": drives[0].mode,
        "terminal": drives[0].terminal,
        **dm["max"],
        **dm["total"],
    }
    metrics.update(
        {
            "peak_current_A": dm["max"]["peak_current_A"],
            "rms_current_A": dm["max"]["rms_current_A"],
            "winding_temp_rise_K": dm["max"]["winding_temp_rise_K"],
            "copper_loss_J": dm["total"]["copper_loss_J"],
        }
    )
    return metrics


SCENARIO = Scenario(
    "exo_gait",
    "exo with the person tracks a CPG walking reference, pelvis held above the floor",
    ExoGaitOptions,
    run,
    headline=(
        "sea",
        "inner_loop",
        "rms_error_deg.*",
        "joints.*.saturation_pct",
        "peak_F_l_N_max",
        "peak_cuff_force_N_max",
        "peak_current_A",
        "rms_current_A",
        "winding_temp_rise_K",
        "copper_loss_J",
        "energy_residual_pct",
        "real_time_factor_with_controllers",
        "real_time_factor_without_controllers",
        "controller_cost_ratio",
        "controller_cost_ratio_cpu",
    ),
)
