"""``seasim compare MEASURED.csv --scenario NAME [scenario options]``: a measured trace against the simulation.

The measured file is a CSV a bench's logger can write (the format of seasim's own CSV traces):

- a header row of column names, units in the names: ``t_s`` (time, s, increasing) and one or more
  signals named like the simulated trace's columns, with or without the SEA prefix (``F_l_N`` or
  ``sea/F_l_N``; ``F_ref_N``, ``F_m_N``, ``x_l_m``, ...);
- then one row of numbers per sample, any rate (the simulation is interpolated onto these times);
- lines starting with ``#`` are comments.

The scenario is run with the other options given (``seasim compare m.csv --scenario pid_step
--duration 0.5``), the named trace (``--trace``, default the scenario's first) is interpolated onto
the measured times inside the common time span, and per signal the RMS and peak error and the
RMS error in % of the measured signal's range are reported. Writes ``compare.json`` and the
overlay figure ``compare.<fmt>`` into ``--out`` (default ``out/compare``).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..atomic import TEMP_TAG, check_target, make_out_folder, write_json
from ..errors import OneLineParser, SeasimError, check

__all__ = ["register", "read_measured", "compare_traces", "MAX_MEASURED"]

MAX_MEASURED = 1e9
"""Largest magnitude of a measured value (s, N, m, m/s): beyond any bench (and what a figure can lay out)."""


def register(sub) -> None:
    p = sub.add_parser(
        "compare",
        help="overlay a measured trace (CSV) on a scenario's simulated one",
        add_help=False,
        description=_DESCRIPTION,
    )
    p.add_argument("-h", "--help", action="store_true", help="show this help and exit")
    p.add_argument("argv", nargs=argparse.REMAINDER, help="MEASURED.csv --scenario NAME [options]")
    p.set_defaults(func=_handler)


_DESCRIPTION = __doc__.split("\n\n")[1].strip().replace("%", "%%")


def _parser():
    p = OneLineParser(
        prog="seasim compare",
        description=_DESCRIPTION,
        epilog="Other options are the scenario's (seasim run NAME --help), e.g. --duration 0.5.",
    )
    p.add_argument("measured", type=Path, help="measured trace: CSV with t_s and signal columns (see above)")
    p.add_argument("--scenario", required=True, help="scenario to simulate (seasim list)")
    p.add_argument("--trace", default=None, help="simulated trace of the scenario to compare (default: its first)")
    p.add_argument("--out", type=Path, default=Path("out/compare"), help="output folder (default out/compare)")
    p.add_argument("--figure-format", default="png", choices=("png", "pdf", "svg"), help="figure file format")
    return p


def read_measured(path) -> dict[str, np.ndarray]:
    """Column name -> values of a measured CSV (format in the module docstring); one-line errors."""
    path = Path(path)
    check(path.is_file(), "MEASURED.csv", str(path), "an existing CSV file")
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise SeasimError("MEASURED.csv", str(path), f"a readable text file ({exc})") from None
    check(len(lines) >= 3, "MEASURED.csv", str(path), "a header row and at least two rows of numbers")
    names = [n.strip() for n in lines[0].split(",")]
    check("t_s" in names, f"{path.name}: header", lines[0][:80], "column names including t_s (time, s)")
    check(
        len(names) >= 2 and len(set(names)) == len(names),
        f"{path.name}: header",
        lines[0][:80],
        "t_s and at least one signal column, each once",
    )
    rows = []
    for i, ln in enumerate(lines[1:], start=2):
        try:
            row = [float(v) for v in ln.split(",")]
        except ValueError:
            raise SeasimError(f"{path.name}: data row {i}", ln[:80], "numbers separated by commas") from None
        check(len(row) == len(names), f"{path.name}: data row {i}", ln[:80], f"{len(names)} values")
        rows.append(row)
    data = np.array(rows)
    check(bool(np.all(np.isfinite(data))), path.name, "a non-finite value", "finite numbers")
    big = float(np.max(np.abs(data)))
    check(
        big <= MAX_MEASURED,
        path.name,
        big,
        f"numbers of magnitude at most {MAX_MEASURED:g} (SI units: s, N, m, m/s)",
    )
    cols = {n: data[:, j] for j, n in enumerate(names)}
    check(bool(np.all(np.diff(cols["t_s"]) > 0)), f"{path.name}: t_s", "not increasing", "increasing times")
    return cols


def _match(name: str, columns) -> str | None:
    if name in columns:
        return name
    hits = [c for c in columns if c.split("/", 1)[-1] == name]
    return hits[0] if len(hits) == 1 else None


def compare_traces(measured: dict, trace) -> dict:
    """Per measured signal: the matched simulated column, RMS / peak error and RMS in % of the measured range."""
    t_sim = trace.t
    t = measured["t_s"]
    inside = (t >= t_sim[0]) & (t <= t_sim[-1])
    check(
        int(inside.sum()) >= 2,
        "MEASURED.csv t_s",
        f"{t[0]:g}..{t[-1]:g} s",
        f"times overlapping the simulated run ({t_sim[0]:g}..{t_sim[-1]:g} s)",
    )
    report = {}
    for name, values in measured.items():
        if name == "t_s":
            continue
        col = _match(name, trace.columns)
        check(
            col is not None,
            "MEASURED.csv column",
            name,
            "a simulated column: " + ", ".join(c for c in trace.columns if c != "t_s"),
        )
        sim = np.interp(t[inside], t_sim, trace[col])
        err = sim - values[inside]
        span = float(np.ptp(values[inside]))
        rms = float(np.sqrt(np.mean(err**2)))
        report[name] = {
            "simulated_column": col,
            "samples": int(inside.sum()),
            "rms_error": rms,
            "peak_error": float(np.max(np.abs(err))),
            "mean_error": float(np.mean(err)),
            "rms_error_pct_of_range": 100 * rms / span if span > 0 else None,
        }
    report["_window_s"] = [float(t[inside][0]), float(t[inside][-1])]
    return report


def _figure(measured, trace, report, path: Path, title: str) -> Path:
    from ..viz.plotting import plt, save_figure

    names = [n for n in measured if n != "t_s"]
    fig, axes = plt.subplots(len(names), 1, figsize=(7.5, 2.6 * len(names) + 0.6), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        r = report[name]
        ax.plot(trace.t, trace[r["simulated_column"]], lw=1.8, label="simulated")
        ax.plot(measured["t_s"], measured[name], lw=1.0, alpha=0.8, label="measured")
        pct = r["rms_error_pct_of_range"]
        ax.set_title(
            f"{name}: RMS error {r['rms_error']:.4g}" + (f" ({pct:.2f} % of range)" if pct is not None else ""),
            fontsize=10,
        )
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    axes[-1, 0].set_xlabel("time t [s]")
    fig.suptitle(title)
    return save_figure(fig, path)


def _publish(staging: Path, final: Path) -> None:
    """Give the staged run the name ``final`` (replacing an earlier run's folder)."""
    old = None
    if final.exists():
        old = final.with_name(f".simulated{TEMP_TAG}{os.getpid()}-old")
        shutil.rmtree(old, ignore_errors=True)
        os.replace(final, old)
    os.replace(staging, final)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _handler(cli_args) -> int:
    from .. import scenarios

    if cli_args.help:
        _parser().print_help()
        return 0
    args, rest = _parser().parse_known_args(cli_args.argv)
    # validate everything before any work or output
    scenarios.get(args.scenario)
    measured = read_measured(args.measured)
    rest = [a for a in rest if a != "--"]
    options = scenarios.parse_options(
        args.scenario, rest, prog=f"seasim compare MEASURED.csv --scenario {args.scenario}"
    )
    options.validate()
    fig_path = args.out / f"compare.{args.figure_format}"
    for target, field in ((fig_path, "--out"), (args.out / "compare.json", "--out")):
        check_target(target, field)
    final = args.out / "simulated"
    check(
        not final.exists() or (final.is_dir() and not final.is_symlink()),
        "--out",
        str(final),
        "a folder whose simulated/ is a folder or new",
    )
    make_out_folder(args.out)
    # the run goes into a staging folder that becomes simulated/ only once every check has passed
    staging = Path(tempfile.mkdtemp(prefix=f".simulated{TEMP_TAG}{os.getpid()}-", dir=args.out))
    try:
        result = scenarios.run(args.scenario, options, out=staging)
        check(bool(result.traces), "--scenario", args.scenario, "a scenario that writes a trace")
        name = args.trace or next(iter(result.traces))
        check(name in result.traces, "--trace", name, "one of " + ", ".join(result.traces))
        trace = result.traces[name]
        report = compare_traces(measured, trace)
        fig = _figure(
            measured,
            trace,
            report,
            fig_path,
            f"{args.measured.name} against {args.scenario} ({name})",
        )
        _publish(staging, final)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    out = {
        "measured": str(args.measured),
        "scenario": args.scenario,
        "trace": name,
        "window_s": report.pop("_window_s"),
        "signals": report,
        "figure": fig.name,
    }
    write_json(args.out / "compare.json", out)
    print(
        f"seasim compare: {args.measured.name} against {args.scenario}/{name}, "
        f"{out['window_s'][0]:g}-{out['window_s'][1]:g} s"
    )
    for sig, r in report.items():
        pct = r["rms_error_pct_of_range"]
        print(
            f"  {sig:14s} RMS error {r['rms_error']:.4g}, peak {r['peak_error']:.4g}"
            + (f", {pct:.3g} % of range" if pct is not None else "")
            + f"  ({r['samples']} samples)"
        )
    print(f"  wrote {args.out / 'compare.json'} and {fig}", file=sys.stderr)
    return 0
