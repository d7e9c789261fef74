"""Sweepable studies: what one row of a sweep runs.

A :class:`Study` names its parameters (the values a sweep draws or grids, one set per row),
its options (fixed for the whole sweep) and its metrics (the columns a row returns). Rows run
through :func:`run_row`, a top-level function of plain data, so any worker process or Dask
worker can run them.

``step``: one force step on the fixed-load bench. The SEA is the paper's with its motor mass,
damping and spring stiffness scaled by the row's ``m``, ``b`` and ``k``
(:meth:`~seasim.params.SEAParams.scaled`: the paper's +-50 % uncertainty is 0.5 to 1.5); the
controller stays the one designed for the nominal SEA (the PID of section 5, or the H-infinity
law of :mod:`seasim.design` through :func:`seasim.design.laws.force_law`), run by
:func:`seasim.rig.force_run.run_step`. Metrics are :func:`seasim.metrics.step_metrics` of F_l and
the peak motor force. More studies (``impedance``, ``exo_torque``): :mod:`.more_studies`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from ..controllers.laws import SCENARIO_RATE_HZ
from ..controllers.registry import KINDS
from ..design.laws import force_law
from ..errors import SeasimError, SimulationDiverged, check
from ..params import PAPER_SEA
from ..rig.force_run import run_step

__all__ = ["Option", "Study", "STUDIES", "get_study", "run_row", "STATUS_OK"]

STATUS_OK = "ok"
"""``status`` of a row that ran to the end; otherwise ``"diverged: ..."`` or ``"invalid: ..."``."""


@dataclass(frozen=True)
class Option:
    """A study option: fixed for a whole sweep (``[options]`` of the spec file)."""

    default: object
    """Value when the spec does not give one; its type is the option's type."""
    help: str
    """What it is, with its unit."""
    choices: tuple = ()
    """Allowed values (strings); empty: any value of the default's type."""
    low: float | None = None
    """Smallest allowed value (numbers)."""
    high: float | None = None
    """Largest allowed value (numbers)."""

    def validate(self, field: str, value):
        """``value`` converted to the option's type; our error naming ``field`` otherwise."""
        if self.choices:
            same_type = type(value) is type(self.choices[0])  # delay = true is not delay = 1
            check(same_type and value in self.choices, field, value, "one of " + ", ".join(map(str, self.choices)))
            return value
        if isinstance(self.default, float):
            ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
            rng = f"a number in [{self.low}, {self.high}]" if self.low is not None else "a number"
            check(ok, field, value, rng)
            value = float(value)
            check(
                (self.low is None or value >= self.low) and (self.high is None or value <= self.high), field, value, rng
            )
            return value
        check(isinstance(value, type(self.default)), field, value, f"a {type(self.default).__name__}")
        return value


@dataclass(frozen=True)
class Study:
    """What a sweep row runs."""

    name: str
    summary: str
    parameters: dict
    """Parameter name -> (default value, help): the values a sweep varies per row."""
    options: dict
    """Option name -> :class:`Option`."""
    metrics: tuple
    """Result columns of a row, in order."""
    run: Callable[[dict, dict], dict]
    """``run(parameters, options) -> {metric: value}``."""
    prepare: Callable[[dict], None] | None = None
    """``prepare(options)``, called once before the rows run (in the parent process, so that
    forked workers inherit its work, e.g. a controller design); raises our error early for
    options that cannot run."""
    check: Callable[[dict], None] | None = None
    """``check(options)``, called when the spec is read: our error for options that can never
    run together (so that a sweep never runs rows that are all invalid)."""
    bounds: dict = field(default_factory=dict)
    """Parameter name -> (low, high): the values a row may take."""


def nominal_sea(options: dict):
    """The nominal SEA of a row: the paper's, or that of the ``sea_params`` file (``--sea-params`` format)."""
    from ..drive.params_file import load_sea_file

    return load_sea_file(options["sea_params"], "options.sea_params")[0] if options.get("sea_params") else PAPER_SEA


def _law(options: dict):
    """The law for the nominal SEA (H-infinity designs are cached per process by seasim.design.laws)."""
    hinf = options["controller"] == "hinf"
    return force_law(
        options["controller"], options["weights"] if hinf else None, options["rate_hz"], nominal_sea(options)
    )


def _prepare_step(options: dict) -> None:
    _law(options)


