"""``seasim reproduce [--out DIR] [--quick] [--weights paper,tuned] [--sea-params FILE.toml]``: the paper,
from physics (on the paper's SEA, or on yours)."""

from __future__ import annotations

from pathlib import Path

from ..atomic import make_out_folder

__all__ = ["register"]


def register(sub) -> None:
    parser = sub.add_parser("reproduce", help="replay every test of the paper in MuJoCo, with claim verdicts")
    parser.add_argument("--out", type=Path, default=Path("out/reproduce"), help="output folder")
    parser.add_argument(
        "--quick", action="store_true", help="fewer Monte Carlo samples and Bode frequencies (what the tests run)"
    )
    parser.add_argument("--weights", default="paper,tuned", help="weight sets, comma-separated (paper,tuned,robust)")
    parser.add_argument("--workers", type=int, default=None, help="worker processes, 1 to 1024 (default: all cores)")
    parser.add_argument(
        "--rate",
        type=float,
        default=None,
        help="control rate, Hz (default 10000: see docs/design.md on the sampled loop)",
    )
    parser.add_argument(
        "--sea-params",
        default=None,
        metavar="FILE.toml",
        help="SEA parameter file (every SEAParams and drive field, as examples/sea/paper.toml): "
        "every test runs on this SEA with controllers designed for it, and the verdicts "
        "concern it (default: the paper's SEA)",
    )
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    from ..reproduce.orchestrate import REPRODUCE_RATE_HZ, parse_weights, reproduce

    weights = parse_weights(args.weights)
    from ..design.implement import check_rate

    rate = REPRODUCE_RATE_HZ if args.rate is None else check_rate(args.rate, "--rate")
    if args.sea_params is not None:  # a bad file: one line, exit 2, before anything runs
        from ..drive.presets import resolve_sea

        resolve_sea("paper", args.sea_params)
    make_out_folder(args.out)
    from ..runtime.mjlog import log_into

    with log_into(args.out):
        metrics = reproduce(
            args.out, weights, quick=args.quick, workers=args.workers, rate_hz=rate, sea_params=args.sea_params
        )
    print(
        f"\nseasim reproduce: wrote {args.out}/report.md, metrics.json, figures/ and traces/ "
        f"in {metrics['wall_time_s']:.1f} s"
    )
    if args.sea_params is not None:
        print(f"  SEA of every test: {args.sea_params} (the verdicts concern this SEA, not the paper's)")
    width = max(len(c["id"]) for c in metrics["claims"]) if metrics["claims"] else 10
    for c in metrics["claims"]:
        print(f"  [{c['weights']:6s}] {c['id']:{width}s}  {'HOLDS' if c['holds'] else 'DOES NOT HOLD'}")
    return 0
