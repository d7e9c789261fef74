"""``seasim run NAME [options]``: run one scenario (``seasim run NAME --help`` lists its options)."""

from __future__ import annotations

import argparse

from .. import scenarios

__all__ = ["register"]


def register(sub) -> None:
    parser = sub.add_parser(
        "run",
        help="run a scenario",
        add_help=False,
        description="Run one scenario; `seasim run NAME --help` lists its options.",
    )
    parser.add_argument("-h", "--help", action="store_true", help="show this help (and the scenarios) and exit")
    parser.add_argument("name", nargs="?", help="scenario name (see seasim list)")
    parser.add_argument("options", nargs=argparse.REMAINDER, help="scenario options")
    parser.set_defaults(func=_handler, run_parser=parser)


def _handler(args) -> int:
    if args.help and args.name is None:
        args.run_parser.print_help()
        print("\nscenarios:")
        for name, scenario in scenarios.SCENARIOS.items():
            print(f"  {name:24s} {scenario.summary}")
        return 0
    scenarios.get(args.name)  # unknown or missing names: our one-line error with the list
    return scenarios.run_cli(args.name, (["--help"] if args.help else []) + list(args.options))
