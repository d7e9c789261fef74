"""What drives the nut: the registry of actuator kinds, one function each that adds the SEA's motor.

An actuator kind adds, to a spec that holds an SEA chain, the actuator ``<prefix>motor``
(:data:`seasim.model.names.MOTOR`) whose control is the motor force F_m at the nut in newtons and
whose ``ctrlrange`` is +-F_max: that is all the runtime reads of it
(:class:`seasim.runtime.SEAChannels` finds the actuator by name and F_max in its range), so a
new kind needs no change anywhere else. ``motor`` (the paper's eq. 3: an ideal force source, the
rotor damping b_m c^2 making the DC motor's force-speed line) is the default; a lab with another
drive model registers its own (:func:`register_actuator`, docs/architecture.md's worked example
adds a current-loop lag). ``dcmotor`` is MuJoCo's own DC motor (``set_to_dcmotor``) with the SEA's
drive (:func:`seasim.drive.dcmotor.native_dcmotor`): its control is the terminal voltage expressed as
the force F_m = F_stall u / U (N, the same +-F_max range), the back-EMF damping b_el is the motor's
and the rotor hinge keeps only the rest of b_m; :func:`dcmotor_kind` builds the kind for any drive.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco

from ..errors import SeasimError
from ..params import SEAParams
from .names import MOTOR, MOTOR_JOINT

if TYPE_CHECKING:
    from ..drive.model import DriveParams

__all__ = [
    "ActuatorKind",
    "ACTUATOR_KINDS",
    "DEFAULT_ACTUATOR",
    "actuator_kind",
    "register_actuator",
    "add_motor",
    "dcmotor_kind",
]


def add_motor(spec: mujoco.MjSpec, p: SEAParams, prefix: str = "") -> mujoco.MjsActuator:
    """Motor force F_m at the nut, N: a ``motor`` on the rotor hinge with gear c, saturated at +-F_max.

    Parameters
    ----------
    spec : mujoco.MjSpec
        A spec holding the SEA chain ``prefix`` (its ``motor`` default class included).
    p : SEAParams
        The SEA: its screw ratio c = lead / 2 pi is the gear, its F_max the control range.
    prefix : str
        The SEA's element prefix.

    Returns
    -------
    mujoco.MjsActuator
    """
    act = spec.add_actuator(
        default=spec.find_default("motor"),
        name=prefix + MOTOR,
        target=prefix + MOTOR_JOINT,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
    )
    act.set_to_motor()
    act.gear = [float(p.screw_ratio), 0.0, 0.0, 0.0, 0.0, 0.0]
    act.ctrlrange = [-float(p.f_max), float(p.f_max)]
    return act


@dataclass(frozen=True)
class ActuatorKind:
    """One way of driving the nut: its name, a one-line summary and the function that adds it."""

    name: str
    summary: str
    add: Callable[[mujoco.MjSpec, SEAParams, str], mujoco.MjsActuator]
    """``add(spec, params, prefix)``: adds actuator ``<prefix>motor`` (control F_m, N; range +-F_max)."""


def dcmotor_kind(
    drive: "DriveParams | None" = None,
    name: str = "dcmotor",
    winding_lag: bool | None = None,
    thermal: bool = False,
    current_limit: bool = False,
) -> "ActuatorKind":
    """MuJoCo's DC motor on the rotor hinge (gear c) for ``drive`` (None: the SEA's preset drive).

    Control: F_m = F_stall u / U at the nut, N, ctrlrange +-F_max; the motor's force is
    ``F_m - b_el v`` (plus, as asked, its current state, thermal state and current clamp: see
    :func:`seasim.drive.dcmotor.native_dcmotor`); the rotor hinge's damping becomes
    ``b_m c**2 - b_el c**2`` so that the line's slope stays the SEA's b_m.
    """

    def add(spec: mujoco.MjSpec, p: SEAParams, prefix: str = "") -> mujoco.MjsActuator:
        from ..drive.dcmotor import native_dcmotor
        from ..drive.presets import drive_for_sea

        d = drive if drive is not None else drive_for_sea(p)
        if d is None:
            raise SeasimError("actuator", name, "an SEA preset's (paper, gait) or a kind built by dcmotor_kind(drive)")
        nat = native_dcmotor(d, winding_lag=winding_lag, thermal=thermal, current_limit=current_limit)
        c = float(p.screw_ratio)
        joint = spec.joint(prefix + MOTOR_JOINT)
        rest = float(p.rotor_damping) - d.b_electrical * c * c
        if rest < 0:
            raise SeasimError("actuator", name, f"a drive whose b_el {d.b_electrical:g} N s/m is at most b_m {p.b_m:g}")
        joint.damping = [rest, 0.0, 0.0]
        act = spec.add_actuator(
            default=spec.find_default("motor"),
            name=prefix + MOTOR,
            target=prefix + MOTOR_JOINT,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
        )
        try:
            act.set_to_dcmotor(**nat.kwargs())
        except ValueError as err:
            raise SeasimError("actuator", name, f"a DC motor MuJoCo accepts ({err})") from None
        act.gear = [c, 0.0, 0.0, 0.0, 0.0, 0.0]
        act.ctrlrange = [-float(p.f_max), float(p.f_max)]
        return act

    return ActuatorKind(name, "MuJoCo's DC motor (set_to_dcmotor) with the SEA's drive, control F_stall u / U", add)


DEFAULT_ACTUATOR = "motor"
"""The actuator kind of every shipped model (the paper's eq. 3)."""

ACTUATOR_KINDS: dict[str, ActuatorKind] = {
    DEFAULT_ACTUATOR: ActuatorKind(DEFAULT_ACTUATOR, "ideal motor force F_m at the nut (paper eq. 3)", add_motor),
    "dcmotor": dcmotor_kind(),
}
"""Name -> :class:`ActuatorKind`: the one registry of actuator kinds."""


def actuator_kind(name: str, option: str = "actuator") -> ActuatorKind:
    """The registered kind ``name``; our one-line error naming ``option`` and the kinds otherwise."""
    if not isinstance(name, str) or name not in ACTUATOR_KINDS:
        raise SeasimError(option, name, "one of " + ", ".join(ACTUATOR_KINDS))
    return ACTUATOR_KINDS[name]


def register_actuator(kind: ActuatorKind) -> ActuatorKind:
    """Add ``kind`` to :data:`ACTUATOR_KINDS`; a name already taken is our error (no kind is replaced)."""
    if not isinstance(kind, ActuatorKind):
        raise SeasimError("actuator kind", type(kind).__name__, "a seasim.model.ActuatorKind")
    if kind.name in ACTUATOR_KINDS:
        raise SeasimError(
            "actuator kind", kind.name, "a name not yet registered (taken: " + ", ".join(ACTUATOR_KINDS) + ")"
        )
    ACTUATOR_KINDS[kind.name] = kind
    return kind
