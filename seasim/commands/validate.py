"""``seasim validate [--json]``: the bench's physics against the paper's eq. 5."""

from __future__ import annotations

import json

from ..drive.presets import resolve_sea
from ..rig.model import DEFAULT_TIMESTEP, INTEGRATORS, RigOptions
from ..rig.validate import measure_frf

__all__ = ["register", "LIMITS"]

LIMITS = {"frf_max_err_db": 0.5, "frf_max_err_deg": 3.0, "param_rel_err": 0.01}
"""Acceptance limits at the default timestep, up to 500 rad/s (issue: physics proven against theory)."""


def register(sub) -> None:
    parser = sub.add_parser("validate", help="measure F_l/F_m in simulation and compare with eq. 5")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--integrator", choices=INTEGRATORS, default="implicitfast")
    parser.add_argument("--timestep", type=float, default=DEFAULT_TIMESTEP, help="physics timestep, s")
    parser.add_argument("--sea", default="paper", help="SEA preset (paper, gait) or an SEA parameter file (.toml)")
    parser.add_argument(
        "--sea-params",
        default=None,
        metavar="FILE.toml",
        help="SEA parameter file (every SEAParams and drive field; see examples/sea/paper.toml)",
    )
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    import math

    from ..errors import check

    check(
        math.isfinite(args.timestep) and 1e-6 <= args.timestep <= 2e-3,
        "--timestep",
        args.timestep,
        "a number of seconds in [1e-6, 2e-3]",
    )
    label, p, _ = resolve_sea(args.sea, args.sea_params)
    r = measure_frf(p, RigOptions(timestep=args.timestep, integrator=args.integrator))
    report = r.summary()
    report["sea"] = label
    rel = {
        "m": r.m_identified_kg / p.m_m - 1,
        "b": r.b_identified_Ns_per_m / p.b_m - 1,
        "k": r.k_identified_N_per_m / p.k_s - 1,
    }
    passed = (
        r.frf_max_err_db <= LIMITS["frf_max_err_db"]
        and r.frf_max_err_deg <= LIMITS["frf_max_err_deg"]
        and all(abs(v) <= LIMITS["param_rel_err"] for v in rel.values())
    )
    report["param_rel_err"] = rel
    report["limits"] = LIMITS
    report["passed"] = passed
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"SEA {label}: m_m = {p.m_m:.4g} kg, K_s = {p.k_s:.4g} N/m, b_m = {p.b_m:.4g} N s/m")
        print(
            f"F_l/F_m against eq. 5, {len(r.w_rad_s)} frequencies {r.w_rad_s[0]:g}-{r.w_rad_s[-1]:g} rad/s "
            f"({r.integrator}, dt = {r.timestep_s:g} s)"
        )
        print(
            f"  max error up to {r.err_band_rad_s:g} rad/s: {r.frf_max_err_db:.4f} dB, {r.frf_max_err_deg:.3f} deg "
            f"(limits {LIMITS['frf_max_err_db']} dB, {LIMITS['frf_max_err_deg']} deg)"
        )
        print(
            f"  max error up to {r.w_rad_s[-1]:g} rad/s: {r.frf_max_err_db_all:.4f} dB, {r.frf_max_err_deg_all:.3f} deg"
        )
        print(
            f"  identified m = {r.m_identified_kg:.3f} kg ({100 * rel['m']:+.3f} %), "
            f"b = {r.b_identified_Ns_per_m:.1f} N s/m ({100 * rel['b']:+.3f} %), "
            f"k = {r.k_identified_N_per_m:.1f} N/m ({100 * rel['k']:+.3f} %)"
        )
        print("  PASSED" if passed else "  FAILED")
    return 0 if passed else 1