def _check_step(options: dict) -> None:
    from ..rig.model import DEFAULT_TIMESTEP

    rate = options["rate_hz"]
    steps = 1.0 / (rate * DEFAULT_TIMESTEP)
    check(
        abs(steps - round(steps)) < 1e-9 and round(steps) >= 1,
        "options.rate_hz",
        rate,
        f"a rate dividing the {1 / DEFAULT_TIMESTEP:g} Hz physics rate (e.g. 1000, 2000, 2500, 5000, 10000)",
    )
    if options["controller"] == "hinf":
        from ..design.implement import check_rate

        check_rate(rate, "options.rate_hz")
    check(
        options["duration_s"] * rate >= 10,
        "options.duration_s",
        options["duration_s"],
        f"a duration of at least 10 control samples ({10 / rate:g} s at {rate:g} Hz)",
    )
    check(
        options["duration_s"] * rate <= 2_000_000,
        "options.duration_s",
        options["duration_s"],
        f"at most 2e6 control samples per row ({2e6 / rate:g} s at {rate:g} Hz)",
    )


def _run_step(params: dict, options: dict) -> dict:
    p = nominal_sea(options).scaled(m=params["m"], b=params["b"], k=params["k"]).validate()
    _, out = run_step(
        _law(options),
        p,
        options["step_N"],
        options["duration_s"],
        delay=options["delay"],
        integrator=options["integrator"],
        predict_lti=False,
    )
    return out


STEP = Study(
    name="step",
    summary="a force step on the fixed-load bench, SEA parameters m_m, b_m, K_s scaled by m, b, k",
    parameters={
        "m": (1.0, "scale of the motor mass m_m (1 = paper)"),
        "b": (1.0, "scale of the motor damping b_m (1 = paper)"),
        "k": (1.0, "scale of the spring stiffness K_s (1 = paper)"),
    },
    options={
        "controller": Option("pid", "force controller, designed for the nominal SEA", tuple(KINDS)),
        "weights": Option("paper", "H-infinity weight set (controller = hinf)", ("paper", "tuned")),
        "step_N": Option(10.0, "force step F_ref, N", low=-1000.0, high=1000.0),
        "duration_s": Option(0.4, "simulated time, s", low=0.01, high=60.0),
        "rate_hz": Option(SCENARIO_RATE_HZ, "control rate, Hz", low=1.0, high=1e5),
        "delay": Option(1, "computation delay, samples (0 or 1)", (0, 1)),
        "integrator": Option("implicitfast", "MuJoCo integrator", ("Euler", "implicitfast", "implicit", "RK4")),
        "sea_params": Option(
            "", "SEA parameter file of the nominal SEA (as examples/sea/paper.toml; empty: the paper's)"
        ),
    },
    metrics=("rise_time_s", "overshoot_pct", "settling_time_s", "final_value", "stable", "peak_motor_force_N"),
    run=_run_step,
    prepare=_prepare_step,
    check=_check_step,
    bounds={"m": (1e-3, 100.0), "b": (1e-3, 100.0), "k": (1e-3, 100.0)},
)

from .more_studies import make_studies  # noqa: E402  (after Study and Option, which it uses)

STUDIES = {s.name: s for s in (STEP, *make_studies(Study, Option))}
"""The sweepable studies by name."""


def get_study(name: str, field: str = "scenario") -> Study:
    """The study ``name``; an unknown name raises our error naming ``field`` and the known ones."""
    if name not in STUDIES:
        raise SeasimError(field, name, "one of " + ", ".join(STUDIES))
    return STUDIES[name]


def run_row(task: tuple) -> dict:
    """Run one sweep row: ``task = (study, parameters, options, metrics)``.

    Returns ``{metric: value}`` for the requested metrics plus ``status``: ``"ok"``, or
    ``"diverged: ..."`` (the simulation left the physical range) or ``"invalid: ..."`` (the row's
    parameters are not a valid SEA), with the metrics NaN. Other exceptions propagate.
    """
    name, params, options, metrics = task
    study = get_study(name)
    try:
        values = study.run(params, options)
        status = STATUS_OK
    except SimulationDiverged as exc:
        values, status = {}, f"diverged: {exc}"
    except SeasimError as exc:
        if exc.field == "options.controller":
            raise
        values, status = {}, f"invalid: {exc}"
    row = {m: values.get(m, float("nan")) for m in metrics}
    row["status"] = status
    return row
