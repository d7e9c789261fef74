"""``exo_transparency``: the person walks the legs; the exo follows in zero-force mode or unpowered.

The pelvis is held as in ``exo_gait`` (legs stepping above the floor). The person's joint
servos (:class:`seasim.exo.control.world.HumanDriver`: human joint torques kp (q_ref - q) - kv qd)
drive the CPG gait of :mod:`seasim.exo.control.gait`. Two runs with the same person and reference:

- ``zero_force``: every SEA's force loop tracks F_ref = 0 (the exo tries not to be felt);
- ``unpowered``: the drive does not power the motors; the person back-drives the ball screws (the
  70 kg reflected mass of each SEA) through the springs, and the motor terminals are in the state
  ``--terminal`` (:data:`seasim.drive.TERMINALS`): ``shorted`` keeps the full electrical damping
  b_el, ``open`` none, ``disabled`` brakes only once the back-EMF exceeds the supply.

The person's servo is stiff by default (``--human-servo``, 20000 N m/rad, 400 N m s/rad), so both
runs see the same human motion: ``human_motion_difference_rms_deg`` (per joint, zero-force against
unpowered) says how nearly. Metrics per run: RMS and peak cuff interaction force (per cuff and
over all six), the person's joint-angle RMS error against the reference; and the unpowered /
zero-force ratio of the all-cuff RMS force, which shows the benefit of force control for that
terminal condition (printed as ``terminal``). Beside each cuff's force, its interaction torque on the
person about the segment's proximal joint (``cuff_torque_rms_Nm``, ``cuff_torque_peak_Nm``;
:func:`seasim.exo.control.cuffs.cuff_torques`).

``--cuff-rot-stiffness`` (and ``--cuff-rot-damping``) weld each cuff to its segment through hinge
springs instead of pinning it; ``--knee-misalignment-mm`` moves the person's knee axis off the exo's
(:class:`seasim.exo.model.options.ExoOptions`).

``--weight-comp``: in zero-force mode the exo compensates its own weight: F_ref = tau_w(q_ref) / r(q),
tau_w the torque of the exo's weight distal of each joint (not the person's;
:func:`seasim.exo.control.feedforward.gravity_torque` with ``person=False``), evaluated offline along the
reference (the motion the person's servos walk).
"""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np

from ..drive import TERMINALS
from ..errors import check
from ..exo.checks.joint_limits import LimitRecorder
from ..exo.checks.warnings import mujoco_warnings
from ..exo.control.cuffs import cuff_forces, cuff_torques
from ..exo.control.drives import drive_of, drive_summary
from ..exo.control.feedforward import gravity_torque
from ..exo.control.gait import CPG, gait_reference
from ..exo.control.limits import safety_annotate
from ..exo.control.stack import make_controller
from ..exo.control.world import HumanDriver
from ..exo.model.options import CuffParams
from ..exo.model.poses import pose_qpos
from ..exo.model.shipped import EXO_SEA_NAMES, build_exo
from ..metrics import peak, rms
from ..runtime import SEAChannels, simulate
from ..viz.plotting import plt, save_figure
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .exo_gait_figures import by_cycle
from .exo_options import ExoOptions

__all__ = ["ExoTransparencyOptions", "run", "SCENARIO", "MODES_RUN"]

MODES_RUN = ("zero_force", "unpowered")


