"""The force and impedance laws a scenario runs, as the runtime sees them.

A :class:`ForceLaw` or :class:`ImpedanceLaw` holds the discrete law as a python-control state
space with the runtime's inputs (for LTI predictions) and makes the vectorised runtime controller.
The laws are made by :func:`seasim.design.laws.force_law` and :func:`seasim.design.laws.impedance_law`
(an H-infinity design or the paper's PID).
"""

from __future__ import annotations

from dataclasses import dataclass

import control
from numpy.typing import ArrayLike

from ..params import PAPER_SEA
from ..runtime import Controller, LinearController
from .registry import KINDS

__all__ = ["ForceLaw", "ImpedanceLaw", "KINDS", "SCENARIO_RATE_HZ"]

SCENARIO_RATE_HZ = 2000.0
"""Default control rate of the laws the scenarios run, Hz (the physics runs at 10 kHz). Not the
design's default (:data:`seasim.design.pipeline.DESIGN_RATE_HZ`, 10 kHz, the ``seasim design`` rate)."""


@dataclass(frozen=True)
class ForceLaw:
    """A discrete force controller, F_m = K(F_ref, F_l)."""

    kind: str
    """A key of :data:`seasim.controllers.registry.KINDS` (``"hinf"``, ``"pid"``)."""

    weights: str | None
    """H-infinity weight set (a key of :data:`seasim.design.weights.WEIGHT_SETS`); None for the PID."""

    rate_hz: float
    """Control rate, Hz."""

    ss: control.StateSpace
    """Discrete law, inputs (F_ref, F_l) [N], output F_m [N], dt = 1 / rate_hz, no delay."""

    @property
    def label(self) -> str:
        """The kind's label, with the weight set of a design (``"PID"``, ``"H-inf (tuned)"``)."""
        label = KINDS[self.kind].label
        return f"{label} ({self.weights})" if self.weights is not None else label

    def runtime(self, n: int = 1, f_max: ArrayLike = PAPER_SEA.f_max) -> Controller:
        """A fresh runtime controller for ``n`` SEAs, made by the kind's maker (the PID with its anti-windup)."""
        return KINDS[self.kind].make(self, n, f_max)


@dataclass(frozen=True)
class ImpedanceLaw:
    """A discrete impedance controller F_m = K(x_ref, x_l, F_l), with its desired Z(s)."""

    kind: str
    """``"hinf"`` (the paper's section 4 design) or ``"pid"`` (PID force loop on F_ref = sigma Z^-1 (x_l - x_ref))."""

    weights: str
    """Weight set / impedance spec name (``"paper"`` or ``"tuned"``)."""

    rate_hz: float
    ss: control.StateSpace
    """Discrete law, inputs (x_ref [m], x_l [m], F_l [N]), output F_m [N], no delay."""

    spec: object
    """The :class:`seasim.design.ImpedanceSpec` (B_v, K_v, sign sigma of Z F_l)."""

    @property
    def label(self) -> str:
        """``"<kind's label> impedance (<weights>)"``."""
        return f"{KINDS[self.kind].label} impedance ({self.weights})"

    def runtime(self, n: int = 1) -> LinearController:
        """A fresh :class:`~seasim.runtime.LinearController` for ``n`` SEAs (the law is LTI for both kinds)."""
        return LinearController(self.ss, ("x_ref", "x_l", "F_l"), n)
