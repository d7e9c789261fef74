"""``seasim design force|impedance``: design an H-infinity controller and print its report.

Options: ``--weights paper|tuned`` (Table 1 literally, or seasim's documented tuned set),
``--rate HZ`` (control rate, must divide 10 kHz), ``--order N`` (implemented order; default the
smallest that keeps the sampled-data loop within 5 %), ``--out FILE`` (controller file, JSON),
``--json`` (the report as JSON on stdout), ``--plots DIR`` (Figures 5 and 7 as PNG).
"""

from __future__ import annotations

import json
import sys

__all__ = ["register", "run", "MAX_ORDER"]

MAX_ORDER = 100
"""Largest ``--order`` looked at (a work bound: the synthesised controllers have far fewer states)."""


def register(sub) -> None:
    """Add the ``design`` subcommand to the CLI's subparsers."""
    from ..design.pipeline import DESIGN_RATE_HZ

    p = sub.add_parser(
        "design",
        help="design an H-infinity force or impedance controller",
        description="Design the paper's H-infinity force or impedance controller "
        "(weights -> augmented plant -> hinfsyn -> reduction -> Tustin) "
        "and report it side by side with the PID baseline.",
    )
    p.add_argument("kind", choices=("force", "impedance"), help="controller to design")
    from ..design.weights import WEIGHT_SETS

    p.add_argument(
        "--weights",
        default="paper",
        choices=tuple(WEIGHT_SETS),
        help="weight set: 'paper' (Table 1 literally) or 'tuned' (seasim's, see docs/design.md)",
    )
    p.add_argument(
        "--rate",
        type=int,
        default=DESIGN_RATE_HZ,
        metavar="HZ",
        help=f"control rate in Hz, dividing 10000 (default {DESIGN_RATE_HZ})",
    )
    p.add_argument(
        "--order",
        type=int,
        default=None,
        metavar="N",
        help="order of the implemented controller (default: smallest that keeps the result)",
    )
    p.add_argument(
        "--out",
        default=None,
        metavar="FILE",
        help="write the controller file (JSON; seasim run NAME --controller FILE runs it)",
    )
    p.add_argument(
        "--sea-params",
        default=None,
        metavar="FILE.toml",
        help="design for the SEA of this parameter file (default: the paper's; examples/sea/paper.toml)",
    )
    p.add_argument("--json", action="store_true", help="print the design report as JSON")
    p.add_argument("--plots", default=None, metavar="DIR", help="write Figures 5 and 7 (PNG) into DIR")
    p.set_defaults(func=run)


def _fmt(x, spec=".4g"):
    return "inf" if x is None else format(x, spec)


def _summary(r: dict) -> str:
    pid = r["pid"]
    gamma = "n/a (not an H-infinity synthesis)" if r["gamma"] is None else f"{r['gamma']:.4g}"
    lines = [
        f"{r['kind']} controller, weights '{r['weights']}': gamma = {gamma}, "
        f"order {r['order']} -> {r['order_reduced']} at {r['rate_hz']:g} Hz"
    ]
    rows = [
        ("bandwidth [rad/s]", "bandwidth_rad_s"),
        ("||S||inf", "hinf_norm_S"),
        ("||KS||inf", "hinf_norm_KS"),
        ("gain margin [dB]", "gain_margin_db"),
        ("phase margin [deg]", "phase_margin_deg"),
        ("step overshoot [%]", "overshoot_pct"),
        ("weights met", "weights_met"),
    ]
    if r["kind"] == "force":
        rows.append(("disturbance peak [N]", "disturbance_peak_N"))
    else:
        rows.append(("Z fit up to [rad/s]", "z_fit_rad_s"))
    lines.append(f"  {'':24s} {'H-inf':>12s} {'PID':>12s}")

    def cell(m, key):
        v = m.get(key)
        if not m.get("stable", True) and key != "weights_met":
            return "unstable"
        return str(v) if isinstance(v, bool) else _fmt(v)

    for label, key in rows:
        lines.append(f"  {label:24s} {cell(r, key):>12s} {cell(pid, key):>12s}")
    s = r["sampled"]
    lines.append(
        f"  sampled ({s.get('rate_hz', r['rate_hz']):g} Hz, 1-sample delay): stable {s['stable']}, "
        f"bandwidth {_fmt(s.get('bandwidth_rad_s'))} rad/s, overshoot {_fmt(s.get('overshoot_pct'))} %"
    )
    imp = r.get("implementation", {})
    lines.append(
        f"  minimum order {imp.get('min_order')}, minimum rate {imp.get('min_rate_hz')} Hz "
        f"(within {100 * imp.get('tolerance', 0.05):g} % of the continuous design)"
    )
    for name, c in r.get("paper_claims", {}).items():
        lines.append(f"  claim {name}: {'holds' if c['holds'] else 'does NOT hold'}")
    return "\n".join(lines)


def run(args) -> int:
    """Handler: design, then print/write what the options ask for. Returns the exit code."""
    from ..atomic import check_target
    from ..design.ctrlfile import save_controller
    from ..design.implement import check_rate
    from ..design.pipeline import design
    from ..design.plots import write_plots
    from ..drive.presets import resolve_sea
    from ..errors import SeasimError, check

    check_rate(args.rate, "--rate")
    check(
        args.order is None or 1 <= args.order <= MAX_ORDER,
        "--order",
        args.order,
        f"an integer in [1, {MAX_ORDER}] (at most the synthesised controller's order)",
    )
    if args.out:
        import os
        from pathlib import Path

        check_target(args.out, "--out")  # before the design runs: no device, link, folder
        parent = Path(args.out).parent
        check(
            not parent.is_dir() or os.access(parent, os.W_OK | os.X_OK),
            "--out",
            args.out,
            f"a path in a writable folder ({parent} is not writable)",
        )
    if args.plots:
        from pathlib import Path

        check(not Path(args.plots).exists() or Path(args.plots).is_dir(), "--plots", args.plots, "a folder")
    sea = resolve_sea("paper", args.sea_params)[1]
    d = design(args.kind, sea, args.weights, args.rate, order=args.order)
    full = d.k_full.nstates
    if args.order is not None and args.order > full:  # refused, not clamped
        raise SeasimError(
            "--order",
            args.order,
            f"an integer in [1, {full}] (the order of the synthesised "
            f"{args.kind} controller with weights '{args.weights}')",
        )
    if args.out:
        save_controller(d, args.out)
    if args.plots:
        for path in write_plots(d, args.plots):
            print(f"wrote {path}", file=sys.stderr)
    if args.json:
        print(json.dumps(d.report, indent=2, allow_nan=False))
    else:
        print(_summary(d.report))
    return 0
