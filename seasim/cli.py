"""The ``seasim`` command line.

Each subcommand lives in its own module under :mod:`seasim.commands` and exposes
``register(subparsers)``; the handler it sets with ``set_defaults(func=...)`` returns
the exit code. :func:`seasim.errors.guarded` runs it (and the scenario scripts, through
:func:`seasim.scenarios.main`) and turns what it raises into one line on standard error:

=================================================  =========  ====================================
raised                                             exit code  line
=================================================  =========  ====================================
:class:`~seasim.errors.SeasimError` (user mistake)  2          ``seasim: error: <field> = ...``
``OSError`` (file system, standard output)          2          ``seasim: error: <path>: <reason>``
:class:`~seasim.errors.SimulationDiverged`          3          ``seasim: simulation diverged ...``
Ctrl-C (SIGINT)                                     130        ``seasim: interrupted ...``
SIGTERM (batch schedulers, ``kill``)                143        ``seasim: terminated ...``
=================================================  =========  ====================================

A diverged, interrupted or terminated scenario keeps its partial trace (the line names it).
``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from .errors import (
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    EXIT_USER_ERROR,
    OneLineParser,
    Terminated,
)
from .errors import guarded as _guarded
from .runtime.mjlog import log_into

__all__ = [
    "main",
    "build_parser",
    "guarded",
    "Terminated",
    "OneLineParser",
    "COMMANDS",
    "EXIT_USER_ERROR",
    "EXIT_DIVERGED",
    "EXIT_INTERRUPTED",
    "EXIT_TERMINATED",
]

COMMANDS = (
    "list",
    "run",
    "validate",
    "design",
    "robust",
    "size",
    "reproduce",
    "bench",
    "sweep",
    "import-urdf",
    "export-c",
    "compare",
    "models",
)
"""Subcommand modules in :mod:`seasim.commands`, in the order ``--help`` lists them."""


def build_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand (a missing command module is an import error, not a gap)."""
    parser = OneLineParser(
        prog="seasim",
        description="MuJoCo simulation of series elastic actuators "
        "under robust H-infinity force and impedance control.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks for errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"seasim.commands.{name.replace('-', '_')}").register(sub)
    return parser


_Parser = OneLineParser


def guarded(body, debug: bool = False) -> int:
    """:func:`seasim.errors.guarded`, with MuJoCo's warnings on standard error unless a run sends them
    to its output folder (:func:`seasim.runtime.mjlog.log_into`)."""
    with log_into(None):
        return _guarded(body, debug)


def main(argv: list[str] | None = None) -> int:
    """``seasim ARGS``: parse, run the subcommand through :func:`guarded`, return the exit code."""
    os.environ.setdefault("MPLBACKEND", "Agg")  # the command only writes figure files
    parser = build_parser()
    args = parser.parse_args(argv)
    return guarded(lambda: args.func(args), args.debug)


if __name__ == "__main__":
    sys.exit(main())
