"""From a continuous H-infinity controller to the discrete law the runtime runs.

Synthesis returns controllers of the plant-plus-weights order with poles far beyond any
sample rate (1e5 rad/s from W_u's corner, and 1e8-1e10 rad/s modes of the near-optimal
central controller). Two steps make them implementable:

1. **Reduction** (:func:`reduce_controller`): balanced reduction with matched DC gain,
   ``control.balred(K, r, method='matchdc')`` (slycot ``ab09nd``, a singular-perturbation
   approximation of the balanced realisation). Unlike plain truncation it keeps K(0), i.e.
   the integral action and the steady-state error, and it turns the discarded fast modes into
   a feedthrough instead of dropping their DC contribution.
2. **Discretisation** (:func:`discretize`): Tustin (bilinear) at the control rate,
   ``control.c2d(K, dt, 'tustin')``. Chosen because it maps the stable region onto the unit disc
   (a stable K stays stable), keeps the DC gain exactly and matches K(jw) to second order in
   wT near crossover. ZOH of a *controller* adds its own half-sample lag: measured on the
   sampled-data loops (order 3, one-sample delay) it moved the bandwidth 1.5-2x as far as Tustin
   did (paper weights at 2.5 kHz: +8.3 % against +4.6 %; tuned at 10 kHz: +6.3 % against
   +4.6 %). python-control's c2d offers matched pole-zero only for transfer functions. Poles
   beyond Nyquist are what Tustin handles worst (a 1e9 rad/s pole lands at z ~ -1, a barely
   damped Nyquist oscillation) - which is why reduction comes first.

:func:`implementation_check` then compares the sampled-data loop (ZOH plant, discrete K, a
one-sample computation delay) with the continuous design and over the +-50 % corners;
:func:`violation` says by how much a failing check misses, and :func:`impedance_sampled_passes` /
:func:`impedance_violation` are the same acceptance for the impedance loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import control

from ..errors import check
from .analysis import bandwidth, hinf_norm, is_stable, lti_step_metrics, sampled_loop

__all__ = [
    "PHYSICS_RATE_HZ",
    "CONTROL_RATES_HZ",
    "DISCRETISATION_METHOD",
    "TOLERANCE",
    "check_rate",
    "reduce_controller",
    "discretize",
    "implementation_check",
    "implementation_table",
    "violation",
    "impedance_sampled_passes",
    "impedance_violation",
]

PHYSICS_RATE_HZ = 10000
"""MuJoCo physics rate (timestep 1e-4 s); control rates must divide it."""

CONTROL_RATES_HZ = (1000, 2000, 2500, 5000, 10000)
"""Control rates searched for the minimum rate (all divide the 10 kHz physics rate)."""

DISCRETISATION_METHOD = "tustin"
"""Controller discretisation method (see module docstring)."""

TOLERANCE = 0.05
"""Sampled-data acceptance: bandwidth within 5 % (relative), step overshoot within 5 percentage
points (i.e. the step peak within 5 % of the final value) and peak sensitivity ||S||inf (the
inverse of the stability margin min|1 + L|) at most 5 % above the continuous loop's."""


def check_rate(rate_hz: float, field: str = "rate_hz") -> float:
    """Validate a control rate: a positive integer number of Hz dividing 10 kHz (``field`` names it)."""
    ok = isinstance(rate_hz, (int, float)) and not isinstance(rate_hz, bool) and math.isfinite(rate_hz)
    ok = ok and rate_hz >= 100 and float(rate_hz).is_integer() and PHYSICS_RATE_HZ % int(rate_hz) == 0
    check(
        ok,
        field,
        rate_hz,
        "a rate in Hz that divides the 10 kHz physics rate and is >= 100 "
        "(e.g. " + ", ".join(str(r) for r in CONTROL_RATES_HZ) + ")",
    )
    return float(rate_hz)


def reduce_controller(k: control.LTI, order: int) -> control.StateSpace:
    """Balanced reduction of ``k`` to ``order`` states keeping the DC gain (balred, matchdc)."""
    k = control.ss(k)
    check(
        isinstance(order, int) and not isinstance(order, bool) and order >= 1,
        "order",
        order,
        f"an integer >= 1 (the full order is {k.nstates})",
    )
    if order >= k.nstates:
        return k
    return control.balred(k, order, method="matchdc")


