"""The force and impedance laws for the scenarios: an H-infinity design or the paper's PID.

H-infinity designs come from :func:`seasim.design.design_force` / :func:`~seasim.design.design_impedance`
and are cached per process (a design is deterministic), so a Monte Carlo worker designs once.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..controllers.laws import KINDS, SCENARIO_RATE_HZ, ForceLaw, ImpedanceLaw
from ..controllers.pid import PAPER_PID, pid_runtime_ss
from ..errors import check
from ..params import PAPER_SEA, SEAParams
from .controller import runtime_ss
from .impedance import IMPEDANCE_SPECS, pid_impedance_controller
from .pipeline import design_force, design_impedance
from .weights import WEIGHT_SETS

__all__ = ["force_law", "impedance_law"]


def force_law(
    kind: str, weights: str | None = "paper", rate_hz: float = SCENARIO_RATE_HZ, p: SEAParams = PAPER_SEA
) -> ForceLaw:
    """The force controller ``kind`` designed for the nominal SEA ``p`` at ``rate_hz``."""
    check(kind in KINDS, "controller", kind, "one of " + ", ".join(KINDS))
    check(rate_hz > 0, "rate", rate_hz, "a control rate > 0 Hz")
    if kind == "pid":
        return ForceLaw("pid", None, float(rate_hz), pid_runtime_ss(PAPER_PID, 1.0 / rate_hz))
    _designed(kind)
    check(weights in WEIGHT_SETS, "weights", weights, "one of " + ", ".join(WEIGHT_SETS))
    return _hinf(kind, weights, float(rate_hz), p)


def _designed(kind: str) -> None:
    """A kind this module can design: the PID's gains are the paper's, a designed kind's law is H-infinity."""
    check(
        KINDS[kind].designed,
        "controller",
        kind,
        "pid or a designed (H-infinity) kind: a fixed-gain kind brings its own law "
        "(seasim.controllers.laws.ForceLaw, tests/controllers/test_toy_controller.py)",
    )


@lru_cache(maxsize=16)
def _hinf(kind: str, weights: str, rate_hz: float, p: SEAParams) -> ForceLaw:
    design = design_force(p, weights, int(rate_hz), analyse=False)
    ss = runtime_ss(design)
    assert np.isclose(ss.dt, 1.0 / rate_hz)
    return ForceLaw(kind, weights, rate_hz, ss)


def impedance_law(
    kind: str, weights: str = "paper", rate_hz: float = SCENARIO_RATE_HZ, p: SEAParams = PAPER_SEA
) -> ImpedanceLaw:
    """The impedance controller ``kind`` for the free-load SEA ``p`` at ``rate_hz``."""
    check(kind in KINDS, "controller", kind, "one of " + ", ".join(KINDS))
    if kind != "pid":
        _designed(kind)
    check(weights in WEIGHT_SETS, "weights", weights, "one of " + ", ".join(WEIGHT_SETS))
    return _impedance(kind, weights, float(rate_hz), p)


@lru_cache(maxsize=16)
def _impedance(kind: str, weights: str, rate_hz: float, p: SEAParams) -> ImpedanceLaw:
    spec = IMPEDANCE_SPECS[weights]
    if kind == "pid":
        ss = pid_impedance_controller(spec, 1.0 / rate_hz)
    else:
        ss = runtime_ss(design_impedance(p, weights, int(rate_hz), analyse=False))
    return ImpedanceLaw(kind, weights, rate_hz, ss, spec)
