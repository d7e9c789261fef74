"""The design pipeline: weights -> augmented plant -> synthesis -> reduction -> Tustin -> runtime form.

:func:`design_force` and :func:`design_impedance` return a
:class:`~seasim.design.controller.ControllerDesign`; with ``analyse=True`` (default) they also
attach the full report of :mod:`seasim.design.evaluation` (slower: corners, sampled-data tables,
the PID baseline). The design itself does not need MuJoCo and caches nothing.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import control

from ..errors import check
from ..params import PAPER_SEA, SEAParams
from .analysis import bandwidth, hinf_norm, loop_functions, lti_step_metrics
from .blas import single_threaded
from .controller import ControllerDesign, _force_runtime
from .evaluation import force_report, impedance_report
from .impedance import (
    IMPEDANCE_SPECS,
    ImpedanceSpec,
    impedance_analysis,
    impedance_augmented_plant,
    impedance_controller,
)
from .implement import (
    DISCRETISATION_METHOD,
    PHYSICS_RATE_HZ,
    check_rate,
    discretize,
    impedance_sampled_passes,
    impedance_violation,
    implementation_check,
    reduce_controller,
    violation,
)
from .plant import augw_plant, force_tf, paper_augmented_plant
from .robust.design import design_robust_force, design_robust_impedance
from .synthesis import HinfResult, InfeasibleDesign, synthesize
from .weights import Weights, weight_set

__all__ = ["DESIGN_RATE_HZ", "MAX_GAMMA", "design_force", "design_impedance", "design", "force_controller_from_plant"]

DESIGN_RATE_HZ = PHYSICS_RATE_HZ
"""Default control rate of a design (``seasim design``), Hz: the physics rate; the lowest rate each
design tolerates is in its report. Not the scenarios' default control rate
(:data:`seasim.controllers.laws.SCENARIO_RATE_HZ`, 2 kHz)."""

MAX_GAMMA = 1.0
"""gamma above which the weights are called infeasible (the bounds of eq. 11-12 would not hold)."""

PLANTS = ("paper", "augw")


def force_controller_from_plant(
    p: SEAParams, weights: str | Weights, plant: str = "paper", method: str = "auto"
) -> tuple[control.StateSpace, HinfResult]:
    """Synthesise on eq. 7 (``paper``) or ``augw``; return (K on e = F_ref - F_l, HinfResult).

    The eq. 7 controller is closed as u = K_p (F_l + w_2), so the controller on e is ``-K_p``;
    augw's measured signal is e itself (see :mod:`seasim.design.plant`).
    """
    check(plant in PLANTS, "plant", plant, "one of " + ", ".join(PLANTS))
    w = weight_set(weights, "force")
    aug = paper_augmented_plant(p, w) if plant == "paper" else augw_plant(p, w)
    res = synthesize(aug, 1, 1, method=method)
    k = -res.controller if plant == "paper" else res.controller
    return control.ss(k), res


def _check_gamma(res: HinfResult, weights: Weights, max_gamma: float) -> None:
    if not (res.gamma <= max_gamma):
        raise InfeasibleDesign("weights", weights.name, res.gamma, max_gamma)


@single_threaded
def design_force(
    params: SEAParams = PAPER_SEA,
    weights: str | Weights = "paper",
    rate_hz: float = DESIGN_RATE_HZ,
    order: int | None = None,
    plant: str = "paper",
    method: str = "auto",
    max_gamma: float = MAX_GAMMA,
    delay_samples: int = 1,
    analyse: bool = True,
) -> ControllerDesign:
    """Design the H-infinity force controller.

    Parameters
    ----------
    params : SEAParams
        The SEA (fixed load, eq. 5-6).
    weights : {"paper", "tuned", "robust"} or Weights
        Weight set (:data:`~seasim.design.weights.WEIGHT_SETS`); ``robust`` is the multi-model
        2-DOF law of :mod:`seasim.design.robust` (the other options do not apply to it).
    rate_hz : int
        Control rate; must divide 10 kHz.
    order : int or None
        Order of the implemented controller; None picks the smallest order whose sampled-data
        loop (with ``delay_samples``) passes :func:`~seasim.design.implement.implementation_check`
        (bandwidth, overshoot, ||S||inf within 5 % of the continuous design). If none passes at
        this rate, the order with the smallest violation (:func:`~seasim.design.implement.violation`; within 1 %: the lower
        order) is used and ``synthesis["order_passes_sampled_check"]`` is False.
    plant : {"paper", "augw"}
        Augmented plant for the synthesis: eq. 7 as printed, or python-control's augw.
    max_gamma : float
        Larger gamma raises :class:`~seasim.design.synthesis.InfeasibleDesign` (weights not met).
    analyse : bool
        Attach the design report (corners, implementation table, PID baseline).
    """
    p = params.validate()
    w = weight_set(weights, "force")
    if w.name == "robust":  # multi-model fixed-structure law (docs/robust.md)
        check(order is None, "order", order, "no order for the robust set (a fixed-structure law)")
        return design_robust_force(p, w, rate_hz, analyse=analyse)
    rate = check_rate(rate_hz)
    dt = 1.0 / rate
    k, res = force_controller_from_plant(p, w, plant, method)
    _check_gamma(res, w, max_gamma)
    g = force_tf(p)
    if order is None:
        lf = loop_functions(g, k)
        bw = bandwidth(lf["T"])
        ref = {
            "bandwidth_rad_s": bw,
            "overshoot_pct": lti_step_metrics(lf["T"], bw=bw)["overshoot_pct"],
            "hinf_norm_S": hinf_norm(lf["S"]),
        }
        chosen, passed = None, False
        for r in range(1, k.nstates + 1):
            kd = discretize(reduce_controller(k, r), dt)
            if implementation_check(g, kd, dt, ref, (), delay_samples, skip_corners_if_failing=True)["passes"]:
                chosen, passed = r, True
                break
        if chosen is None:
            checks = {
                r: implementation_check(g, discretize(reduce_controller(k, r), dt), dt, ref, (), delay_samples)
                for r in range(1, k.nstates + 1)
            }
            chosen = _least_violating({r: violation(c) for r, c in checks.items()})
    else:
        chosen, passed = order, None
    k_red = reduce_controller(k, chosen)
    k_d = discretize(k_red, dt)
    d = ControllerDesign(
        kind="force",
        params=p,
        weights=w,
        rate_hz=rate,
        gamma=res.gamma,
        k_full=k,
        k_reduced=k_red,
        k_discrete=k_d,
        runtime=_force_runtime(k_d),
        spec=None,
        synthesis={
            "plant": plant,
            "method": res.method,
            "iterations": res.iterations,
            "discretisation": DISCRETISATION_METHOD,
            "reduction": "balred matchdc",
            "order_passes_sampled_check": passed,
            "delay_samples": delay_samples,
        },
    )
    if analyse:
        d = _with_report(d, force_report(d))
    return d


def _least_violating(v: dict) -> int:
    """Lowest order whose violation is within 1 % of the smallest (a near-tie keeps the fast modes out)."""
    best = min(v.values())
    return min(r for r, x in v.items() if x <= best * 1.01 or x == best)


def _with_report(d: ControllerDesign, report: dict) -> ControllerDesign:
    return dataclasses.replace(d, report=report)


@single_threaded
def design_impedance(
    params: SEAParams = PAPER_SEA,
    weights: str | Weights = "paper",
    rate_hz: float = DESIGN_RATE_HZ,
    order: int | None = None,
    spec: ImpedanceSpec | str | None = None,
    method: str = "auto",
    max_gamma: float = MAX_GAMMA,
    delay_samples: int = 1,
    analyse: bool = True,
) -> ControllerDesign:
    """Design the H-infinity impedance controller (Figure 6) for the free-load SEA.

    ``weights`` names both the weight set and, unless ``spec`` is given, the impedance spec
    (:data:`~seasim.design.impedance.IMPEDANCE_SPECS`: ``paper`` keeps x_ref + Z F_l as printed).
    Other parameters as :func:`design_force`.
    """
    p = params.validate()
    w = weight_set(weights, "impedance")
    if w.name == "robust":  # multi-model cascade (docs/robust.md)
        check(order is None, "order", order, "no order for the robust set (a fixed-structure law)")
        return design_robust_impedance(p, w, rate_hz, analyse=analyse)
    if spec is None:
        spec = IMPEDANCE_SPECS[weights if isinstance(weights, str) else "paper"]
    elif isinstance(spec, str):
        check(spec in IMPEDANCE_SPECS, "spec", spec, "one of " + ", ".join(IMPEDANCE_SPECS))
        spec = IMPEDANCE_SPECS[spec]
    spec.validate()
    rate = check_rate(rate_hz)
    dt = 1.0 / rate
    res = synthesize(impedance_augmented_plant(p, w, spec), 1, 1, method=method)
    _check_gamma(res, w, max_gamma)
    k = control.ss(res.controller)
    if order is None:
        ref = impedance_analysis(p, impedance_controller(k, spec), spec, None, robustness=False, with_margins=False)
        chosen, passed, got_all = None, False, {}
        for r in range(1, k.nstates + 1):
            kd = discretize(reduce_controller(k, r), dt)
            got = impedance_analysis(
                p,
                impedance_controller(kd, spec, dt),
                spec,
                None,
                dt,
                delay_samples,
                robustness=False,
                with_margins=False,
            )
            got_all[r] = got
            if impedance_sampled_passes(ref, got):
                chosen, passed = r, True
                break
        if chosen is None:
            chosen = _least_violating({r: impedance_violation(ref, g2) for r, g2 in got_all.items()})
    else:
        chosen, passed = order, None
    k_red = reduce_controller(k, chosen)
    k_d = discretize(k_red, dt)
    d = ControllerDesign(
        kind="impedance",
        params=p,
        weights=w,
        rate_hz=rate,
        gamma=res.gamma,
        k_full=k,
        k_reduced=k_red,
        k_discrete=k_d,
        runtime=impedance_controller(k_d, spec, dt),
        spec=spec,
        synthesis={
            "plant": "impedance (Figure 6, free load)",
            "method": res.method,
            "iterations": res.iterations,
            "discretisation": DISCRETISATION_METHOD,
            "reduction": "balred matchdc",
            "order_passes_sampled_check": passed,
            "delay_samples": delay_samples,
        },
    )
    if analyse:
        d = _with_report(d, impedance_report(d))
    return d


def design(
    kind: str,
    params: SEAParams = PAPER_SEA,
    weights: str | Weights = "paper",
    rate_hz: float = DESIGN_RATE_HZ,
    **kw: Any,
) -> ControllerDesign:
    """:func:`design_force` or :func:`design_impedance` by ``kind``."""
    check(kind in ("force", "impedance"), "kind", kind, "one of force, impedance")
    f = design_force if kind == "force" else design_impedance
    return f(params, weights, rate_hz, **kw)