def discretize(k: control.LTI, dt: float, method: str = DISCRETISATION_METHOD) -> control.StateSpace:
    """``control.c2d(k, dt, method)``; Tustin by default."""
    check(
        method in ("tustin", "zoh", "foh", "backward_diff", "euler"),
        "method",
        method,
        "one of tustin, zoh, foh, backward_diff, euler",
    )
    return control.c2d(control.ss(k), dt, method)


def implementation_check(
    g: control.LTI,
    k_disc: control.StateSpace,
    dt: float,
    reference: dict,
    corner_plants: Sequence[tuple[str, control.LTI]] = (),
    delay_samples: int = 1,
    tol: float = TOLERANCE,
    _zoh: dict[str | None, control.StateSpace] | None = None,
    skip_corners_if_failing: bool = False,
) -> dict[str, Any]:
    """Sampled-data loop of plant ``g`` with ``k_disc`` (on e = r - y) against the continuous design.

    Parameters
    ----------
    g : LTI
        Continuous plant F_l/F_m.
    k_disc : control.StateSpace
        Discrete controller from e to F_m.
    reference : dict
        Continuous-loop ``bandwidth_rad_s``, ``overshoot_pct`` and (optional) ``hinf_norm_S``.
    corner_plants : sequence of (label, LTI)
        Plants whose sampled-data loops must be stable too.

    Returns
    -------
    dict
        Discrete bandwidth, overshoot, their errors, stability and ``passes``. With
        ``skip_corners_if_failing`` a loop that already fails on its bandwidth gets no overshoot
        and one that fails nominally no corner check (None), since neither could change the verdict.
    """
    zoh = _zoh or {}
    loops = sampled_loop(g, k_disc, dt, delay_samples, zoh.get(None))
    stable = is_stable(loops["T"])
    out: dict[str, Any] = {
        "rate_hz": 1.0 / dt,
        "delay_samples": delay_samples,
        "stable": stable,
        "bandwidth_rad_s": math.nan,
        "overshoot_pct": math.nan,
        "hinf_norm_S": math.inf,
    }
    if stable:
        out["bandwidth_rad_s"] = bandwidth(loops["T"], dt)
        bw_ok = abs(out["bandwidth_rad_s"] / reference["bandwidth_rad_s"] - 1.0) <= tol
        if bw_ok or not skip_corners_if_failing:
            out["overshoot_pct"] = lti_step_metrics(loops["T"], dt, out["bandwidth_rad_s"])["overshoot_pct"]
            out["hinf_norm_S"] = hinf_norm(loops["S"])
    out["bandwidth_error"] = out["bandwidth_rad_s"] / reference["bandwidth_rad_s"] - 1.0
    out["overshoot_error_pct_points"] = out["overshoot_pct"] - reference["overshoot_pct"]
    s_ref = reference.get("hinf_norm_S")
    out["S_peak_error"] = out["hinf_norm_S"] / s_ref - 1.0 if s_ref else math.nan
    nominal_ok = bool(
        stable
        and abs(out["bandwidth_error"]) <= tol
        and abs(out["overshoot_error_pct_points"]) <= 100.0 * tol  # NaN compares False
        and (not s_ref or out["S_peak_error"] <= tol)
    )
    if nominal_ok or not skip_corners_if_failing:
        unstable = [
            label
            for label, gc in corner_plants
            if not is_stable(sampled_loop(gc, k_disc, dt, delay_samples, zoh.get(label))["T"])
        ]
        out["corners_unstable"] = unstable
        out["corners_stable"] = not unstable
    else:  # already failing: the corners would not change the verdict
        out["corners_unstable"] = None
        out["corners_stable"] = None
    out["passes"] = bool(nominal_ok and out["corners_stable"])
    return out


