"""mu analysis of a designed controller over the uncertain SEA (``seasim robust analyse``).

For the runtime controller of a design (force or impedance) and the LFT plant of
:mod:`~seasim.design.robust.uncertainty`:

- robust stability (RS): mu of N = F_l(M, K_eff) over the real blocks of Delta, upper bounds
  (:func:`~seasim.design.robust.mu.mixed_upper`, and dkpy's complex bound) on a frequency grid
  up to Nyquist, refined around the peak and at the lower bound's frequency;
  ``km_lower = 1 / max mu_upper`` is the guaranteed multiple of the box;
- the real-parametric lower bound (:func:`~seasim.design.robust.margin.lower_bound_search`):
  ``km_upper`` = the smallest destabilising multiple found, ``mu_rs_lower = 1 / km_upper``, and
  ``worst_params`` (the parameter values there, with the frequency where the loop goes unstable);
- robust performance (RP): the same with the design's weights as a complex 2x2 performance
  block (inputs [w_1, r], outputs [W_e e, W_u u], the structure of eq. 7); RP holds iff
  ``mu_rp_upper < 1`` (sufficient).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import control
import numpy as np

from ...params import PAPER_SEA, SEAParams
from ..blas import single_threaded
from .loop import controller_parts, frequency_grid, rp_matrix, rs_matrix
from .margin import lower_bound_search
from .mu import complex_upper, mixed_upper_curve
from .uncertainty import DEFAULT_PCT, UncertainPlant, force_uncertain_plant, impedance_uncertain_plant

if TYPE_CHECKING:
    from ..impedance import ImpedanceSpec
    from ..weights import Weights

__all__ = ["uncertain_plant_for", "robust_analysis"]


def uncertain_plant_for(
    kind: str, params: SEAParams = PAPER_SEA, pct: float = DEFAULT_PCT, spec: ImpedanceSpec | None = None
) -> UncertainPlant:
    """The LFT plant of ``kind`` (impedance: loads 0-20 kg, k_e in [0, 2 K_v] of ``spec``)."""
    if kind == "force":
        return force_uncertain_plant(params, pct)
    kv = 60000.0 if spec is None else spec.k_v
    return impedance_uncertain_plant(params, pct, env_range=(0.0, 2.0 * kv))


def _refine(
    fn: Callable[[float], float], omega: np.ndarray, values: np.ndarray, hi_limit: float
) -> tuple[float, float]:
    """Golden-section refinement of the peak of ``fn`` between the grid neighbours of the maximum."""
    i = int(np.nanargmax(values))
    lo = math.log(omega[max(i - 1, 0)])
    hi = math.log(min(omega[min(i + 1, omega.size - 1)], hi_limit))
    best_w, best = float(omega[i]), float(values[i])
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fn(math.exp(c)), fn(math.exp(d))
    for _ in range(14):
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = fn(math.exp(c))
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = fn(math.exp(d))
    for w, v in ((math.exp(c), fc), (math.exp(d), fd)):
        if v > best:
            best_w, best = w, v
    return best_w, best


@single_threaded
def robust_analysis(
    kind: str,
    runtime: control.StateSpace,
    weights: Weights | None = None,
    spec: ImpedanceSpec | None = None,
    params: SEAParams = PAPER_SEA,
    pct: float = DEFAULT_PCT,
    delay_samples: int = 1,
    n_omega: int = 40,
    with_complex: bool = True,
    n_random: int = 24,
) -> dict[str, Any]:
    """mu analysis of the runtime controller ``runtime`` (see the module doc) as a JSON-ready dict.

    ``weights`` (:class:`~seasim.design.weights.Weights`) enables robust performance; ``spec`` is
    the :class:`~seasim.design.impedance.ImpedanceSpec` of an impedance controller.
    """
    t0 = time.perf_counter()
    up = uncertain_plant_for(kind, params, pct, spec)
    parts = controller_parts(runtime, kind)
    dt = parts["dt"]
    nyq = 0.98 * math.pi / dt
    blocks = [("real", 1)] * up.n_delta
    omega = frequency_grid(dt, n_omega)
    lb = lower_bound_search(up, parts, delay_samples, n_random=n_random)
    if lb["frequency_rad_s"] and 0 < lb["frequency_rad_s"] < nyq:
        omega = np.unique(np.append(omega, lb["frequency_rad_s"]))
    n_rs = rs_matrix(up, parts, omega, delay_samples)
    mu_rs = mixed_upper_curve(n_rs, blocks)

    def rs_at(w: float) -> float:
        return float(mixed_upper_curve(rs_matrix(up, parts, [w], delay_samples), blocks)[0])

    w_peak, mu_peak = _refine(rs_at, omega, mu_rs, nyq)
    alpha = lb["alpha"]
    out: dict[str, Any] = {
        "kind": kind,
        "uncertainty_pct": pct,
        "delay_samples": delay_samples,
        "rate_hz": 1.0 / dt,
        "parameters": [
            {"name": p.name, "nominal": p.nominal, "unit": p.unit, "range_pct": 100 * p.rel} for p in up.params
        ],
        "nominal_stable": lb["nominal_stable"],
        "mu_rs_upper": mu_peak,
        "mu_rs_upper_frequency_rad_s": w_peak,
        "km_lower": (1.0 / mu_peak) if mu_peak > 0 else math.inf,
        "mu_rs_lower": (1.0 / alpha) if alpha > 0 and math.isfinite(alpha) else (0.0 if alpha else math.inf),
        "km_upper": alpha,
        "worst_params": None
        if lb["delta"] is None
        else {
            "delta": lb["delta"],
            "frequency_rad_s": lb["frequency_rad_s"],
            "pole_radius": lb["radius"],
            "values": up.describe(lb["delta"]),
        },
        "lower_bound_rays": lb["rays"],
        "omega_rad_s": omega.tolist(),
        "mu_rs_upper_curve": mu_rs.tolist(),
    }
    if with_complex:
        cu = complex_upper(n_rs, blocks)
        out["mu_rs_upper_complex"] = float(np.nanmax(cu))
        out["mu_rs_upper_complex_source"] = "dkpy SsvLmiBisection (real parameters as complex discs)"
    if weights is not None:
        we, wu = weights.we(), weights.wu()
        n_rp = rp_matrix(up, parts, omega, we, wu, weights.w_d, delay_samples, spec if kind == "impedance" else None)
        rp_blocks = blocks + [("complex", 2)]
        mu_rp = mixed_upper_curve(n_rp, rp_blocks)
        out["mu_rp_upper"] = float(np.max(mu_rp))
        out["mu_rp_upper_frequency_rad_s"] = float(omega[int(np.argmax(mu_rp))])
        out["mu_rp_upper_curve"] = mu_rp.tolist()
        # nominal performance: the H-infinity norm of the performance channel alone
        nperf = n_rp[up.n_delta :, up.n_delta :, :]
        out["nominal_performance"] = float(max(np.linalg.norm(nperf[:, :, i], 2) for i in range(omega.size)))
        out["robust_performance"] = bool(out["mu_rp_upper"] < 1.0)
    out["robust_stability_guaranteed"] = bool(lb["nominal_stable"] and out["km_lower"] >= 1.0)
    out["bounds_consistent"] = bool(out["km_lower"] <= out["km_upper"] * (1 + 1e-3))
    out["seconds"] = time.perf_counter() - t0
    return out
