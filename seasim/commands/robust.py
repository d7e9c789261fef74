"""``seasim robust analyse force|impedance``: mu analysis of a design over the uncertain SEA.

Options: ``--weights W`` (design that weight set at ``--rate``) or ``--controller FILE`` (a
controller file of ``seasim design --out``), ``--uncertainty P`` (+-P % on m_m, b_m, K_s; default
50), ``--mc N`` (Monte Carlo plants in MuJoCo when km >= 1; default 1000, 0 skips),
``--no-physics`` (skip both MuJoCo cross-checks), ``--workers N``, ``--json``.
"""

from __future__ import annotations

import functools
import json

__all__ = ["register", "run"]


def register(sub) -> None:
    """Add the ``robust`` subcommand (with its ``analyse`` action) to the CLI's subparsers."""
    from ..design.pipeline import DESIGN_RATE_HZ

    p = sub.add_parser(
        "robust",
        help="mu analysis of a force or impedance design over the uncertain SEA",
        description="Structured singular value (mu) bounds for robust stability and "
        "performance over +-P % in m_m, b_m, K_s (impedance: also 0-20 kg loads "
        "and 0-2 K_v environments), the stability margin km, the destabilising "
        "parameters, and MuJoCo cross-checks of both.",
    )
    acts = p.add_subparsers(dest="action", metavar="ACTION", parser_class=sub._parser_class)
    acts.required = True
    a = acts.add_parser("analyse", help="mu analysis of one design")
    a.add_argument("kind", choices=("force", "impedance"), help="controller kind")
    src = a.add_mutually_exclusive_group()
    src.add_argument("--weights", default=None, help="weight set to design (default: tuned)")
    src.add_argument("--controller", default=None, metavar="FILE", help="controller file (seasim design --out)")
    a.add_argument("--uncertainty", type=float, default=50.0, metavar="P", help="+-P %% on m_m, b_m, K_s (default 50)")
    a.add_argument(
        "--rate",
        type=int,
        default=DESIGN_RATE_HZ,
        metavar="HZ",
        help=f"control rate of a designed controller, dividing 10000 (default {DESIGN_RATE_HZ})",
    )
    a.add_argument("--mc", type=int, default=1000, metavar="N", help="Monte Carlo plants in MuJoCo (default 1000)")
    a.add_argument("--no-physics", action="store_true", help="skip the MuJoCo cross-checks")
    a.add_argument("--workers", type=int, default=None, metavar="N", help="processes for the Monte Carlo")
    a.add_argument(
        "--omega",
        type=int,
        default=40,
        metavar="N",
        help="log-spaced frequencies up to Nyquist for the mu bounds (default 40; the peak is refined)",
    )
    a.add_argument("--json", action="store_true", help="print the analysis as JSON")
    a.set_defaults(func=run)
    c = acts.add_parser("check", help="the issue's targets in MuJoCo: corners and Monte Carlo plants")
    c.add_argument("kind", choices=("force", "impedance"), help="controller kind")
    c.add_argument("--weights", default="robust", help="weight set to design (default: robust)")
    c.add_argument("--mc", type=int, default=200, metavar="N", help="Monte Carlo plants (default 200)")
    c.add_argument("--workers", type=int, default=None, metavar="N", help="processes for the runs")
    c.add_argument("--json", action="store_true", help="print the result as JSON")
    c.set_defaults(func=run_check)


def _design(args):
    from ..design.ctrlfile import load_controller
    from ..design.implement import check_rate
    from ..design.pipeline import design
    from ..errors import check
    from ..params import PAPER_SEA

    if args.controller:
        d = load_controller(args.controller)
        check(
            d.kind == args.kind, "--controller", args.controller, f"a {args.kind} controller file (it holds {d.kind})"
        )
        return d
    check_rate(args.rate, "--rate")
    return design(args.kind, PAPER_SEA, args.weights or "tuned", args.rate, analyse=False)


def _fmt(x):
    return "inf" if x is None else f"{x:.4g}"


