"""``seasim sweep SPEC``: run a study of many simulations described in a TOML file.

One row of results per run in a CSV (or Parquet) file, a progress bar, resumable: a rerun
skips the rows already finished (a killed sweep loses at most the runs in flight). Local runs
use a process pool; ``--dask ADDRESS`` (or ``--dask local``) runs the same sweep on Dask.
The file format is in ``docs/performance.md``.
"""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["register"]


def _int_at_least(minimum: int):
    """An argparse type: an integer >= ``minimum``."""
    import argparse

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} is not >= {minimum}")
        return value

    return parse


_positive_int = _int_at_least(1)
_count = _int_at_least(0)


def register(sub) -> None:
    parser = sub.add_parser("sweep", help="run a sweep file (TOML): Monte Carlo, grids; resumable, parallel, Dask")
    parser.add_argument("spec", type=Path, help="the sweep file (TOML)")
    parser.add_argument("--out", type=Path, default=None,
                        help="results file, .csv or .parquet (default: out/sweeps/<spec name>.csv)")
    parser.add_argument("--workers", type=_positive_int, default=None,
                        help="worker processes (default: every CPU; 1 runs in this process)")
    parser.add_argument("--dask", metavar="ADDRESS", default=None,
                        help="run on Dask distributed: a scheduler address (tcp://host:8786) or 'local' "
                             "for a LocalCluster of --workers processes")
    parser.add_argument("--fresh", action="store_true", help="forget finished rows and start over")
    parser.add_argument("--limit", type=_count, default=None, help="run at most this many missing rows now")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    from ..sweep import load_spec, run_sweep

    spec = load_spec(args.spec)
    out = args.out if args.out is not None else Path("out") / "sweeps" / f"{args.spec.stem}.csv"
    try:
        result = run_sweep(spec, out, workers=args.workers, dask=args.dask, progress=not args.no_progress,
                           fresh=args.fresh, limit=args.limit)
    except KeyboardInterrupt:
        print(f"seasim: sweep interrupted; finished rows are kept in {out}.rows.jsonl: rerun the same "
              "command to resume", file=sys.stderr)
        return 130
    failed = sum(1 for r in result.rows if r.get("status") != "ok")
    if result.complete:
        print(f"sweep {spec.scenario}: {result.n_rows} rows ({result.n_run} run now, "
              f"{result.n_rows - result.n_run} from earlier runs, {failed} not ok) -> {out}")
    else:
        print(f"sweep {spec.scenario}: {result.n_done} of {result.n_rows} rows finished ({result.n_run} now); "
              f"rerun to finish, then the results go to {out}")
    return 0
