"""The scenarios: an explicit registry of plain Python runs, each with a typed options dataclass.

Each scenario module (``pid_step``, ..., ``exo_transparency``) defines an options class (e.g.
:class:`~seasim.scenarios.pid_step.PidStepOptions`: frozen, every field with a default, its unit
and range; ``validate()``), ``run(options, out, observers)`` returning a :class:`ScenarioResult`
(figures written into ``out``), and ``SCENARIO = Scenario(name, summary, OptionsClass, run)``.
:data:`SCENARIOS` lists them. From Python::

    from seasim.scenarios import run
    from seasim.scenarios.exo_gait import ExoGaitOptions
    result = run("exo_gait", ExoGaitOptions(cycles=2), out="out/gait")   # traces, metrics.json, figures

The command line (``seasim run NAME``, the scripts in the repository's ``scenarios/`` folder)
derives each scenario's parser from its options class (:mod:`.cli_options`) and calls :func:`main`.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from fnmatch import fnmatchcase
from pathlib import Path

from ..atomic import make_out_folder, write_json, write_text
from ..errors import OneLineParser, SeasimError, SimulationDiverged, guarded
from ..runtime import native_default
from ..runtime.mjlog import log_into
from ..viz import render
from ..viz.plotting import figure_format
from ..viz.progress import progress_observers
from ..viz.viewer import LiveViewer
from . import (
    closed_loop_bode,
    exo_disturbance,
    exo_gait,
    exo_transparency,
    exo_walk,
    force_disturbance,
    impedance_trapezoid,
    impedance_zero_ref,
    pid_step,
    step_uncertainty,
)
from .base import Scenario, ScenarioOptions, ScenarioResult
from .cli_options import add_arguments, from_namespace

__all__ = [
    "Scenario",
    "ScenarioOptions",
    "ScenarioResult",
    "SCENARIOS",
    "SCENARIO_MODULES",
    "get",
    "names",
    "register",
    "run",
    "run_scenario",
    "parser_for",
    "parse_options",
    "main",
    "run_cli",
    "save_partial",
    "headline",
    "headline_misses",
    "scalar_metrics",
]

SCENARIOS: dict[str, Scenario] = {
    m.SCENARIO.name: m.SCENARIO
    for m in (
        pid_step,
        step_uncertainty,
        closed_loop_bode,
        force_disturbance,
        impedance_trapezoid,
        impedance_zero_ref,
        exo_gait,
        exo_disturbance,
        exo_transparency,
        exo_walk,
    )
}
"""Name -> :class:`Scenario`, in listing order."""

SCENARIO_MODULES = tuple(SCENARIOS)
"""The scenario names, in listing order (each is also the name of its module in this package)."""


def names() -> list[str]:
    """The registered scenario names, in listing order."""
    return list(SCENARIOS)


def register(scenario: Scenario) -> Scenario:
    """Add ``scenario`` to :data:`SCENARIOS` (a scenario defined outside this package: a notebook's, a lab's).

    It then runs as the built-in ones do, from Python (:func:`run`) and from the command line
    (``seasim run NAME`` in the same process, :func:`main`). A name already taken is our error:
    a registered scenario never replaces another.
    """
    if not isinstance(scenario, Scenario):
        raise SeasimError("scenario", type(scenario).__name__, "a seasim.scenarios.Scenario")
    if scenario.name in SCENARIOS:
        raise SeasimError("scenario", scenario.name, "a name not yet registered (taken: " + ", ".join(SCENARIOS) + ")")
    if not (isinstance(scenario.options, type) and issubclass(scenario.options, ScenarioOptions)):
        raise SeasimError(f"{scenario.name} options", scenario.options, "a subclass of ScenarioOptions")
    SCENARIOS[scenario.name] = scenario
    return scenario


def get(name: str) -> Scenario:
    """The scenario called ``name``; an unknown name raises our error listing the known ones."""
    if name not in SCENARIOS:
        raise SeasimError("scenario", name, "one of " + ", ".join(SCENARIOS))
    return SCENARIOS[name]


def run_scenario(name: str, options: ScenarioOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """Run scenario ``name`` and write its traces, tables and ``metrics.json`` into ``out``.

    Parameters
    ----------
    name : str
        A name of :data:`SCENARIOS`.
    options : ScenarioOptions, optional
        An instance of the scenario's options class (default: its defaults).
    out : path, optional
        Output folder (default ``options.out``, else ``out/<name>``).
    observers : sequence, optional
        Extra ``simulate`` observers; the video and rerun options add theirs.
    """
    scenario = get(name)
    options = scenario.options() if options is None else options
    if not isinstance(options, scenario.options):
        raise SeasimError(f"{name} options", type(options).__name__, f"a {scenario.options.__name__}")
    if out is not None:
        options = replace(options, out=Path(out))
    out = Path(options.out) if options.out is not None else Path("out") / name
    if options.rerun or options.rerun_save:
        options = replace(options, log_states=True)
    options.validate()
    viewer = LiveViewer(options.speed) if options.viewer else None
    bars = progress_observers(name)
    with render.Visualisation(options, name, options.duration_s()) as vis:
        make_out_folder(out)
        try:
            with log_into(out), native_default(options.native), figure_format(options.figure_format):
                result = scenario.run(options, out, [*observers, *vis.observers, *([viewer] if viewer else []), *bars])
        except (SimulationDiverged, KeyboardInterrupt) as exc:
            save_partial(name, exc, out, options.trace_format)
            raise
        finally:
            if viewer is not None:
                viewer.close()
            for bar in bars:
                bar.close()
        for key, value in options.run_notes().items():
            result.metrics.setdefault(key, value)
        for trace_name, trace in result.traces.items():
            trace.save(out / f"{trace_name}.{options.trace_format}")
        for table_name, text in result.tables.items():
            write_text(out / f"{table_name}.csv", text)
        write_json(out / "metrics.json", result.metrics)
        result.media = vis.finish(result)
    return result


run = run_scenario
"""``run(name, options=None, out=None, observers=())``: :func:`run_scenario`."""


def save_partial(name: str, exc: BaseException, out: Path, fmt: str = "npz") -> Path | None:
    """Save the partial trace of a diverged or interrupted run as ``<name>_incomplete.<fmt>``.

    The trace keeps ``complete = False`` and its ``stop_reason``; ``incomplete.json`` next to
    it holds the diagnosis (time, SEA, quantity, last good time) or ``"interrupted"``. Outputs of
    earlier runs in ``out`` are left as they are (nothing is overwritten but these two files).
    Returns the trace path (None if the exception carries no trace).
    """
    trace = getattr(exc, "trace", None)
    if trace is None:
        return None
    trace.meta["complete"] = False
    path = trace.save(Path(out) / f"{name}_incomplete.{fmt}")
    info = (
        exc.diagnosis()
        if isinstance(exc, SimulationDiverged)
        else {"stop_reason": "interrupted", "time_s": trace.meta.get("interrupted_at_s")}
    )
    write_json(Path(out) / "incomplete.json", {"scenario": name, "complete": False, "trace": path.name, **info})
    exc.partial_path = path
    return path


def parser_for(name: str, prog: str | None = None) -> argparse.ArgumentParser:
    """The command-line parser of scenario ``name``, one option per field of its options class."""
    scenario = get(name)
    parser = OneLineParser(prog=prog or f"seasim run {name}", description=scenario.summary)
    add_arguments(parser, scenario.options)
    return parser


def parse_options(name: str, argv: list[str], prog: str | None = None) -> ScenarioOptions:
    """Scenario ``name``'s validated options from command-line arguments ``argv``."""
    return from_namespace(get(name).options, parser_for(name, prog).parse_args(argv)).validate()


