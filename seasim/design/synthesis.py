"""H-infinity synthesis with python-control/slycot, with a fixed-gamma bisection fallback.

:func:`synthesize` first calls :func:`control.hinfsyn` (slycot ``sb10ad``, which searches gamma
itself). Its result is accepted only if the closed loop ``lft(P, K)`` is stable. Where sb10ad
fails (it raises on some plants, e.g. near jw-axis modes) or returns an unstable loop,
:func:`bisect_gamma` bisects gamma with slycot's fixed-gamma synthesis ``sb10fd``; a gamma is
*admissible* when sb10fd returns a controller, the closed loop is stable and its H-infinity
norm (``control.norm(..., 'inf')``, slycot ``ab13dd``) is at most gamma. No Riccati equation
is solved here by hand.

Sign convention: slycot (and therefore hinfsyn, mixsyn) close the loop as ``u = K y`` with the
plant's measured output ``y`` (a positive-feedback LFT). What ``y`` is depends on the plant:
see :mod:`seasim.design.plant`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from ..errors import SeasimError, check
from .blas import single_threaded

__all__ = ["HinfResult", "InfeasibleDesign", "synthesize", "fixed_gamma", "bisect_gamma", "closed_loop"]


class InfeasibleDesign(SeasimError):
    """The weights admit no controller meeting them; :attr:`gamma` is the best gamma found (inf: none)."""

    def __init__(self, field: str, value: object, gamma: float, limit: float):
        self.gamma = gamma
        self.limit = limit
        best = f"{gamma:.6g}" if math.isfinite(gamma) else "none (no stabilising controller)"
        super().__init__(
            field,
            value,
            f"weights that admit gamma <= {limit:g} (||T_zw||inf <= gamma); the best gamma found is {best}",
        )


@dataclass(frozen=True, eq=False)
class HinfResult:
    """An H-infinity controller for a partitioned plant P, closed as ``u = K y``."""

    controller: control.StateSpace
    """K from the measured output y to the control input u (slycot's LFT convention)."""

    gamma: float
    """Achieved closed-loop norm ||lft(P, K)||_inf, from control.norm (slycot ab13dd)."""

    method: str
    """``"hinfsyn"`` (slycot sb10ad's own gamma search) or ``"bisection"`` (sb10fd + stability check)."""

    iterations: int = 0
    """Fixed-gamma syntheses tried by the bisection (0 for hinfsyn)."""


def closed_loop(plant: control.StateSpace, k: control.StateSpace, nmeas: int = 1, ncon: int = 1) -> control.StateSpace:
    """The closed loop T_zw = lft(P, K) with ``u = K y`` (python-control's ``StateSpace.lft``)."""
    return plant.lft(k, ncon, nmeas)


def _stable(sys: control.StateSpace) -> bool:
    return bool(np.all(np.real(sys.poles()) < 0.0)) if sys.nstates else True


def _norm(sys: control.StateSpace) -> float:
    return float(control.norm(sys, "inf")) if _stable(sys) else math.inf


def fixed_gamma(plant: control.StateSpace, gamma: float, nmeas: int = 1, ncon: int = 1) -> control.StateSpace | None:
    """The central controller of slycot ``sb10fd`` for ``gamma``; None if gamma is not admissible."""
    from slycot import sb10fd
    from slycot.exceptions import SlycotError

    n, m, p = plant.nstates, plant.ninputs, plant.noutputs
    try:
        ak, bk, ck, dk, _ = sb10fd(n, m, p, ncon, nmeas, gamma, plant.A, plant.B, plant.C, plant.D)
    except (SlycotError, ValueError, ArithmeticError):
        return None
    k = control.ss(ak, bk, ck, dk)
    if not np.all(np.isfinite(k.A)) or not np.all(np.isfinite(k.D)):
        return None
    cl = closed_loop(plant, k, nmeas, ncon)
    if not _stable(cl) or _norm(cl) > gamma * (1.0 + 1e-6):
        return None
    return k


def bisect_gamma(
    plant: control.StateSpace,
    nmeas: int = 1,
    ncon: int = 1,
    *,
    rtol: float = 1e-3,
    gamma_max: float = 1e6,
    start: float = 1.0,
) -> HinfResult:
    """Bisect (geometrically) the smallest admissible gamma of :func:`fixed_gamma`.

    Raises :class:`InfeasibleDesign` if no gamma up to ``gamma_max`` is admissible.
    """
    tries = 0

    def admissible(g: float) -> control.StateSpace | None:
        nonlocal tries
        tries += 1
        return fixed_gamma(plant, g, nmeas, ncon)

    k = admissible(start)
    if k is not None:
        hi, k_hi, lo = start, k, start / 2.0
        while lo > 1e-9:
            k = admissible(lo)
            if k is None:
                break
            hi, k_hi, lo = lo, k, lo / 2.0
    else:
        lo, hi = start, 2.0 * start
        while True:
            k_hi = admissible(hi)
            if k_hi is not None:
                break
            lo, hi = hi, 2.0 * hi
            if hi > gamma_max:
                raise InfeasibleDesign("gamma", hi, math.inf, gamma_max)
    while hi / lo > 1.0 + rtol:
        mid = math.sqrt(lo * hi)
        k = admissible(mid)
        if k is None:
            lo = mid
        else:
            hi, k_hi = mid, k
    gamma = _norm(closed_loop(plant, k_hi, nmeas, ncon))
    return HinfResult(k_hi, gamma, "bisection", tries)


@single_threaded
def synthesize(
    plant: control.StateSpace, nmeas: int = 1, ncon: int = 1, *, method: str = "auto", rtol: float = 1e-3
) -> HinfResult:
    """H-infinity controller for ``plant`` (inputs ``[w, u]``, outputs ``[z, y]``).

    Parameters
    ----------
    plant : control.StateSpace
        Partitioned plant; the last ``ncon`` inputs are u, the last ``nmeas`` outputs are y.
    method : {"auto", "hinfsyn", "bisection"}
        ``auto`` tries :func:`control.hinfsyn` and falls back to :func:`bisect_gamma` if slycot's
        gamma search fails or its closed loop is not stable.
    rtol : float
        Relative gamma tolerance of the bisection.

    Returns
    -------
    HinfResult
    """
    check(method in ("auto", "hinfsyn", "bisection"), "method", method, "one of auto, hinfsyn, bisection")
    if method in ("auto", "hinfsyn"):
        try:
            k, cl, _gam, _rcond = control.hinfsyn(plant, nmeas, ncon)
            cl = closed_loop(plant, k, nmeas, ncon)
            if _stable(cl):
                return HinfResult(k, _norm(cl), "hinfsyn", 0)
        except Exception:  # slycot raises several types (SlycotArithmeticError, ValueError)
            if method == "hinfsyn":
                raise
        if method == "hinfsyn":
            raise InfeasibleDesign("gamma", "hinfsyn", math.inf, math.inf)
    return bisect_gamma(plant, nmeas, ncon, rtol=rtol)
