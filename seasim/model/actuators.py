"""What drives the nut: the registry of actuator kinds, one function each that adds the SEA's motor.

An actuator kind adds, to a spec that holds an SEA chain, the actuator ``<prefix>motor``
(:data:`seasim.model.names.MOTOR`) whose control is the motor force F_m at the nut in newtons and
whose ``ctrlrange`` is +-F_max: that is all the runtime reads of it
(:class:`seasim.runtime.SEAChannels` finds the actuator by name and F_max in its range), so a
new kind needs no change anywhere else. ``motor`` (the paper's eq. 3: an ideal force source, the
rotor damping b_m c^2 making the DC motor's force-speed line) is the default; a lab with another
drive model registers its own (:func:`register_actuator`, docs/architecture.md's worked example
adds a current-loop lag).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco

from ..errors import SeasimError
from ..params import SEAParams
from .names import MOTOR, MOTOR_JOINT

__all__ = ["ActuatorKind", "ACTUATOR_KINDS", "DEFAULT_ACTUATOR", "actuator_kind", "register_actuator", "add_motor"]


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


DEFAULT_ACTUATOR = "motor"
"""The actuator kind of every shipped model (the paper's eq. 3)."""

ACTUATOR_KINDS: dict[str, ActuatorKind] = {
    DEFAULT_ACTUATOR: ActuatorKind(DEFAULT_ACTUATOR, "ideal motor force F_m at the nut (paper eq. 3)", add_motor),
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