def run_cli(name: str, argv: list[str], prog: str | None = None) -> int:
    """Parse the options of scenario ``name``, run it and print a short summary (errors propagate)."""
    parser = parser_for(name, prog)
    options = from_namespace(get(name).options, parser.parse_args([a for a in argv if a != "--debug"]))
    result = run_scenario(name, options)
    out = Path(options.out) if options.out is not None else Path("out") / name
    print(f"{name}: wrote {len(result.traces)} trace(s), metrics.json and {len(result.figures)} figure(s) to {out}")
    for line in headline(result.metrics, get(name).headline):
        print("  " + line)
    for path in result.media:
        print(f"  {'video' if path.suffix == '.mp4' else 'rerun recording'}: {path}")
    return 0


HEADLINE_LINES = 30
"""Most metric lines :func:`main` prints (the rest are in metrics.json)."""


def scalar_metrics(metrics: dict) -> dict:
    """The scalars of ``metrics`` (numbers, strings, booleans, None) by dotted key (``outer.inner.key``)."""
    scalars = {}

    def flatten(d: dict, prefix: str):
        for key, value in d.items():
            if isinstance(value, (int, float, str, bool)) or value is None:
                scalars[prefix + str(key)] = value
            elif isinstance(value, dict):
                flatten(value, f"{prefix}{key}.")

    flatten(metrics, "")
    return scalars


def headline(metrics: dict, keys=(), limit: int = HEADLINE_LINES) -> list[str]:
    """``key: value`` lines of the scalar metrics (:func:`scalar_metrics`).

    ``keys`` (a :attr:`Scenario.headline`) chooses the lines and their order (:mod:`fnmatch`
    patterns on the dotted keys: ``*`` also matches dots); without it, the first ``limit`` scalars.
    The last line counts the scalars not shown.
    """

    def show(v):
        return f"{v:.6g}" if isinstance(v, float) else str(v)

    scalars = scalar_metrics(metrics)
    if keys:
        chosen = list(dict.fromkeys(k for pattern in keys for k in scalars if fnmatchcase(k, pattern)))
    else:
        chosen = list(scalars)[:limit]
    lines = [f"{k}: {show(scalars[k])}" for k in chosen[:limit]]
    if len(scalars) > len(lines):
        lines.append(f"... {len(scalars) - len(lines)} more in metrics.json")
    return lines


def headline_misses(name: str, metrics: dict) -> list[str]:
    """The patterns of scenario ``name``'s :attr:`~Scenario.headline` that no scalar of ``metrics`` matches."""
    keys = scalar_metrics(metrics)
    return [p for p in get(name).headline if not any(fnmatchcase(k, p) for k in keys)]


def main(name: str, argv: list[str] | None = None, prog: str | None = None) -> int:
    """Entry point of the scenario scripts: :func:`run_cli` under the one error handler
    (:func:`seasim.errors.guarded`: exit 2 for bad input, 3 for divergence, 130/143 for SIGINT/SIGTERM)."""
    argv = list(argv if argv is not None else sys.argv[1:])
    with log_into(None):
        return guarded(lambda: run_cli(name, argv, prog), debug="--debug" in argv)
