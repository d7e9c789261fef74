"""``seasim size``: can this SEA walk the exo_gait reference, and if not, what SEA would?

The load is exo_walk's by default (its body-weight support, :data:`~seasim.sizing.DEFAULT_BWS`, with
the stance load on the feet); ``--bws 1`` is exo_gait's air-stepping (fully supported).

Per joint: the required motor force, nut speed, power and RMS force by inverse dynamics through
r(q) (:mod:`seasim.sizing.requirement`), the margins against the SEA's drive
(:mod:`seasim.sizing.margins`), a figure of the requirement against the envelopes, and the
smallest change that makes the SEA feasible (:mod:`seasim.sizing.proposal`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..drive.params_file import write_sea_file
from ..drive.presets import resolve_sea
from ..errors import check
from ..sizing import DEFAULT_BWS, MARGINS, GaitCase, assess, joint_demand, load_description, propose
from ..sizing.figure import envelope_figure

__all__ = ["register", "size_report"]


def register(sub) -> None:
    parser = sub.add_parser("size", help="size the SEAs for a gait: required force, speed, RMS force and margins")
    parser.add_argument("--sea", default="paper", help="SEA preset (paper, gait) or an SEA parameter file (.toml)")
    parser.add_argument("--mass", type=float, default=75.0, help="body mass of the wearer, kg (default 75)")
    parser.add_argument("--height", type=float, default=1.75, help="body height of the wearer, m (default 1.75)")
    parser.add_argument(
        "--bws",
        type=float,
        default=DEFAULT_BWS,
        help=f"body-weight support f in [0, 1], the fraction of the body weight the frame carries; the stance "
        f"feet carry the rest (default {DEFAULT_BWS:g}: exo_walk's walk; 1: fully supported, exo_gait's "
        "air-stepping, no stance load)",
    )
    parser.add_argument("--period", type=float, default=1.6, help="gait cycle period, s (default 1.6)")
    parser.add_argument(
        "--cadence", type=float, default=None, help="cadence, steps/min (sets --period = 120 / cadence)"
    )
    parser.add_argument("--rate", type=float, default=1000.0, help="sample rate of the requirement, Hz (default 1000)")
    parser.add_argument(
        "--target-margin",
        type=float,
        default=1.1,
        help="margin the proposed change must reach on every check (default 1.1)",
    )
    parser.add_argument("--no-propose", action="store_true", help="skip the search for a feasible change")
    parser.add_argument("--out", default="out/size", help="folder for the figure and the proposed SEA file")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.set_defaults(func=_handler)


def size_report(
    sea_text: str = "paper",
    case: GaitCase = GaitCase(),  # noqa: B008 (frozen)
    target: float = 1.1,
    do_propose: bool = True,
    out=None,
) -> dict:
    """The sizing report (the ``--json`` object); writes the figure (and proposed SEA file) under ``out``."""
    label, sea, drive = resolve_sea(sea_text)
    demand = joint_demand(case)
    a = assess(demand, sea, drive)
    rep = {
        "sea": label,
        "feasible": a["feasible"],
        "bws": case.body_weight_support,
        "load": load_description(case.body_weight_support),
        "gait": {
            "person_mass_kg": case.person_mass_kg,
            "person_height_m": case.person_height_m,
            "body_weight_support": case.body_weight_support,
            "period_s": case.period_s,
            "cadence_steps_per_min": case.cadence_steps_per_min,
            "reference": "CPG (synthetic, seasim.exo.control.gait)",
        },
        "drive": {
            "motor": drive.motor,
            "controller": drive.controller,
            "mode": drive.mode,
            "lead_mm": 1e3 * drive.lead_m,
            "supply_voltage_V": drive.supply_voltage_V,
            "peak_force_N": drive.peak_force_N,
            "no_load_speed_m_s": drive.no_load_speed_m_s,
            "continuous_current_A": drive.continuous_limit_A,
            "k_s_N_per_m": sea.k_s,
        },
        "worst_margin": a["worst_margin"],
        "joints": a["joints"],
    }
    failing = [f"{n}: {msg}" for n, j in a["joints"].items() for msg in j["failed"]]
    rep["failed"] = failing
    rep["below_target"] = sorted({m for m, v in a["worst_margin"].items() if v < target})
    if out is not None:
        out = Path(out)
        rep["figure"] = envelope_figure(
            demand,
            sea,
            drive,
            a,
            out / "size_envelopes.png",
            f"seasim size --sea {label}: {drive.motor}, lead {1e3 * drive.lead_m:g} mm, "
            f"{drive.mode} mode, U = {drive.supply_voltage_V:g} V, K_s = {sea.k_s / 1e3:g} kN/m",
        )
    if do_propose and (not a["feasible"] or rep["below_target"]):
        p = propose(demand, sea, drive, target)
        s, d = p.pop("_objects")
        if out is not None:
            p["sea_file"] = str(
                write_sea_file(
                    out / "proposed_sea.toml", s, d, f"seasim size --sea {label}: proposed change {p['change']}"
                )
            )
        rep["proposal"] = p
    return rep


def _finite(x):
    """``x`` with every non-finite float as None (strict JSON: a margin whose data-sheet figure is not
    known is not checked and prints as null)."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return None if isinstance(x, float) and not math.isfinite(x) else x


