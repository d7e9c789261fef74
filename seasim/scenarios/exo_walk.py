"""``exo_walk``: the exo with the person walks overground with body-weight support.

The pelvis is free in the sagittal plane (forward, vertical, pitch); the support frame (a
trolley that follows on an overhead rail) holds lateral translation, roll and yaw, which the exo
cannot balance (it has no frontal-plane joints), and carries a fraction ``--bws`` of the weight
of person + exo as a vertical force on the pelvis (``--bws-stiffness``/``--bws-damping`` 0: an
ideal force servo). The head, arms and trunk ride on the pelvis (Winter 2009). Overground, not on
a treadmill: the footholds, the ZMP and the measured centre of pressure all live in one world
frame, and slip is the soles' motion over a floor that does not move.

The reference (:mod:`seasim.exo.walking.plan`): step timing from the CPG, planned footholds, a
pelvis trajectory solved from the ZMP (cart-table, corrected with the full model's dynamics) and
the joints by inverse kinematics, with a model-based feed-forward torque. Control: joint
impedance with stance/swing gains over the SEA force loops (``--inner``); the person is relaxed.

Metrics (:mod:`seasim.exo.walking.metrics`): ``steps_completed``, ``fell``, ``bws_fraction``,
``peak_vertical_grf_ratio``, ``max_stance_slip_mm``, ``zmp_in_support_pct``, ``cop_zmp_rms_mm``,
per-joint ``saturation_pct``, ``energy_residual_pct``, ``mujoco_warnings`` and more.
"""

from __future__ import annotations

import numpy as np

from ..errors import check
from ..exo.checks.joint_limits import LimitRecorder
from ..exo.control.loops import INNER_KINDS
from ..exo.walking import BWSParams, ContactParams, GaitParams, WalkGains, WalkSetup, step_schedule, walk
from ..exo.walking.figures import walk_figures
from ..trace import Trace
from ..viz.force_arrows import log_force_arrows
from .base import Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .exo_options import ExoOptions

__all__ = ["ExoWalkOptions", "run", "SCENARIO", "walk_setup"]


@options_class
class ExoWalkOptions(ExoOptions):
    """Options of ``exo_walk``."""

    inner: str = opt(
        "pid",
        "inner SEA force loop: the paper's PID (default here) or the H-infinity design for each "
        "SEA's parameters; with the drive the H-infinity law's anti-windup is conditioned on "
        "+-F_max, not on the drive's current limit, and with --sea gait it winds up and the walker "
        "falls (docs/walking.md)",
        choices=INNER_KINDS,
    )
    bws: float = opt(0.3, "body-weight support, fraction of the weight of person + exo, in [0, 0.9]")
    bws_stiffness: float = opt(
        0.0, "harness stiffness about the planned pelvis height, N/m, in [0, 1e6] (0: force servo)"
    )
    bws_damping: float = opt(0.0, "harness damping, N s/m, in [0, 1e5]")
    steps: int = opt(12, "steps to walk, the closing one included, in [1, 200]")
    period: float = opt(1.6, "gait cycle period, s, in [0.8, 6]")
    step_length: float = opt(0.20, "step length, m, in [0, 0.45]")
    clearance: float = opt(0.04, "swing foot lift, m, in (0, 0.15]")
    pelvis_height: float = opt(0.905, "planned hip joint centre height, m, in [0.6, 1.0]")
    friction: float = opt(1.0, "sole-floor friction coefficient, in [0.05, 3]")
    noslip: int = opt(5, "MuJoCo no-slip solver iterations, in [0, 100]")
    foot_placement: bool = opt(True, "shift each swing foot against the stance foot's odometry error")
    swing_from_stance: bool = opt(
        True,
        "with foot placement: solve the swing leg from the hip's odometry (stance foot "
        "IMU and encoders), not from the planned pelvis, so the foot lands on time "
        "(off: the paper's SEA walks without BWS, docs/walking.md)",
    )
    stance_stiffness: tuple[float, ...] = opt(
        (1000.0, 1000.0, 2000.0), "stance leg K hip,knee,ankle, N m/rad, each >= 0"
    )
    stance_damping: tuple[float, ...] = opt((80.0, 60.0, 40.0), "stance leg B hip,knee,ankle, N m s/rad, each >= 0")
    swing_stiffness: tuple[float, ...] = opt((400.0, 400.0, 200.0), "swing leg K hip,knee,ankle, N m/rad, each >= 0")
    swing_damping: tuple[float, ...] = opt((60.0, 30.0, 6.0), "swing leg B hip,knee,ankle, N m s/rad, each >= 0")
    record_hz: float = opt(1000.0, "rate of the GRF/CoP record, Hz, in [10, the control rate]")

    def validate(self):
        super().validate()
        check(
            not self.model,
            "--model",
            self.model,
            "no --model for exo_walk: it needs the person and the shipped exo's legs (the plan's inverse kinematics)",
        )
        check(not self.safety, "--safety", self.safety, "off (exo_walk has no safety layer yet)")
        check(
            self.native != "on",
            "--native",
            self.native,
            "auto or off (the walking controller schedules its gains per sample in Python)",
        )
        check_finite(
            self,
            "bws",
            "bws_stiffness",
            "bws_damping",
            "period",
            "step_length",
            "clearance",
            "pelvis_height",
            "friction",
            "record_hz",
        )
        for name in ("steps", "noslip"):
            check(
                isinstance(getattr(self, name), int) and not isinstance(getattr(self, name), bool),
                "--" + name.replace("_", "-"),
                getattr(self, name),
                "an integer",
            )
        check(isinstance(self.foot_placement, bool), "--foot-placement", self.foot_placement, "True or False")
        check(isinstance(self.swing_from_stance, bool), "--swing-from-stance", self.swing_from_stance, "True or False")
        setup = walk_setup(self)
        check_samples("--steps", self.steps, self.duration_s(), self.rate)
        check(
            setup.bws.fraction <= 0.9, "--bws", self.bws, "a fraction in [0, 0.9] (the ground must carry some weight)"
        )
        return self

    def duration_s(self) -> float:
        """Planned duration of the walk, s (stand, the steps, stand)."""
        gait = GaitParams(
            period_s=self.period,
            step_length=self.step_length,
            steps=self.steps,
            clearance=self.clearance,
            pelvis_height=self.pelvis_height,
        )
        return float(step_schedule(gait)[-1].t1 + gait.stand_s)


