"""The force controllers a scenario can run: the H-infinity design or the paper's PID.

:func:`force_law` returns a :class:`ForceLaw`: the discrete law as a python-control state
space with the runtime's inputs ``(F_ref, F_l)`` (for LTI predictions) and a factory of the
vectorised runtime controller. H-infinity designs come from :mod:`seasim.design` and are
cached per process (a design is deterministic), so a Monte Carlo worker designs once.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from .errors import check
from .params import PAPER_SEA, SEAParams
from .pid import PAPER_PID, PIDController, pid_runtime_ss
from .runtime import LinearController

__all__ = ["ForceLaw", "force_law", "ImpedanceLaw", "impedance_law", "KINDS", "WEIGHT_SETS", "DEFAULT_RATE_HZ"]

KINDS = ("hinf", "pid")
WEIGHT_SETS = ("paper", "tuned")
DEFAULT_RATE_HZ = 2000.0
"""Default control rate, Hz (the physics runs at 10 kHz)."""


@dataclass(frozen=True)
class ForceLaw:
    """A discrete force controller, F_m = K(F_ref, F_l)."""

    kind: str
    """``"hinf"`` or ``"pid"``."""

    weights: str | None
    """H-infinity weight set (``"paper"`` or ``"tuned"``); None for the PID."""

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


def force_law(kind: str, weights: str | None = "paper", rate_hz: float = DEFAULT_RATE_HZ,
              p: SEAParams = PAPER_SEA) -> ForceLaw:
    """The force controller ``kind`` designed for the nominal SEA ``p`` at ``rate_hz``."""
    check(kind in KINDS, "controller", kind, "one of " + ", ".join(KINDS))
    check(rate_hz > 0, "rate", rate_hz, "a control rate > 0 Hz")
    if kind == "pid":
        return ForceLaw("pid", None, float(rate_hz), pid_runtime_ss(PAPER_PID, 1.0 / rate_hz))
    check(weights in WEIGHT_SETS, "weights", weights, "one of " + ", ".join(WEIGHT_SETS))
    return _hinf(weights, float(rate_hz), p)


@lru_cache(maxsize=16)
def _hinf(weights: str, rate_hz: float, p: SEAParams) -> ForceLaw:
    from .design import design_force, runtime_ss

    design = design_force(p, weights, int(rate_hz), analyse=False)
    ss = runtime_ss(design)
    assert np.isclose(ss.dt, 1.0 / rate_hz)
    return ForceLaw("hinf", weights, rate_hz, ss)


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


def impedance_law(kind: str, weights: str = "paper", rate_hz: float = DEFAULT_RATE_HZ,
                  p: SEAParams = PAPER_SEA) -> ImpedanceLaw:
    """The impedance controller ``kind`` for the free-load SEA ``p`` at ``rate_hz``."""
    check(kind in KINDS, "controller", kind, "one of " + ", ".join(KINDS))
    check(weights in WEIGHT_SETS, "weights", weights, "one of " + ", ".join(WEIGHT_SETS))
    return _impedance(kind, weights, float(rate_hz), p)


@lru_cache(maxsize=16)
def _impedance(kind: str, weights: str, rate_hz: float, p: SEAParams) -> ImpedanceLaw:
    from .design import IMPEDANCE_SPECS, design_impedance, runtime_ss
    from .design.impedance import pid_impedance_controller

    spec = IMPEDANCE_SPECS[weights]
    if kind == "pid":
        ss = pid_impedance_controller(spec, 1.0 / rate_hz)
    else:
        ss = runtime_ss(design_impedance(p, weights, int(rate_hz), analyse=False))
    return ImpedanceLaw(kind, weights, rate_hz, ss, spec)