def _handler(args) -> int:
    period = args.period
    if args.cadence is not None:
        check(
            math.isfinite(args.cadence) and 12 <= args.cadence <= 300,
            "--cadence",
            args.cadence,
            "steps per minute in [12, 300]",
        )
        period = 120.0 / args.cadence
    check(
        math.isfinite(args.target_margin) and args.target_margin > 0,
        "--target-margin",
        args.target_margin,
        "a number > 0",
    )
    case = GaitCase(args.mass, args.height, args.bws, period, args.rate).validate()
    rep = size_report(args.sea, case, args.target_margin, not args.no_propose, args.out)
    if args.json:
        print(json.dumps(_finite(rep), indent=2, allow_nan=False))
        return 0
    print(
        f"seasim size --sea {rep['sea']}: {'FEASIBLE' if rep['feasible'] else 'NOT FEASIBLE'} for the gait"
        f", {rep['load']} (period {case.period_s:g} s, {case.person_mass_kg:g} kg, {case.person_height_m:g} m)"
    )
    print(
        f"  {'joint':8s} {'F_peak N':>9s} {'v_peak m/s':>10s} {'F_rms N':>8s} "
        + " ".join(f"{m.removesuffix('_margin'):>9s}" for m in MARGINS)
    )
    for n, j in rep["joints"].items():
        print(
            f"  {n:8s} {j['required_peak_force_N']:9.0f} {j['required_peak_speed_m_s']:10.3f} "
            f"{j['required_rms_force_N']:8.0f} "
            + " ".join(f"{j[m]:9.2f}" if math.isfinite(j[m]) else f"{'-':>9s}" for m in MARGINS)
        )
    if any(not math.isfinite(j[m]) for j in rep["joints"].values() for m in MARGINS):
        print("  -: not checked (the motor data sheet's figure was not found)")
    for msg in rep["failed"]:
        print(f"  fails: {msg}")
    if rep.get("below_target"):
        print(f"  below the target margin {args.target_margin:g}: {', '.join(rep['below_target'])}")
    if "proposal" in rep:
        p = rep["proposal"]
        state = "smallest feasible change" if p["found"] else "no change reaches the target; best found"
        print(
            f"  {state}: {p['change']} -> worst margin {p['worst_margin']:.2f}"
            + (f" (SEA file {p['sea_file']})" if "sea_file" in p else "")
        )
    if "figure" in rep:
        print(f"  figure: {rep['figure']}")
    return 0
