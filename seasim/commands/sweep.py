"""``seasim sweep SPEC``: run a study of many simulations described in a TOML file.

One row of results per run in a CSV (or Parquet) file, a progress bar, resumable: a rerun
skips the rows already finished (a killed sweep loses at most the runs in flight). Local runs
use a process pool; ``--dask ADDRESS`` (or ``--dask local``) runs the same sweep on Dask.
The file format is in ``docs/performance.md``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import MAX_WORKERS  # --workers: bounded for every command by OneLineParser

__all__ = ["register", "check_dask_address", "MAX_WORKERS"]

DASK_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
"""Address schemes of a Dask scheduler."""


def _int_in(minimum: int, maximum: int):
    """An argparse type: an integer in [``minimum``, ``maximum``]."""
    import argparse

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if not minimum <= value <= maximum:
            raise argparse.ArgumentTypeError(f"{value} is not in [{minimum}, {maximum}]")
        return value

    return parse


_count = _int_in(0, 10**9)


def check_dask_address(text: str | None) -> str | None:
    """``'local'`` or ``scheme://host:port`` with a Dask scheme; our error naming ``--dask`` otherwise.

    Checked before anything runs, so that a typo does not wait for a connection time-out.
    """
    from urllib.parse import urlsplit

    from ..errors import SeasimError

    if text is None or text == "local":
        return text
    allowed = "'local' or a Dask scheduler address scheme://host:port (scheme one of " + ", ".join(DASK_SCHEMES) + ")"
    try:
        parts = urlsplit(text)
        port = parts.port
    except ValueError:
        raise SeasimError("--dask", text, allowed) from None
    ok = parts.scheme in DASK_SCHEMES and bool(parts.hostname) and (port is not None or parts.scheme == "inproc")
    if not ok or parts.path not in ("", "/") or any(c.isspace() for c in text):
        raise SeasimError("--dask", text, allowed)
    return text


def register(sub) -> None:
    parser = sub.add_parser("sweep", help="run a sweep file (TOML): Monte Carlo, grids; resumable, parallel, Dask")
    parser.add_argument("spec", type=Path, help="the sweep file (TOML)")
    parser.add_argument(
        "--out", type=Path, default=None, help="results file, .csv or .parquet (default: out/sweeps/<spec name>.csv)"
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help=f"worker processes, 1 to {MAX_WORKERS} (default: every CPU; 1 runs in this process)",
    )
    parser.add_argument(
        "--dask",
        metavar="ADDRESS",
        default=None,
        help="run on Dask distributed: a scheduler address (tcp://host:8786) or 'local' "
        "for a LocalCluster of --workers processes; it exchanges pickles: use only a "
        "scheduler you trust",
    )
    parser.add_argument("--fresh", action="store_true", help="forget finished rows and start over")
    parser.add_argument("--limit", type=_count, default=None, help="run at most this many missing rows now")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    from ..sweep import load_spec, run_sweep

    check_dask_address(args.dask)
    spec = load_spec(args.spec)
    out = args.out if args.out is not None else Path("out") / "sweeps" / f"{args.spec.stem}.csv"
    try:
        result = run_sweep(
            spec,
            out,
            workers=args.workers,
            dask=args.dask,
            progress=not args.no_progress,
            fresh=args.fresh,
            limit=args.limit,
        )
    except KeyboardInterrupt as exc:
        from ..errors import EXIT_INTERRUPTED, EXIT_TERMINATED, Terminated

        what = "terminated (SIGTERM)" if isinstance(exc, Terminated) else "interrupted"
        print(
            f"seasim: sweep {what}; finished rows are kept in {out}.rows.jsonl: rerun the same command to resume",
            file=sys.stderr,
        )
        return EXIT_TERMINATED if isinstance(exc, Terminated) else EXIT_INTERRUPTED
    failed = sum(1 for r in result.rows if r.get("status") != "ok")
    if result.complete:
        print(
            f"sweep {spec.scenario}: {result.n_rows} rows ({result.n_run} run now, "
            f"{result.n_rows - result.n_run} from earlier runs, {failed} not ok) -> {out}"
        )
    else:
        print(
            f"sweep {spec.scenario}: {result.n_done} of {result.n_rows} rows finished ({result.n_run} now); "
            f"rerun to finish, then the results go to {out}"
        )
    return 0
