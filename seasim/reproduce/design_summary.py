"""The design summary that ``seasim reproduce`` prints and stores: both designs of a weight set,
flattened to the scalars of ``metrics.json``, with Figures 5 and 7.

It lives here, not in :mod:`seasim.design`, because only the reproduction uses it: the design
package makes and judges controllers (:func:`~seasim.design.design_force`,
:mod:`seasim.design.evaluation`); this module picks the numbers the paper's tables show.
"""

from __future__ import annotations

import functools

from ..design.pipeline import DESIGN_RATE_HZ, design_force, design_impedance
from ..design.plots import write_plots
from ..params import PAPER_SEA, SEAParams
from ..rig.robust_check import robust_report
from ..sweep.engine import run_many

__all__ = ["FORCE_SUMMARY_KEYS", "IMPEDANCE_SUMMARY_KEYS", "design_report_for_reproduce", "mu_verdict"]

FORCE_SUMMARY_KEYS = (
    "gamma",
    "gamma_mixsyn",
    "order",
    "order_reduced",
    "rate_hz",
    "hinf_norm_S",
    "hinf_norm_KS",
    "weights_met",
    "bandwidth_rad_s",
    "gain_margin_db",
    "phase_margin_deg",
    "overshoot_pct",
    "rise_time_s",
    "disturbance_peak_N",
    "corners_all_stable",
)
IMPEDANCE_SUMMARY_KEYS = (
    "gamma",
    "order",
    "order_reduced",
    "rate_hz",
    "hinf_norm_S",
    "hinf_norm_KS",
    "weights_met",
    "bandwidth_rad_s",
    "gain_margin_db",
    "phase_margin_deg",
    "z_fit_rad_s",
    "corners_stable",
)


def mu_verdict(r: dict) -> bool:
    """Robust stability over the box, decided by mu plus its MuJoCo cross-checks.

    Holds iff the nominal loop is stable, the mu upper bound guarantees the whole box
    (``km_lower >= 1``), MuJoCo confirms the margin (unstable just past the destabilising set,
    stable just inside; vacuous if the search found none) and the Monte Carlo has no unstable run.
    """
    ph = r.get("physics") or {}
    margin_ok = ph.get("margin", {}).get("passes", not ph.get("margin", {}).get("ran", False))
    mc = ph.get("monte_carlo", {})
    return bool(r["nominal_stable"] and r["km_lower"] >= 1.0 and margin_ok and mc.get("passes", False))


def _mu_summary(r: dict) -> dict:
    keys = (
        "mu_rs_upper",
        "mu_rs_upper_complex",
        "mu_rs_lower",
        "km_lower",
        "km_upper",
        "mu_rp_upper",
        "worst_params",
        "nominal_stable",
    )
    out = {k: r.get(k) for k in keys}
    ph = r.get("physics") or {}
    out["margin_crosscheck_passes"] = ph.get("margin", {}).get("passes")
    mc = ph.get("monte_carlo", {})
    out["monte_carlo"] = {k: mc.get(k) for k in ("n", "unstable_runs", "passes", "reason")}
    out["robust_stability"] = mu_verdict(r)
    return out


def design_report_for_reproduce(
    weights: str,
    rate_hz=DESIGN_RATE_HZ,
    figures_dir=None,
    params: SEAParams = PAPER_SEA,
    mc_n: int = 1000,
    n_omega: int = 40,
) -> tuple[dict, list]:
    """Force and impedance designs of weight set ``weights`` for ``seasim reproduce``.

    Returns ``(summary, paths)``: ``summary`` has flat ``force_*``, ``pid_*`` and ``impedance_*``
    scalars (the keys of :data:`FORCE_SUMMARY_KEYS` / :data:`IMPEDANCE_SUMMARY_KEYS`), the minimum
    order and rate of each, the design's verdicts on the paper's claims, and the two full reports
    (``force_report``, ``impedance_report``); ``paths`` are Figures 5 and 7 of both designs (PNG in
    ``figures_dir``, none if it is None).
    """
    f = design_force(params, weights, rate_hz)
    i = design_impedance(params, weights, rate_hz)
    rf, ri = f.report, i.report
    out = {f"force_{k}": rf.get(k) for k in FORCE_SUMMARY_KEYS}
    out.update({f"pid_{k}": rf["pid"].get(k) for k in FORCE_SUMMARY_KEYS if k in rf["pid"]})
    out.update(
        {"force_min_order": rf["implementation"]["min_order"], "force_min_rate_hz": rf["implementation"]["min_rate_hz"]}
    )
    out.update({f"impedance_{k}": ri.get(k) for k in IMPEDANCE_SUMMARY_KEYS})
    out.update(
        {
            "impedance_min_order": ri["implementation"]["min_order"],
            "impedance_min_rate_hz": ri["implementation"]["min_rate_hz"],
        }
    )
    for name, c in list(rf["paper_claims"].items()) + list(ri["paper_claims"].items()):
        out[f"claim_{name}"] = c["holds"]
    # robust stability is decided by mu (+ MuJoCo cross-checks), not by the corners (issue 15)
    mapper = functools.partial(run_many, progress=False)
    mu_f = robust_report(f, mc_n=mc_n, map_fn=mapper, n_omega=n_omega)
    mu_i = robust_report(i, mc_n=mc_n, map_fn=mapper, n_omega=n_omega)
    out["force_mu"], out["impedance_mu"] = _mu_summary(mu_f), _mu_summary(mu_i)
    out["claim_robust_stability_corners"] = out.get("claim_robust_stability")
    out["claim_robust_stability"] = out["impedance_mu"]["robust_stability"]
    out["claim_force_robust_stability"] = out["force_mu"]["robust_stability"]
    out["force_report"] = rf
    out["impedance_report"] = ri
    paths = [] if figures_dir is None else write_plots(f, figures_dir) + write_plots(i, figures_dir)
    return out, paths
