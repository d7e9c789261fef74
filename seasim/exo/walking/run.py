"""One walk of the exo with the person, from options to the trace, the ground record and the metrics.

:func:`walk` builds the exo (with the given SEA on every mount), frees its pelvis
(:func:`~.model.walking_model`), plans the walk (:func:`~.plan.plan_walk`), runs it with the
:class:`~.control.WalkController` (the person relaxed, the inner force loops of
:func:`seasim.exo.control.loops.force_loops`) and the :class:`~.contact.GroundRecorder`, and computes the
metrics (:func:`~.metrics.walk_metrics`), with the motor drive of :mod:`seasim.controllers.drive`
between controller and nut when asked. The scenario ``exo_walk`` is a thin layer over it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mujoco

from ...controllers.drive import DriveController, drive_metrics
from ...drive.presets import resolve_sea
from ...errors import SeasimError, check
from ...params import SEAParams
from ...runtime import SEAChannels, simulate
from ..control.drives import mount_drives
from ..control.loops import INNER_KINDS, WEIGHTS, force_loops
from ..control.world import HumanDriver
from ..model.options import ExoModel
from ..model.shipped import shipped_exo
from .contact import FALL_HEIGHT, GroundRecorder
from .control import WalkController, WalkGains
from .ik import leg_geometry
from .metrics import walk_metrics
from .model import BWSParams, ContactParams, walking_model
from .plan import ANKLE_MARGIN, plan_walk
from .steps import GaitParams

__all__ = ["WalkSetup", "WalkRun", "walk", "walking_exo"]


@dataclass(frozen=True)
class WalkSetup:
    """Everything one walk depends on."""

    sea: str = "paper"
    """The SEA on every mount: a preset (``paper``, ``gait``) or an SEA TOML file (``seasim.drive.presets.resolve_sea``)."""
    drive: bool = True
    """The motor drive between controller and nut (:class:`seasim.controllers.drive.DriveController`)."""
    gait: GaitParams = field(default_factory=GaitParams)
    """The walking reference."""
    bws: BWSParams = field(default_factory=BWSParams)
    """Body-weight support."""
    contact: ContactParams = field(default_factory=ContactParams)
    """Sole-floor contact."""
    gains: WalkGains = field(default_factory=WalkGains)
    """Stance and swing joint impedance."""
    rate_hz: float = 10000.0
    """Control rate, Hz."""
    inner: str = "hinf"
    """Inner SEA force loop: ``hinf`` or ``pid``."""
    weights: str = "tuned"
    """H-infinity weight set."""
    anti_windup: bool = True
    """Hanus anti-windup on the H-infinity force law."""
    record_hz: float = 1000.0
    """Rate of the ground record (GRF, CoP, feet), Hz."""
    fall_height: float = FALL_HEIGHT
    """Pelvis height below which the walker has fallen, m."""
    foot_placement: bool = True
    """Shift each swing foot's target by the stance foot's odometry error (:class:`~.control.WalkController`)."""
    swing_from_stance: bool = True
    """With foot placement: solve the swing leg's reference from the hip's odometry (stance foot IMU and encoders)
    instead of the planned pelvis (:class:`~.control.WalkController`)."""

    def validate(self) -> "WalkSetup":
        resolve_sea(self.sea)
        check(isinstance(self.drive, bool), "--drive", self.drive, "True or False")
        check(
            isinstance(self.swing_from_stance, bool),
            "WalkSetup.swing_from_stance",
            self.swing_from_stance,
            "True or False",
        )
        self.gait.validate()
        self.bws.validate()
        self.contact.validate()
        check(self.inner in INNER_KINDS, "--inner", self.inner, "one of " + ", ".join(INNER_KINDS))
        check(self.weights in WEIGHTS, "--weights", self.weights, "one of " + ", ".join(WEIGHTS))
        check(
            isinstance(self.rate_hz, (int, float)) and 500 <= self.rate_hz <= 1e5,
            "--rate",
            self.rate_hz,
            "a control rate in [500, 100000] Hz",
        )
        check(
            isinstance(self.record_hz, (int, float)) and 10 <= self.record_hz <= self.rate_hz,
            "--record-hz",
            self.record_hz,
            "a rate in [10 Hz, the control rate]",
        )
        check(
            0.3 <= self.fall_height < self.gait.pelvis_height,
            "fall_height",
            self.fall_height,
            "metres in [0.3, the planned pelvis height)",
        )
        return self


@dataclass
class WalkRun:
    """What one walk produced."""

    trace: object
    """The control-rate :class:`~seasim.trace.Trace` (SEA signals, joint angles, references)."""
    ground: GroundRecorder
    """GRF, CoP, feet, pelvis, BWS at ``record_hz``."""
    plan: object
    """The :class:`~.plan.WalkPlan`."""
    metrics: dict
    """:func:`~.metrics.walk_metrics` plus run information."""
    model: mujoco.MjModel
    exo: object
    walk: object
    """The :class:`~.model.WalkModel`."""


def walking_exo(sea: SEAParams | None, pelvis_height: float) -> ExoModel:
    """The shipped exo with the default adult, ``sea`` on every mount (None: the paper's), hips at ``pelvis_height``."""
    return shipped_exo(person=True, sea=sea, base_height=float(pelvis_height))


def walk(setup: WalkSetup, observers=(), log_states: bool = False) -> WalkRun:
    """Plan and run one walk (module docstring). The controller runs on the Python path (it schedules its
    gains and re-solves the foot placement per sample), with the drive when ``setup.drive``."""
    setup = setup.validate()
    label, sea, _ = resolve_sea(setup.sea)
    exo = walking_exo(sea, setup.gait.pelvis_height)
    model, wm, _ = walking_model(exo, setup.bws, setup.contact)
    plan = plan_walk(model, exo, wm, setup.gait, setup.rate_hz)
    data = mujoco.MjData(model)
    data.qpos[:] = plan.qpos[0]
    mujoco.mj_forward(model, data)
    channels = SEAChannels.from_model(model, exo.names, exo.prefixes)
    try:
        inner, labels = force_loops(exo, setup.inner, setup.weights, setup.rate_hz, setup.anti_windup)
    except ImportError as exc:
        raise SeasimError("--inner", setup.inner, f"pid (the H-infinity design is not available: {exc})") from None
    n = len(plan.q_ref)
    rec = GroundRecorder(model, data, wm, plan.duration, setup.record_hz, setup.fall_height)
    HumanDriver(model, data, exo.names, relaxed=True)
    geom = leg_geometry(model, exo)
    ankle_max = float(model.jnt_range[model.joint("ankle_l").id][1]) - ANKLE_MARGIN
    ctrl = WalkController(
        model,
        data,
        exo,
        inner,
        plan,
        setup.gains,
        channels.f_max,
        None,
        (),
        n,
        foot_placement=setup.foot_placement,
        geometry=geom,
        base_height=setup.gait.pelvis_height,
        ankle_max=ankle_max,
        foot_imu_adr=wm.foot_imu_adr,
        swing_from_stance=setup.swing_from_stance,
    )
    walker = ctrl
    if setup.drive:
        ctrl = DriveController(
            ctrl,
            mount_drives(setup.sea, exo),
            [m.params for m in exo.mounts],
            1.0 / setup.rate_hz,
            channels.names,
            n_log=n,
        )
    wall = time.perf_counter()
    trace = simulate(
        model,
        ctrl,
        plan.duration,
        setup.rate_hz,
        {},
        channels=channels,
        data=data,
        meta={
            "scenario": "exo_walk",
            "inner": " / ".join(dict.fromkeys(labels)),
            "reference": "ZMP-planned walk timed by the CPG (seasim.exo.walking)",
        },
        log_states=log_states,
        observers=(rec, *observers),
        native="off",
    )
    wall = time.perf_counter() - wall
    trace.columns.update(ctrl.columns(len(trace)))
    warnings = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
    metrics = walk_metrics(trace, rec, plan, wm, exo, 0.5 * (geom.heel + geom.toe), warnings)
    metrics["sea"] = label
    metrics["sea_params"] = {k: getattr(sea, k) for k in ("m_m", "k_s", "b_m", "f_max", "lead_m")}
    if setup.drive:
        dm = drive_metrics(trace, exo.names, ctrl.drives)
        for name in exo.names:
            metrics["joints"][name].update(dm[name])
        metrics["drive"] = {"motor": ctrl.drives[0].motor, "mode": ctrl.drives[0].mode, **dm["max"], **dm["total"]}
    metrics.update(
        {
            "inner_loop": trace.meta["inner"],
            "duration_s": plan.duration,
            "rate_hz": setup.rate_hz,
            "real_time_factor": plan.duration / wall,
            "period_s": setup.gait.period_s,
            "step_length_m": setup.gait.step_length,
            "pelvis_height_m": setup.gait.pelvis_height,
            "foot_placement": setup.foot_placement,
            "swing_from_stance": setup.foot_placement and setup.swing_from_stance,
            "drive": metrics.get("drive"),
            "foot_placement_shift_mm": [1e3 * pl[2] for pl in walker.placements],
        }
    )
    return WalkRun(trace, rec, plan, metrics, model, exo, wm)
