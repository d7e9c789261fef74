"""Setting up an exo run: the suspended model, the controller stack, the exo's safety limits, cuff forces.

Shared by the exo scenarios (``exo_gait``, ``exo_disturbance``, ``exo_transparency``) and usable from
Python without any of them: :class:`ExoControl` says which controllers run,
:func:`make_controller` builds them (force loops or per-SEA impedance, joint impedance, the
optional safety layer), :func:`build_exo` hangs the exo with the person at the height where the
soles clear (or touch) the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import Callable

import mujoco
import numpy as np

from ..controllers.drive import DriveController, drive_metrics
from ..controllers.safety import SafeController, SafetyLimits
from ..drive import TERMINALS
from ..drive.presets import drive_for_sea, resolve_sea
from ..errors import check
from ..runtime import Controller
from . import load_exo
from .builder import CUFFS, pose_qpos
from .control import ExoController, actuator_reference
from .loops import INNER_KINDS, WEIGHTS, force_loops, impedance_loops
from .monitor import ExoMonitor
from .person_tree import cuff_point

__all__ = [
    "ExoControl",
    "EXO_RATE_HZ",
    "DEFAULT_STIFFNESS",
    "DEFAULT_DAMPING",
    "OUTER_KINDS",
    "EXO_SATURATION",
    "EXO_SPRING_MARGIN",
    "EXO_NUT_SPEED",
    "exo_safety_limits",
    "per_joint",
    "lowest_sole",
    "build_exo",
    "make_controller",
    "safety_annotate",
    "drive_of",
    "drive_summary",
    "cuff_forces",
    "cuff_torques",
    "mujoco_warnings",
]

DEFAULT_STIFFNESS = (400.0, 400.0, 200.0)
"""Desired joint stiffness of hip, knee, ankle, N m/rad (seasim's choice)."""
DEFAULT_DAMPING = (60.0, 30.0, 6.0)
"""Desired joint damping of hip, knee, ankle, N m s/rad (about critical with the limb inertias)."""
EXO_RATE_HZ = 10000.0
"""Default control rate of the exo runs, Hz (one update per 1e-4 s physics step)."""
EXO_SATURATION = {"saturation_s": 0.2, "saturation_duty": 0.9}
"""The exo's saturation trip: 90 % of the time saturated, averaged over 0.2 s. A gait's swing phase
saturates the knee and hip motors in bursts (up to about half the time over 50 ms at the start):
the bench's 50 % over 50 ms would stop a healthy gait."""
EXO_SPRING_MARGIN = 0.97
"""The exo's spring trip as a fraction of the spring travel: the default gait (gravity feed-forward on)
takes the right hip's spring to about 91 % of its travel, which the bench's 90 % would stop."""
EXO_NUT_SPEED = 2.0
"""The exo's nut-speed trip in units of V_max: the wearer back-drives the screws past the motor's
no-load speed in a healthy swing (about 1.3 V_max), which the bench's 1.25 V_max would stop."""


@dataclass(frozen=True, kw_only=True)
class ExoControl:
    """Which controllers run the exo.

    Attributes
    ----------
    rate_hz : float
        Control rate, Hz, in [100, 100000].
    inner : str
        Inner SEA force loop, one of :data:`seasim.exo.loops.INNER_KINDS`.
    weights : str
        H-infinity weight set, one of :data:`seasim.exo.loops.WEIGHTS`.
    anti_windup : bool
        Condition the H-infinity force law on the saturated command.
    outer : str
        One of :data:`OUTER_KINDS` (used in the ``"impedance"`` mode only).
    stiffness, damping : tuple of float
        Desired joint stiffness (N m/rad) and damping (N m s/rad) of hip, knee, ankle, each >= 0.
    safety : bool
        Wrap the controller in the hardware safety layer with :func:`exo_safety_limits`.
    drive : bool
        Put the motor drive (current and voltage limits, thermal model; :mod:`seasim.controllers.drive`)
        between the controller and the nuts.
    sea : str
        The SEA preset (``paper``, ``gait``) or SEA TOML file whose drive the mounts use
        (:func:`seasim.drive.presets.resolve_sea`).
    terminal : str or None
        Motor terminal condition while unpowered, one of :data:`seasim.drive.TERMINALS` (None: each
        drive's own, ``shorted`` for the presets); needs ``drive``.
    """

    rate_hz: float = EXO_RATE_HZ
    inner: str = "hinf"
    weights: str = "tuned"
    anti_windup: bool = True
    outer: str = "joint_impedance"
    stiffness: tuple = (0.0, 0.0, 0.0)
    damping: tuple = (0.0, 0.0, 0.0)
    safety: bool = False
    drive: bool = True
    sea: str = "paper"
    terminal: str | None = None

    def validate(self) -> "ExoControl":
        check(
            math.isfinite(self.rate_hz) and 100 <= self.rate_hz <= 1e5,
            "ExoControl.rate_hz",
            self.rate_hz,
            "a control rate in [100, 100000] Hz",
        )
        check(self.inner in INNER_KINDS, "ExoControl.inner", self.inner, "one of " + ", ".join(INNER_KINDS))
        check(self.weights in WEIGHTS, "ExoControl.weights", self.weights, "one of " + ", ".join(WEIGHTS))
        check(self.outer in OUTER_KINDS, "ExoControl.outer", self.outer, "one of " + ", ".join(OUTER_KINDS))
        per_joint(self.stiffness, "ExoControl.stiffness")
        per_joint(self.damping, "ExoControl.damping")
        check(
            self.terminal is None or (self.drive and self.terminal in TERMINALS),
            "ExoControl.terminal",
            self.terminal,
            "None or, with the drive on, one of " + ", ".join(TERMINALS),
        )
        return self


def per_joint(values, name: str) -> np.ndarray:
    """Three values (hip, knee, ankle), each finite and >= 0 -> the six SEAs' values (left leg, right leg)."""
    try:
        vals = [float(v) for v in values]
    except (TypeError, ValueError):
        vals = []
    check(
        len(vals) == 3 and all(math.isfinite(v) and v >= 0 for v in vals),
        name,
        values,
        "three numbers >= 0 for hip, knee, ankle, e.g. 400,400,200",
    )
    return np.array(vals * 2)


def exo_safety_limits(exo) -> SafetyLimits:
    """The exo's safety limits: the tightest of its SEAs sets each scalar limit (margins above)."""
    ps = [m.params for m in exo.mounts]
    return SafetyLimits(
        spring_deflection_m=EXO_SPRING_MARGIN * min(p.spring_travel for p in ps),
        nut_travel_m=0.9 * min(p.nut_travel for p in ps),
        nut_speed_m_s=EXO_NUT_SPEED * min(p.v_max for p in ps),
        f_max_N=min(p.f_max for p in ps),
        **EXO_SATURATION,
    ).validate()


def lowest_sole(model, exo, q) -> float:
    """Lowest z [m] of the two sole boxes over the poses ``q`` (n, 6)."""
    d = mujoco.MjData(model)
    gids = [model.geom(f"foot_{s}_sole").id for s in "lr"]
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    low = np.inf
    for qk in np.atleast_2d(q):
        pose_qpos(model, exo, dict(zip(exo.names, qk)), d)
        for g in gids:
            pts = d.geom_xpos[g] + (corners * model.geom_size[g]) @ d.geom_xmat[g].reshape(3, 3).T
            low = min(low, float(pts[:, 2].min()))
    return low


def build_exo(q_poses, clearance: float, sea=None, **options):
    """(model, exo) with the pelvis at the height where the lowest sole over ``q_poses`` is at ``clearance``, m;
    ``sea`` (:class:`~seasim.params.SEAParams`) replaces the paper's SEA on every mount; ``options`` are
    further :class:`~seasim.exo.builder.ExoOptions` fields (e.g. ``human_servo``)."""
    m, exo = load_exo(person=True, sea=sea, **options)
    low = lowest_sole(m, exo, q_poses)
    base = exo.options.base_height - low + clearance
    return load_exo(person=True, sea=sea, base_height=float(base), **options)


def _joint_impedance(control: ExoControl, exo, q_ref, tau_ff) -> tuple[Controller, list[str], None]:
    """Joint impedance over the force loops of ``control.inner`` (the cascade's inner loops, labels)."""
    inner, labels = force_loops(exo, control.inner, control.weights, control.rate_hz, control.anti_windup)
    return inner, labels, None


def _impedance_hinf(control: ExoControl, exo, q_ref, tau_ff) -> tuple[Controller, list[str], np.ndarray]:
    """The paper's H-infinity impedance law per SEA on the actuator-space reference x_ref."""
    inner, laws = impedance_loops(exo, control.weights, control.rate_hz)
    return inner, [laws[0].label], actuator_reference(exo, q_ref, tau_ff, laws)


OUTER_KINDS: dict[str, Callable[..., tuple[Controller, list[str], np.ndarray | None]]] = {
    "joint_impedance": _joint_impedance,
    "impedance_hinf": _impedance_hinf,
}
"""Outer loops by name -> ``make(control, exo, q_ref, tau_ff) -> (inner, labels, x_ref or None)``: joint
impedance over the force loops, or the paper's H-infinity impedance law per SEA (mode ``sea_impedance``)."""


def make_controller(
    control: ExoControl,
    model,
    data,
    exo,
    channels,
    q_ref,
    qd_ref=None,
    tau_ff=None,
    mode="impedance",
    world=None,
    n_log=0,
):
    """The exo controller of ``control``, logging the cuffs and the person: ``(controller, law)``.

    ``control.inner`` picks the force loop (one design per distinct SEA,
    :func:`seasim.exo.loops.force_loops`); in mode ``"impedance"`` ``outer="impedance_hinf"``
    replaces joint impedance + force loop by the paper's H-infinity impedance controller per SEA
    (mode ``"sea_impedance"``). ``law.label`` names what runs.
    """
    control.validate()
    outer = control.outer if mode == "impedance" else "joint_impedance"
    inner, labels, x_ref = OUTER_KINDS[outer](control, exo, q_ref, tau_ff)
    if x_ref is not None:
        mode = "sea_impedance"
    law = SimpleNamespace(label=" / ".join(dict.fromkeys(labels)))
    K = per_joint(control.stiffness, "stiffness")
    B = per_joint(control.damping, "damping")
    log = []
    if exo.has_person:
        axes = ("x", "z", "ry") if exo.options.cuff.welded else ("x", "z")
        log = [f"cuff_{c}_{s}_{ax}_{kind}" for s in "lr" for c in CUFFS for ax in axes for kind in ("pos", "vel")]
        log += [f"human_{j}_pos" for j in exo.names]
    ctrl = ExoController(
        model, data, exo, inner, K, B, q_ref, qd_ref, tau_ff, mode, channels.f_max, world, log, n_log, x_ref=x_ref
    )
    if control.safety:
        limits = exo_safety_limits(exo)
        ctrl = SafeController(
            ctrl,
            limits,
            channels.spring_stiffness,
            1.0 / control.rate_hz,
            channels.names,
            monitor=ExoMonitor(model, data, exo, limits),
            f_max=channels.f_max,
        )
    if control.drive:
        drives = mount_drives(control.sea, exo)
        if control.terminal is not None:
            drives = [replace(d, terminal=control.terminal) for d in drives]
        ctrl = DriveController(
            ctrl,
            drives,
            [m.params for m in exo.mounts],
            1.0 / control.rate_hz,
            channels.names,
            powered=mode != "unpowered",
            n_log=n_log,
        )
    return ctrl, law


def mount_drives(sea: str, exo) -> list:
    """The drive of every mount: the drive of ``sea`` (a preset or SEA file) where the mount has its SEA,
    else the preset drive that realises the mount's SEAParams."""
    _, params, drive = resolve_sea(sea)
    out = []
    for m in exo.mounts:
        d = drive if m.params == params else drive_for_sea(m.params)
        check(d is not None, f"mount {m.name!r} drive", m.params, "an SEA with a drive (a preset or an SEA file)")
        out.append(d)
    return out


def drive_of(ctrl):
    """The :class:`~seasim.controllers.drive.DriveController` of ``ctrl`` (None: no drive)."""
    return ctrl if isinstance(ctrl, DriveController) else None


def drive_summary(ctrl, trace, names) -> dict | None:
    """Per-SEA drive metrics (:func:`~seasim.controllers.drive.drive_metrics`) of a run, None without a drive."""
    d = drive_of(ctrl)
    return None if d is None else drive_metrics(trace, names, d.drives)


def safety_annotate(ctrl, trace):
    """Log a :class:`~seasim.controllers.safety.SafeController`'s trip in ``trace``; returns the trip (None: none
    or no safety layer)."""
    while isinstance(ctrl, DriveController):
        ctrl = ctrl.inner
    if isinstance(ctrl, SafeController):
        ctrl.annotate(trace)
    return trace.meta.get("safety_trip")


def cuff_forces(columns: dict, exo) -> dict:
    """Interaction force magnitude [N] of each cuff, from the logged strap deflections and rates."""
    cp = exo.options.cuff
    out = {}
    if not exo.has_person:
        return out
    for s in "lr":
        for c in CUFFS:
            f = [
                cp.stiffness * columns[f"sensor/cuff_{c}_{s}_{ax}_pos"]
                + cp.damping * columns[f"sensor/cuff_{c}_{s}_{ax}_vel"]
                for ax in "xz"
            ]
            out[f"{c}_{s}"] = np.hypot(*f)
    return out


def cuff_torques(columns: dict, exo) -> dict:
    """Interaction torque [N m] of each cuff on the person about its segment's proximal joint axis.

    The strap force on the person, ``-(k q + b qdot)`` along the cuff's in-plane slides (link frame
    x, z), acts at the strap's anchor p (the cuff point moved by the deflection q; link frame, the
    joint at the origin): tau = (p x F) . axis,
    signed like the joint (positive: flexion / dorsiflexion). A pinned cuff transmits no more; a
    welded one (``CuffParams.rot_stiffness`` > 0) adds its sagittal hinge spring's moment
    ``-(k_r q_ry + b_r qdot_ry)`` about the link's y axis.
    """
    cp = exo.options.cuff
    out = {}
    if not exo.has_person:
        return out
    for s in "lr":
        for c in CUFFS:
            link = f"{c}_{s}"
            axis = np.asarray(exo.kin.joint_of_child(link).axis, float)
            p0 = np.asarray(cuff_point(exo.kin, link), float)
            qx, qz = (columns[f"sensor/cuff_{c}_{s}_{ax}_pos"] for ax in "xz")
            px, py, pz = p0[0] + qx, p0[1], p0[2] + qz  # the strap's anchor, deflected
            fx, fz = (
                -(
                    cp.stiffness * columns[f"sensor/cuff_{c}_{s}_{ax}_pos"]
                    + cp.damping * columns[f"sensor/cuff_{c}_{s}_{ax}_vel"]
                )
                for ax in "xz"
            )
            # (p x F) with F = (fx, 0, fz): x = p_y fz, y = p_z fx - p_x fz, z = -p_y fx
            out[link] = axis[0] * py * fz + axis[1] * (pz * fx - px * fz) - axis[2] * py * fx
            if cp.welded:
                out[link] = out[link] - axis[1] * (
                    cp.rot_stiffness * columns[f"sensor/cuff_{c}_{s}_ry_pos"]
                    + cp.rot_damping * columns[f"sensor/cuff_{c}_{s}_ry_vel"]
                )
    return out


def mujoco_warnings(data) -> list[str]:
    """Names of the MuJoCo warnings raised in ``data`` so far."""
    return [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
