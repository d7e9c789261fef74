"""``design_force/design_impedance(weights="robust")``: the robust laws as :class:`ControllerDesign` objects."""

from __future__ import annotations

import dataclasses

import control

from ...params import PAPER_SEA, SEAParams
from ..analysis import hinf_norm
from ..controller import ControllerDesign
from ..impedance import IMPEDANCE_SPECS
from ..implement import check_rate
from ..plant import paper_augmented_plant
from ..weights import Weights, weight_set
from .report import robust_force_report, robust_impedance_report
from .synthesis import (
    ROBUST_FORCE_GAINS,
    ROBUST_IMPEDANCE_GAINS,
    TwoDofGains,
    force_2dof,
    force_2dof_runtime,
    impedance_cascade,
)

__all__ = ["design_robust_force", "design_robust_impedance"]


def design_robust_force(
    params: SEAParams = PAPER_SEA,
    weights: str | Weights | None = None,
    rate_hz: float = 10000,
    gains: TwoDofGains | None = None,
    analyse: bool = True,
) -> ControllerDesign:
    """The 2-DOF multi-model force law at ``rate_hz``.

    ``k_full``/``k_reduced`` hold the feedback part K_y (on the error, as for the other designs),
    ``k_discrete`` its Tustin form; ``runtime`` is the full 2-DOF law (F_ref, F_l) -> F_m. ``gamma``
    is ||T_zw||inf of the eq. 7 plant with the ``robust`` weights closed with K_y (nominal plant).
    """
    p = params.validate()
    w = weight_set(weights or "robust", "force")
    g = (gains or ROBUST_FORCE_GAINS).validate()
    dt = 1.0 / check_rate(rate_hz)
    _kr, ky = force_2dof(g)
    k = control.ss(ky)
    gamma = hinf_norm(paper_augmented_plant(p, w).lft(-k, 1, 1))
    d = ControllerDesign(
        kind="force",
        params=p,
        weights=w,
        rate_hz=float(1.0 / dt),
        gamma=gamma,
        k_full=k,
        k_reduced=k,
        k_discrete=control.c2d(k, dt, "tustin"),
        runtime=force_2dof_runtime(g, dt),
        spec=None,
        synthesis={
            "plant": "eq. 5, nominal + 8 corners (multi-model)",
            "method": "fixed-structure multi-model optimisation (seasim.design.robust.synthesis)",
            "structure": "2-DOF: u = (b k_p + k_i/s) F_ref - (k_p + k_i/s + k_d s/(tau_d s+1)) F_l",
            "gains": g.to_dict(),
            "discretisation": "tustin",
            "reduction": "none",
            "order_passes_sampled_check": None,
            "delay_samples": 1,
        },
    )
    if analyse:
        d = dataclasses.replace(d, report=robust_force_report(d))
    return d


def design_robust_impedance(
    params: SEAParams = PAPER_SEA,
    weights: str | Weights | None = None,
    rate_hz: float = 10000,
    gains: TwoDofGains | None = None,
    analyse: bool = True,
) -> ControllerDesign:
    """The impedance cascade (Z^-1 outer filter, 2-DOF force law inside) at ``rate_hz``."""
    p = params.validate()
    w = weight_set(weights or "robust", "impedance")
    spec = IMPEDANCE_SPECS["robust"]
    g = (gains or ROBUST_IMPEDANCE_GAINS).validate()
    dt = 1.0 / check_rate(rate_hz)
    kc = impedance_cascade(spec, g)
    d = ControllerDesign(
        kind="impedance",
        params=p,
        weights=w,
        rate_hz=float(1.0 / dt),
        gamma=float("nan"),
        k_full=kc,
        k_reduced=kc,
        k_discrete=impedance_cascade(spec, g, dt),
        runtime=impedance_cascade(spec, g, dt),
        spec=spec,
        synthesis={
            "plant": "free-load plant, 0-20 kg, 0-2 K_v, +-50 % box (multi-model)",
            "method": "fixed-structure multi-model optimisation (seasim.design.robust.synthesis)",
            "structure": "cascade: F_ref = sigma (B_v s + K_v)/(tau_d s + 1) (x_l - x_ref), 2-DOF force law inside",
            "gains": g.to_dict(),
            "discretisation": "tustin",
            "reduction": "none",
            "order_passes_sampled_check": None,
            "delay_samples": 1,
        },
    )
    if analyse:
        d = dataclasses.replace(d, report=robust_impedance_report(d))
    return d