@options_class
class ExoTransparencyOptions(ExoOptions):
    """Options of ``exo_transparency``."""

    cycles: float = opt(5.0, "gait cycles, in (0, 100]")
    period: float = opt(1.6, "gait cycle period, s, in [0.4, 10]")
    clearance: float = opt(0.02, "lowest sole point above the floor, m, in [0, 0.3]")
    terminal: str = opt(
        "shorted",
        "motor terminals in the unpowered run: shorted (the back-EMF brakes: the full "
        "electrical damping), open (no current) or disabled (open until the back-EMF "
        "exceeds the supply, then the free-wheel diodes conduct); not shorted needs the "
        "drive",
        choices=TERMINALS,
    )
    human_servo: tuple[float, ...] = opt(
        (20000.0, 400.0),
        "the person's joint servo: stiffness N m/rad, damping "
        "N m s/rad, each > 0 (stiff: both runs see the same "
        "human motion; its torque is capped at 200 N m)",
    )
    weight_comp: bool = opt(
        False,
        "zero-force mode compensates the exo's own weight (F_ref = tau_w(q_ref) / r(q), "
        "the exo's weight torque distal of each joint, not the person's)",
    )
    cuff_rot_stiffness: float = opt(
        0.0,
        "rotational stiffness of each cuff about each axis, N m/rad, in [0, 1e4] (0: "
        "the cuff is a pin, the segment turns freely in it; > 0: welded through "
        "hinge springs; a seasim assumption, no measured value)",
    )
    cuff_rot_damping: float = opt(
        0.0, "rotational damping of each cuff, N m s/rad, in [0, 1e4] (0 without --cuff-rot-stiffness)"
    )
    knee_misalignment_mm: tuple[float, ...] = opt(
        (0.0, 0.0),
        "offset of the person's knee axis from the exo's, x (forward), z (up) in the thigh frame, mm, each within +-50",
    )

    def validate(self):
        super().validate()
        check(
            not self.model,
            "--model",
            self.model,
            "no --model for exo_transparency: it needs the person inside the shipped exo (the person's joint servos "
            "walk and the exo follows through the cuffs), and an imported robot has no person",
        )
        check_finite(self, "cycles", "period", "clearance")
        check(0 < self.cycles <= 100, "--cycles", self.cycles, "a number of gait cycles in (0, 100]")
        CPG(self.period).validate()
        check(0.0 <= self.clearance <= 0.3, "--clearance", self.clearance, "metres in [0, 0.3]")
        check(self.terminal in TERMINALS, "--terminal", self.terminal, "one of " + ", ".join(TERMINALS))
        check(
            self.drive or self.terminal == "shorted",
            "--terminal",
            self.terminal,
            "shorted with --no-drive (without the drive an unpowered motor keeps the plant's b_m)",
        )
        try:
            servo = [float(v) for v in self.human_servo]
        except (TypeError, ValueError):
            servo = []
        check(
            len(servo) == 2 and all(math.isfinite(v) and v > 0 for v in servo),
            "--human-servo",
            self.human_servo,
            "two numbers > 0: stiffness N m/rad, damping N m s/rad, e.g. 20000,400",
        )
        check(isinstance(self.weight_comp, bool), "--weight-comp", self.weight_comp, "True or False")
        check_finite(self, "cuff_rot_stiffness", "cuff_rot_damping")
        check(
            0.0 <= self.cuff_rot_stiffness <= 1e4,
            "--cuff-rot-stiffness",
            self.cuff_rot_stiffness,
            "N m/rad in [0, 1e4]",
        )
        check(
            0.0 <= self.cuff_rot_damping <= 1e4 and (self.cuff_rot_stiffness > 0 or self.cuff_rot_damping == 0),
            "--cuff-rot-damping",
            self.cuff_rot_damping,
            "N m s/rad in [0, 1e4], 0 without --cuff-rot-stiffness",
        )
        try:
            km = [float(v) for v in self.knee_misalignment_mm]
        except (TypeError, ValueError):
            km = []
        check(
            len(km) == 2 and all(math.isfinite(v) and abs(v) <= 50.0 for v in km),
            "--knee-misalignment-mm",
            self.knee_misalignment_mm,
            "two offsets x,z in mm, each within +-50, e.g. 10,0",
        )
        check_samples("--cycles", self.cycles, self.cycles * self.period, self.rate)
        return self


