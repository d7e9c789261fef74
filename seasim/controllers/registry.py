"""The one registry of controller kinds: a kind's name -> how to make its runtime controller.

A force law (:class:`~seasim.controllers.laws.ForceLaw`) names its kind; :meth:`ForceLaw.runtime`
makes the runtime controller with the kind's :attr:`ControllerKind.make`. The CLI options and the
scenarios take their choices from :data:`KINDS` (``--controller``, ``--inner``), the design layer
checks a kind against it. Adding a controller is :func:`register` (see
``tests/controllers/test_toy_controller.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import control
from numpy.typing import ArrayLike

from ..errors import check
from ..runtime import Controller, LinearController
from .pid import PAPER_PID, PIDController

__all__ = ["ControllerKind", "KINDS", "register", "unregister"]


class Law(Protocol):
    """What a maker reads of a law (:class:`~seasim.controllers.laws.ForceLaw`)."""

    @property
    def rate_hz(self) -> float:
        """Control rate, Hz."""
        ...

    @property
    def ss(self) -> control.StateSpace:
        """The discrete law, inputs (F_ref, F_l), output F_m."""
        ...


Maker = Callable[[Law, int, ArrayLike], Controller]
"""``make(law, n, f_max)``: the runtime controller of ``law`` for ``n`` SEAs with force limits ``f_max``, N."""


@dataclass(frozen=True)
class ControllerKind:
    """A kind of force controller.

    Attributes
    ----------
    name : str
        The kind's name (``--controller`` / ``--inner`` value).
    make : Maker
        ``make(law, n, f_max) -> Controller``.
    label : str
        Name in titles and tables (``"PID"``, ``"H-inf"``).
    designed : bool
        The law is an H-infinity design (it needs a weight set); False: fixed gains.
    """

    name: str
    make: Maker
    label: str
    designed: bool = False


KINDS: dict[str, ControllerKind] = {}
"""Every registered kind by name, in registration order (``hinf``, ``pid``, then any added)."""


def register(kind: ControllerKind, replace: bool = False) -> ControllerKind:
    """Add ``kind`` to :data:`KINDS` (``replace``: a kind of that name may be there); returns it."""
    check(isinstance(kind, ControllerKind), "controller kind", kind, "a ControllerKind")
    check(replace or kind.name not in KINDS, "controller kind", kind.name, "a name not registered yet")
    KINDS[kind.name] = kind
    return kind


def unregister(name: str) -> None:
    """Remove the kind ``name`` (a no-op if it is not registered)."""
    KINDS.pop(name, None)


def _linear(law: Law, n: int, f_max: ArrayLike) -> Controller:
    """The H-infinity design as a :class:`~seasim.runtime.LinearController` (the loop clips at +-F_max)."""
    return LinearController(law.ss, ("F_ref", "F_l"), n)


def _pid(law: Law, n: int, f_max: ArrayLike) -> Controller:
    """The paper's PID with its back-calculation anti-windup at ``f_max``."""
    return PIDController(n, 1.0 / law.rate_hz, f_max, PAPER_PID)


register(ControllerKind("hinf", _linear, "H-inf", designed=True))
register(ControllerKind("pid", _pid, "PID"))