def summary(r: dict) -> str:
    """Human-readable lines of an analysis (the JSON has everything)."""
    c = r["controller"]
    wp = r.get("worst_params") or {}
    lines = [
        f"{c['kind']} controller '{c['weights']}' at {c['rate_hz']:g} Hz, +-{r['uncertainty_pct']:g} % box:",
        f"  robust stability: mu upper {_fmt(r['mu_rs_upper'])} (complex, dkpy: "
        f"{_fmt(r.get('mu_rs_upper_complex'))}), lower {_fmt(r['mu_rs_lower'])}",
        f"  margin km: guaranteed {_fmt(r['km_lower'])}, destabilising at {_fmt(r['km_upper'])} times the box"
        + (f" ({_fmt(wp.get('frequency_rad_s'))} rad/s)" if wp else ""),
        f"  robust performance: mu upper {_fmt(r.get('mu_rp_upper'))} (nominal {_fmt(r.get('nominal_performance'))})",
    ]
    if wp:
        lines.append(
            "  worst parameters: " + ", ".join(f"{k} = {v['value']:.4g} {v['unit']}" for k, v in wp["values"].items())
        )
    ph = r.get("physics")
    if ph:
        m = ph["margin"]
        if m.get("ran"):
            lines.append(
                f"  MuJoCo at 0.97 / 1.03 of the margin: growth {_fmt(m['inside']['growth_per_s'])} / "
                f"{_fmt(m['outside']['growth_per_s'])} 1/s (LTI {_fmt(m['inside']['predicted_growth_per_s'])} / "
                f"{_fmt(m['outside']['predicted_growth_per_s'])}): {'passes' if m['passes'] else 'FAILS'}"
            )
        mc = ph["monte_carlo"]
        if mc.get("n"):
            lines.append(
                f"  MuJoCo Monte Carlo: {mc['unstable_runs']} unstable of {mc['n']} plants "
                f"({'passes' if mc['passes'] else 'FAILS'})"
            )
        else:
            lines.append(f"  MuJoCo Monte Carlo: not run ({mc.get('reason')})")
    return "\n".join(lines)


def run(args) -> int:
    """Handler: analyse, print. Returns the exit code."""
    from ..design.evaluation import clean
    from ..design.robust.uncertainty import check_pct
    from ..errors import check
    from ..rig.robust_check import robust_report
    from ..sweep.engine import run_many

    pct = check_pct(args.uncertainty, "--uncertainty")
    check(args.mc >= 0, "--mc", args.mc, "a number of plants >= 0")
    check(4 <= args.omega <= 2000, "--omega", args.omega, "a number of frequencies 4 <= N <= 2000")
    d = _design(args)
    mapper = functools.partial(run_many, workers=args.workers, progress=False)
    r = robust_report(d, pct, physics=not args.no_physics, mc_n=args.mc, map_fn=mapper, n_omega=args.omega)
    if args.json:
        print(json.dumps(clean(r), indent=2, allow_nan=False))
    else:
        print(summary(r))
    return 0


def run_check(args) -> int:
    """Handler of ``robust check``: the MuJoCo target checks of :mod:`seasim.rig.robust_targets`."""
    from ..design.evaluation import clean
    from ..design.pipeline import design
    from ..design.robust.analyse import uncertain_plant_for
    from ..design.weights import WEIGHT_SETS
    from ..errors import check
    from ..params import PAPER_SEA
    from ..rig.robust_targets import force_targets_mujoco, impedance_targets_mujoco
    from ..sweep.engine import run_many

    check(args.weights in WEIGHT_SETS, "--weights", args.weights, "one of " + ", ".join(WEIGHT_SETS))
    check(args.mc >= 0, "--mc", args.mc, "a number of plants >= 0")
    d = design(args.kind, PAPER_SEA, args.weights)
    mapper = functools.partial(run_many, workers=args.workers, progress=False)
    if args.kind == "force":
        r = force_targets_mujoco(d, args.mc, map_fn=mapper)
        lines = [
            f"force '{args.weights}' on {r['n_plants']} plants (nominal, 8 corners, {args.mc} Monte Carlo), MuJoCo:",
            f"  worst overshoot {r['worst_overshoot_pct']:.3g} % (PID {r['pid_worst_overshoot_pct']:.3g} %): "
            f"{'met' if r['overshoot_target_met'] else 'NOT met'} (<= 10 %)",
            f"  rise faster than the PID on {r['rise_faster_than_pid'][0]}/{r['rise_faster_than_pid'][1]} plants",
            f"  -3 dB bandwidth above the PID's (LTI) on {r['bandwidth_above_pid'][0]}/{r['bandwidth_above_pid'][1]}",
            f"  disturbance peak below the PID's (LTI) at {r['disturbance_peak_below_pid_corners'][0]}/9 "
            "nominal + corners",
        ]
    else:
        r = impedance_targets_mujoco(
            d, uncertain_plant_for("impedance", d.params, 50.0, d.spec), args.mc, map_fn=mapper
        )
        lines = [
            f"impedance '{args.weights}' on {r['n_plants']} plants (8 corners, 5 loads, 2 K_v, {args.mc} Monte Carlo), "
            f"MuJoCo: {len(r['unstable'])} unstable" + (f" ({', '.join(r['unstable'][:8])})" if r["unstable"] else ""),
            f"  Z followed within 3 dB / 30 deg up to {r['z_fit_rad_s']} rad/s (nominal, LTI)",
        ]
    if args.json:
        print(json.dumps(clean(r), indent=2, allow_nan=False))
    else:
        print("\n".join(lines))
    return 0