def run(options: ExoTransparencyOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The zero-force and unpowered runs with the same person; writes the figure into ``out``."""
    options, out = prepare(options, ExoTransparencyOptions, out, "exo_transparency")
    cpg = CPG(options.period).validate()
    duration = options.cycles * options.period
    rate = options.rate
    n = int(round(duration * rate))
    names = EXO_SEA_NAMES
    q_ref, _ = gait_reference(n, rate, cpg, names)
    servo = tuple(float(v) for v in options.human_servo)
    cuff = CuffParams(rot_stiffness=float(options.cuff_rot_stiffness), rot_damping=float(options.cuff_rot_damping))
    misalignment = tuple(1e-3 * float(v) for v in options.knee_misalignment_mm)
    model, exo = build_exo(
        q_ref[:: max(1, int(rate * options.period / 200))],
        options.clearance,
        options.sea_setup()[1],
        human_servo=servo,
        cuff=cuff,
        knee_misalignment=misalignment,
    )
    control = {
        "zero_force": options.control(),
        "unpowered": replace(options.control(), terminal=options.terminal if options.drive else None),
    }
    after = np.arange(n) / rate >= min(options.period, 0.5 * duration)
    tau_w = None
    if options.weight_comp:  # the exo's own weight along the reference
        stride = 10
        tau_w = np.repeat(gravity_torque(model, exo, q_ref[::stride], person=False), stride, axis=0)[:n]
    traces, metrics, cuffs_by_mode = {}, {}, {}
    for mode in MODES_RUN:
        data = mujoco.MjData(model)
        pose_qpos(model, exo, dict(zip(names, q_ref[0])), data)
        channels = SEAChannels.from_model(model, names, exo.prefixes)
        human = HumanDriver(model, data, names, q_ref)
        comp = mode == "zero_force" and tau_w is not None  # zero force + weight: joint impedance K = B = 0
        ctrl, law = make_controller(
            control[mode],
            model,
            data,
            exo,
            channels,
            q_ref,
            tau_ff=tau_w if comp else None,
            mode="impedance" if comp else mode,
            world=human,
            n_log=n,
        )
        limits = LimitRecorder(model)
        trace = simulate(
            model,
            ctrl,
            duration,
            rate,
            {},
            channels=channels,
            data=data,
            meta={"scenario": "exo_transparency", "mode": mode, "inner": law.label},
            log_states=options.log_states,
            observers=[*observers, limits] if mode == "zero_force" else [limits],
        )
        trace.columns.update(ctrl.columns(len(trace)))
        trip = safety_annotate(ctrl, trace)
        k = len(trace)
        cf = cuff_forces(trace.columns, exo)
        cuffs_by_mode[mode] = cf
        sel = after[:k]
        allc = np.concatenate([f[sel] for f in cf.values()])
        human_err = {
            nm: math.degrees(rms(trace[f"sensor/human_{nm}_pos"][sel] - q_ref[:k][sel, i]))
            for i, nm in enumerate(names)
        }
        ct = cuff_torques(trace.columns, exo)
        metrics[mode] = {
            "cuff_rms_N": {c: rms(f[sel]) for c, f in cf.items()},
            "cuff_peak_N": {c: peak(f[sel]) for c, f in cf.items()},
            "cuff_torque_rms_Nm": {c: rms(tq[sel]) for c, tq in ct.items()},
            "cuff_torque_peak_Nm": {c: peak(tq[sel]) for c, tq in ct.items()},
            "cuff_rms_all_N": rms(allc),
            "cuff_peak_all_N": float(allc.max()),
            "human_rms_error_deg": human_err,
            "peak_F_l_N": {nm: peak(trace[f"{nm}/F_l_N"]) for nm in names},
            "mujoco_warnings": mujoco_warnings(data),
            **limits.metrics(),
        }
        if options.safety:
            metrics[mode]["safety_trip"] = trip
        if drive_of(ctrl) is not None:
            metrics[mode]["drive"] = drive_summary(ctrl, trace, names)
        traces[f"exo_transparency_{mode}"] = trace
    metrics["inner_loop"] = law.label
    # the same human motion in both runs? the person's joint angles, zero-force against unpowered
    k = min(len(tr) for tr in traces.values())
    sel = after[:k]
    hq = {mode: traces[f"exo_transparency_{mode}"] for mode in MODES_RUN}
    diff = {
        nm: math.degrees(
            rms(
                hq["zero_force"][f"sensor/human_{nm}_pos"][:k][sel] - hq["unpowered"][f"sensor/human_{nm}_pos"][:k][sel]
            )
        )
        for nm in names
    }
    metrics.update(
        {
            "terminal": options.terminal if options.drive else "shorted (no drive: the plant's b_m)",
            "human_servo": list(servo),
            "human_motion_difference_rms_deg": diff,
            "weight_compensation": bool(options.weight_comp),
            "cuff_rot_stiffness_Nm_per_rad": float(options.cuff_rot_stiffness),
            "knee_misalignment_mm": [float(v) for v in options.knee_misalignment_mm],
            "human_motion_difference_max_rms_deg": max(diff.values()),
            "same_human_motion_within_1deg": bool(max(diff.values()) < 1.0),
        }
    )
    metrics["rms_ratio_unpowered_to_zero_force"] = (
        metrics["unpowered"]["cuff_rms_all_N"] / metrics["zero_force"]["cuff_rms_all_N"]
    )
    metrics.update({"period_s": options.period, "cycles": options.cycles, "duration_s": duration})
    fig, axes = plt.subplots(3, 2, figsize=(10, 7.5), sharex=True)
    for j, cuff in enumerate(cuffs_by_mode["zero_force"]):
        ax = axes[j % 3, j // 3]
        t = traces["exo_transparency_zero_force"].t
        for i, mode in enumerate(MODES_RUN):  # every gait cycle overlaid against % of the cycle
            ax.plot(
                *by_cycle(t, cuffs_by_mode[mode][cuff], options.period),
                f"C{i}",
                lw=1,
                alpha=0.8,
                label=mode.replace("_", "-") if mode != "unpowered" else "motors unpowered",
            )
        ax.set_title(
            f"{cuff}: RMS " + ", ".join(f"{metrics[mode]['cuff_rms_N'][cuff]:.1f} N ({mode})" for mode in MODES_RUN),
            fontsize=8,
        )
        ax.set_ylabel(f"{cuff} cuff [N]")
        ax.set_xlim(0, 100)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("gait cycle [%]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(MODES_RUN), fontsize=8, bbox_to_anchor=(0.5, -0.01))
    fig.suptitle(
        f"exo_transparency, figure 1: cuff interaction forces over the gait cycle, zero-force "
        f"({law.label}) vs motors unpowered ({options.cycles:g} cycles of {options.period:g} s)",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    return ScenarioResult(traces, metrics, [save_figure(fig, out / "exo_transparency.png")])


SCENARIO = Scenario(
    "exo_transparency",
    "the person walks; exo in zero-force mode vs motors unpowered (cuff forces)",
    ExoTransparencyOptions,
    run,
    headline=(
        "inner_loop",
        "terminal",
        "*.cuff_rms_all_N",
        "*.cuff_peak_all_N",
        "rms_ratio_unpowered_to_zero_force",
        "human_motion_difference_max_rms_deg",
        "same_human_motion_within_1deg",
        "zero_force.drive.max.*",
    ),
)
