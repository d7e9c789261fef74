"""The controller stack of an exo run: which controllers run (:class:`ExoControl`) and building them.

Shared by the exo scenarios (``exo_gait``, ``exo_disturbance``, ``exo_transparency``) and usable from
Python without any of them: :class:`ExoControl` says which controllers run,
:func:`make_controller` builds them (force loops or per-SEA impedance, joint impedance, the
optional safety layer with :func:`~seasim.exo.control.limits.exo_safety_limits`, the motor drives of
:mod:`seasim.exo.control.drives`). The suspended exo itself: :func:`seasim.exo.model.shipped.build_exo`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import Callable

import numpy as np

from ...controllers.drive import DriveController
from ...controllers.safety import SafeController
from ...drive import TERMINALS
from ...errors import check
from ...runtime import Controller
from ..model.person import CUFFS
from .cascade import ExoController, actuator_reference
from .drives import mount_drives
from .limits import exo_safety_limits
from .loops import INNER_KINDS, WEIGHTS, force_loops, impedance_loops
from .monitor import ExoMonitor

__all__ = [
    "ExoControl",
    "EXO_RATE_HZ",
    "DEFAULT_STIFFNESS",
    "DEFAULT_DAMPING",
    "OUTER_KINDS",
    "per_joint",
    "make_controller",
]

DEFAULT_STIFFNESS = (400.0, 400.0, 200.0)
"""Desired joint stiffness of hip, knee, ankle, N m/rad (seasim's choice)."""
DEFAULT_DAMPING = (60.0, 30.0, 6.0)
"""Desired joint damping of hip, knee, ankle, N m s/rad (about critical with the limb inertias)."""
EXO_RATE_HZ = 10000.0
"""Default control rate of the exo runs, Hz (one update per 1e-4 s physics step)."""


@dataclass(frozen=True, kw_only=True)
class ExoControl:
    """Which controllers run the exo.

    Attributes
    ----------
    rate_hz : float
        Control rate, Hz, in [100, 100000].
    inner : str
        Inner SEA force loop, one of :data:`seasim.exo.control.loops.INNER_KINDS`.
    weights : str
        H-infinity weight set, one of :data:`seasim.exo.control.loops.WEIGHTS`.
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
    :func:`seasim.exo.control.loops.force_loops`); in mode ``"impedance"`` ``outer="impedance_hinf"``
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
