"""``seasim run NAME [options]``: run one scenario (``seasim run NAME --help`` lists its options)."""

from __future__ import annotations

import argparse

from .. import scenarios

__all__ = ["register"]


def register(sub) -> None:
    parser = sub.add_parser("run", help="run a scenario", add_help=False)
    parser.add_argument("name", help="scenario name (see seasim list)")
    parser.add_argument("options", nargs=argparse.REMAINDER, help="scenario options")
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    scenarios.get(args.name)  # unknown names: our error with the list
    argv = list(args.options) + (["--debug"] if args.debug else [])
    return scenarios.main(args.name, argv)
