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

COMMAND_HELP = {
    "list": "list the scenarios",
    "run": "run a scenario",
    "validate": "measure F_l/F_m in simulation and compare with eq. 5",
    "design": "design an H-infinity force or impedance controller",
    "robust": "mu analysis of a force or impedance design over the uncertain SEA",
    "size": "size the SEAs for a gait: required force, speed, RMS force and margins",
    "reproduce": "replay every test of the paper in MuJoCo, with claim verdicts",
    "bench": "measure speed: physics with and without the controllers, controller update, design, sweep "
    "throughput, rendering",
    "sweep": "run a sweep file (TOML): Monte Carlo, grids; resumable, parallel, Dask",
    "import-urdf": "build an MJCF with SEAs on the named joints of a URDF",
    "export-c": "export a controller file as a C99 module for a drive, with a test program",
    "compare": "overlay a measured trace (CSV) on a scenario's simulated one",
    "models": "write (or --check) the committed MJCF models from the parameter dataclasses",
}
"""Each command's one-line help as its module's ``register`` gives it: ``seasim --help`` lists these
without importing the command modules (tests/commands/test_cli.py checks that they agree)."""

COMMANDS = tuple(COMMAND_HELP)
"""Subcommand modules in :mod:`seasim.commands`, in the order ``--help`` lists them."""

_NO_MUJOCO = frozenset({"list"})
"""Commands that run no MuJoCo (their run needs no MuJoCo warning routing, so no runtime import)."""


def build_parser(command: str | None = None, *, lazy: bool = False) -> argparse.ArgumentParser:
    """The parser of every subcommand (a missing command module is an import error, not a gap).

    ``lazy``: only ``command``'s module is imported and registers its full parser; every other
    command is a stub with the same name and help (what ``seasim --help`` and ``seasim list`` need,
    without importing python-control, SciPy or matplotlib). The top-level help is the same either way.
    """
    parser = OneLineParser(
        prog="seasim",
        description="MuJoCo simulation of series elastic actuators "
        "under robust H-infinity force and impedance control.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks for errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    sub.required = True
    for name in COMMANDS:
        if lazy and name != command:
            sub.add_parser(name, help=COMMAND_HELP[name])
        else:
            importlib.import_module(f"seasim.commands.{name.replace('-', '_')}").register(sub)
    return parser


def _command_of(argv: list[str]) -> str | None:
    """The subcommand named in ``argv`` (the first word that is not an option; ``--debug`` takes no value)."""
    return next((a for a in argv if not a.startswith("-")), None)


_Parser = OneLineParser


def guarded(body, debug: bool = False, mujoco_log: bool = True) -> int:
    """:func:`seasim.errors.guarded`, with MuJoCo's warnings on standard error unless a run sends them
    to its output folder (:func:`seasim.runtime.mjlog.log_into`; ``mujoco_log=False``: a command that
    runs no MuJoCo, without importing the runtime)."""
    if not mujoco_log:
        return _guarded(body, debug)
    from .runtime.mjlog import log_into

    with log_into(None):
        return _guarded(body, debug)


def main(argv: list[str] | None = None) -> int:
    """``seasim ARGS``: parse, run the subcommand through :func:`guarded`, return the exit code."""
    os.environ.setdefault("MPLBACKEND", "Agg")  # the command only writes figure files
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_of(argv), lazy=True)
    args = parser.parse_args(argv)
    return guarded(lambda: args.func(args), args.debug, args.command not in _NO_MUJOCO)


if __name__ == "__main__":
    sys.exit(main())
