"""The force and impedance laws a scenario runs, as the runtime sees them.

A :class:`ForceLaw` or :class:`ImpedanceLaw` holds the discrete law as a python-control state
space with the runtime's inputs (for LTI predictions) and makes the vectorised runtime controller.
The laws are made by :func:`seasim.design.laws.force_law` and :func:`seasim.design.laws.impedance_law`
(an H-infinity design or the paper's PID).
"""

from __future__ import annotations

from dataclasses import dataclass

import control

from ..params import PAPER_SEA
from ..runtime import LinearController
from .pid import PAPER_PID, PIDController

__all__ = ["ForceLaw", "ImpedanceLaw", "KINDS", "SCENARIO_RATE_HZ"]

KINDS = ("hinf", "pid")
"""Controller kinds a law can be: the H-infinity design or the paper's PID."""

SCENARIO_RATE_HZ = 2000.0
"""Default control rate of the laws the scenarios run, Hz (the physics runs at 10 kHz). Not the
design's default (:data:`seasim.design.pipeline.DESIGN_RATE_HZ`, 10 kHz, the ``seasim design`` rate)."""


@dataclass(frozen=True)
class ForceLaw:
    """A discrete force controller, F_m = K(F_ref, F_l)."""

    kind: str
    """``"hinf"`` or ``"pid"``."""

    weights: str | None
    """H-infinity weight set (a key of :data:`seasim.design.weights.WEIGHT_SETS`); None for the PID."""

    rate_hz: float
    """Control rate, Hz."""

    ss: control.StateSpace
    """Discrete law, inputs (F_ref, F_l) [N], output F_m [N], dt = 1 / rate_hz, no delay."""

    @property
    def label(self) -> str:
        return "PID" if self.kind == "pid" else f"H-inf ({self.weights})"

    def runtime(self, n: int = 1, f_max=PAPER_SEA.f_max):
        """A fresh runtime controller for ``n`` SEAs (the PID with its anti-windup)."""
        if self.kind == "pid":
            return PIDController(n, 1.0 / self.rate_hz, f_max, PAPER_PID)
        return LinearController(self.ss, ("F_ref", "F_l"), n)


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
        return f"{'H-inf' if self.kind == 'hinf' else 'PID'} impedance ({self.weights})"

    def runtime(self, n: int = 1) -> LinearController:
        return LinearController(self.ss, ("x_ref", "x_l", "F_l"), n)