def implementation_table(
    g: control.LTI,
    k_cont: control.LTI,
    reference: dict,
    rates: Sequence[float] = CONTROL_RATES_HZ,
    orders: Sequence[int] | None = None,
    corner_plants: Sequence[tuple[str, control.LTI]] = (),
    delay_samples: int = 1,
    method: str = DISCRETISATION_METHOD,
) -> dict[str, Any]:
    """:func:`implementation_check` for every (order, rate); minimum order and rate that pass.

    Returns ``{"rows": [...], "min_order": r or None, "min_rate_hz": f or None,
    "min_order_at_rate": {rate: r or None}}``; the minimum rate is over all orders.
    """
    k_cont = control.ss(k_cont)
    orders = orders or list(range(1, k_cont.nstates + 1))
    rows = []
    min_order_at: dict[float, int | None] = {}
    reduced = {r: reduce_controller(k_cont, r) for r in orders}
    for rate in rates:
        min_order_at[rate] = None
        zoh: dict[str | None, control.StateSpace] = {
            label: control.c2d(control.ss(gc), 1.0 / rate, "zoh") for label, gc in corner_plants
        }
        zoh[None] = control.c2d(control.ss(g), 1.0 / rate, "zoh")
        for r in orders:
            kd = discretize(reduced[r], 1.0 / rate, method)
            row = implementation_check(
                g, kd, 1.0 / rate, reference, corner_plants, delay_samples, _zoh=zoh, skip_corners_if_failing=True
            )
            row["order"] = r
            rows.append(row)
            if row["passes"] and min_order_at[rate] is None:
                min_order_at[rate] = r
    passing = [row for row in rows if row["passes"]]
    return {
        "rows": rows,
        "min_order": min((row["order"] for row in passing), default=None),
        "min_rate_hz": min((row["rate_hz"] for row in passing), default=None),
        "min_order_at_rate": min_order_at,
    }


def violation(check: dict, tol: float = TOLERANCE) -> float:
    """How far a sampled-data check misses its tolerances (largest error / tolerance; inf if unstable)."""
    if not check.get("stable"):
        return math.inf
    errs = [
        abs(check.get("bandwidth_error", math.nan)) / tol,
        abs(check.get("overshoot_error_pct_points", math.nan)) / (100 * tol),
        max(check.get("S_peak_error", 0.0), 0.0) / tol,
    ]
    errs = [e if math.isfinite(e) else math.inf for e in errs]
    return max(errs)


def _rel(a: float, b: float) -> float:
    """|a / b - 1|; 0 for two infinities or two zeros, inf for a non-zero a over b = 0."""
    if math.isinf(a) and math.isinf(b):
        return 0.0
    if b == 0:
        return 0.0 if a == 0 else math.inf
    return abs(a / b - 1.0)


def impedance_sampled_passes(ref: dict, got: dict, tol: float = TOLERANCE) -> bool:
    """Sampled-data impedance loop within tolerance of the continuous one.

    Stable; x_ref -> x_l bandwidth and Z-fit frequency within ``tol`` (relative); overshoot within
    ``100 tol`` percentage points; peak input sensitivity ||S||inf at most ``tol`` above.
    """
    if not got["stable"] or not ref["stable"]:
        return False
    return (
        _rel(got["bandwidth_rad_s"], ref["bandwidth_rad_s"]) <= tol
        and _rel(got["z_fit_rad_s"], ref["z_fit_rad_s"]) <= tol
        and abs(got["overshoot_pct"] - ref["overshoot_pct"]) <= 100 * tol
        and got["hinf_norm_S"] <= ref["hinf_norm_S"] * (1.0 + tol)
    )


def impedance_violation(ref: dict, got: dict, tol: float = TOLERANCE) -> float:
    """How far a sampled impedance loop misses :func:`impedance_sampled_passes` (largest error / tolerance)."""
    if not got.get("stable") or not ref.get("stable"):
        return math.inf
    errs = [
        _rel(got["bandwidth_rad_s"], ref["bandwidth_rad_s"]) / tol,
        _rel(got["z_fit_rad_s"], ref["z_fit_rad_s"]) / tol,
        abs(got["overshoot_pct"] - ref["overshoot_pct"]) / (100 * tol),
        max(got["hinf_norm_S"] / ref["hinf_norm_S"] - 1.0, 0.0) / tol,
    ]
    return max(e if math.isfinite(e) else math.inf for e in errs)