def walk_setup(o: ExoWalkOptions) -> WalkSetup:
    """The :class:`~seasim.exo.walking.WalkSetup` of the scenario's options ``o``."""
    gains = WalkGains(o.stance_stiffness, o.stance_damping, o.swing_stiffness, o.swing_damping)
    return WalkSetup(
        sea=o.sea,
        drive=o.drive,
        gait=GaitParams(
            period_s=o.period,
            step_length=o.step_length,
            steps=o.steps,
            clearance=o.clearance,
            pelvis_height=o.pelvis_height,
        ),
        bws=BWSParams(o.bws, o.bws_stiffness, o.bws_damping),
        contact=ContactParams(friction=o.friction, noslip_iterations=o.noslip),
        gains=gains,
        rate_hz=o.rate,
        inner=o.inner,
        weights=o.weights,
        anti_windup=o.anti_windup,
        record_hz=o.record_hz,
        foot_placement=o.foot_placement,
        swing_from_stance=o.swing_from_stance,
    ).validate()


def run(options: ExoWalkOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """One walk; writes four figures into ``out`` and logs the GRF arrows into a rerun recording if one is asked."""
    options, out = prepare(options, ExoWalkOptions, out, "exo_walk")
    setup = walk_setup(options)
    limits = LimitRecorder()  # end stops (bound to the walking model at the run's first call)
    run_ = walk(setup, [*observers, limits], log_states=options.log_states)
    rec, plan = run_.ground, run_.plan
    cols = {k.replace("ground/t_s", "t_s"): v for k, v in rec.columns().items()}
    for name, values in (
        ("zmp_planned_x_m", plan.dyn.zmp_x),
        ("support_heel_x_m", plan.support[:, 0]),
        ("support_toe_x_m", plan.support[:, 1]),
        ("pelvis_planned_x_m", plan.pelvis[:, 0]),
    ):
        cols[f"ground/{name}"] = np.interp(cols["t_s"], plan.t, values)
    ground = Trace(cols, {"scenario": "exo_walk", "rate_hz": setup.record_hz})
    n = rec.n
    arrows = {}
    for leg, s in enumerate("lr"):
        y = float(run_.exo.kin.joints[f"hip_{s}"].pos[1])
        origins = np.column_stack(
            [
                np.where(np.isfinite(rec.cop[:n, leg]), rec.cop[:n, leg], rec.sole[:n, leg, 0]),
                np.full(n, y),
                np.zeros(n),
            ]
        )
        arrows[f"world/grf/{s}"] = (origins, np.column_stack([rec.fx[:n, leg], np.zeros(n), rec.fz[:n, leg]]))
    log_force_arrows(observers, rec.t[:n], arrows)
    metrics = {**run_.metrics, **limits.metrics()}
    figures = walk_figures(run_, out)
    return ScenarioResult({"exo_walk": run_.trace, "exo_walk_ground": ground}, metrics, figures)


SCENARIO = Scenario(
    "exo_walk",
    "exo with the person walks overground with body-weight support (ZMP-planned)",
    ExoWalkOptions,
    run,
    headline=(
        "sea",
        "inner_loop",
        "steps_completed",
        "steps_planned",
        "fell",
        "fall_reason",
        "bws_fraction",
        "max_stance_slip_mm",
        "zmp_in_support_pct",
        "cop_zmp_rms_mm",
        "peak_vertical_grf_ratio",
        "saturation_pct.*",
        "drive.peak_current_A",
        "drive.rms_current_A",
        "drive.winding_temp_rise_K",
        "energy_residual_pct",
        "real_time_factor",
    ),
)
