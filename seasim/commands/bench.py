"""``seasim bench [--json] [--quick]``: speed of physics, control callback, design, sweeps, rendering.

Everything is measured in one process and one run, ratios as the median of interleaved pairs
(see :mod:`seasim.perf.benchmark`), so that they hold on a noisy machine. ``--quick`` uses tiny
sizes (for tests: it checks that every figure can be measured; its numbers mean little).
"""

from __future__ import annotations

import json
import sys

__all__ = ["register"]


def register(sub) -> None:
    parser = sub.add_parser(
        "bench",
        help="measure speed: physics with and without the controllers, "
        "controller update, design, sweep throughput, rendering",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--quick", action="store_true", help="tiny sizes (checks that everything runs)")
    parser.set_defaults(func=_handler)


def _fmt(value) -> str:
    if value is None:
        return "null"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _handler(args) -> int:
    from ..perf import KEYS, run_benchmark
    from ..perf.native_bench import NATIVE_KEYS

    def say(message: str) -> None:
        print(f"seasim bench: {message} ...", file=sys.stderr, flush=True)

    report = run_benchmark(quick=args.quick, progress=say)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    width = max(len(k) for k in KEYS + NATIVE_KEYS)
    for key in KEYS + NATIVE_KEYS:
        print(f"{key:<{width}}  {_fmt(report[key])}")
    print("targets:")
    for key, t in report["targets"].items():
        state = "not measured" if t["met"] is None else ("met" if t["met"] else "MISSED")
        print(f"  {key} {t['target']}: {_fmt(t['value'])} ({state})")
    print("notes:")
    for note in report["notes"]:
        print(f"  - {note}")
    return 0
