"""What every scenario is made of: its options, its result, and the :class:`Scenario` record."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..errors import SeasimError, check
from ..trace import Trace, parquet_available
from ..viz.options import VideoOptions
from ..viz.plotting import FIGURE_FORMATS
from .cli_options import check_finite, flag_of, opt, options_class

__all__ = [
    "ScenarioOptions",
    "ScenarioResult",
    "Scenario",
    "prepare",
    "MAX_CONTROL_SAMPLES",
    "check_rate",
    "check_samples",
]

TRACE_FORMATS = ("npz", "csv", "parquet")
NATIVE_MODES = ("auto", "on", "off")

MAX_CONTROL_SAMPLES = 2_000_000
"""Most control samples (duration x rate) one simulated run may take: about a minute of wall time at the
exo's cost per step; larger runs are refused before they start."""


@options_class
class ScenarioOptions(VideoOptions):
    """Options every scenario takes: where its outputs go, the trace format, state logging, video and rerun."""

    out: Path | None = opt(None, "output folder (default: out/<scenario>)")
    trace_format: str = opt(
        "npz",
        "trace file format (csv: plain, metadata in <name>.meta.json; parquet: needs pyarrow)",
        choices=TRACE_FORMATS,
    )
    log_states: bool = opt(False, "record the controller's states in the trace (implied by --rerun, --rerun-save)")
    native: str = opt(
        "auto", "control callback in C (auto: when a C compiler is found; on; off: Python)", choices=NATIVE_MODES
    )
    figure_format: str = opt("png", "figure file format (pdf and svg: vector)", choices=FIGURE_FORMATS)
    sea_params: Path | None = opt(
        None,
        "SEA parameter file (.toml; every SEAParams and drive field, as "
        "examples/sea/paper.toml; default: the paper's SEA)",
        metavar="FILE.toml",
    )

    SEA_PARAMS_NOTE = None
    """Why this scenario cannot take ``--sea-params`` (None: it can)."""

    def validate(self):
        """Check every field; returns ``self``. Subclasses extend it (``super().validate()``)."""
        VideoOptions.validate(self)
        check(self.native in NATIVE_MODES, "--native", self.native, "one of auto, on, off")
        check(self.figure_format in FIGURE_FORMATS, "--figure-format", self.figure_format, "one of png, pdf, svg")
        check(self.trace_format in TRACE_FORMATS, "--trace-format", self.trace_format, "one of npz, csv, parquet")
        check(
            self.trace_format != "parquet" or parquet_available(),
            "--trace-format",
            self.trace_format,
            "npz or csv (parquet needs pyarrow: pip install pyarrow)",
        )
        check(self.out is None or isinstance(self.out, (str, Path)), "--out", self.out, "a folder path")
        if self.sea_params is not None:
            check(
                self.SEA_PARAMS_NOTE is None, "--sea-params", str(self.sea_params), f"not given: {self.SEA_PARAMS_NOTE}"
            )
            self.sea_setup()
        for name in ("log_states", "overlay", "rerun"):
            check(isinstance(getattr(self, name), bool), flag_of(name), getattr(self, name), "True or False")
        return self

    def sea_setup(self) -> tuple:
        """``(label, SEAParams, DriveParams)`` of the run: ``--sea-params FILE``, else the paper's SEA
        (:func:`seasim.drive.presets.resolve_sea`, the one path of every command)."""
        from ..drive.presets import resolve_sea

        return resolve_sea("paper", self.sea_params)

    def run_notes(self) -> dict:
        """Metrics the options add to every run's ``metrics.json`` (the SEA file, a controller file)."""
        return {"sea_params": str(self.sea_params)} if self.sea_params is not None else {}

    def duration_s(self) -> float | None:
        """Simulated time of the filmed run, s (None: not known before the run)."""
        return None


def check_rate(options, low: float = 10.0, high: float = 1e5) -> None:
    """``--rate`` finite and in [low, high] Hz."""
    check_finite(options, "rate")
    check(low <= options.rate <= high, "--rate", options.rate, f"a control rate in [{low:g}, {high:g}] Hz")


def check_samples(option: str, value, seconds: float, rate: float, limit: int = MAX_CONTROL_SAMPLES) -> None:
    """Refuse a run of ``seconds`` at ``rate`` with more than ``limit`` control samples, naming ``option``."""
    if not math.isfinite(seconds * rate) or seconds * rate > limit:
        raise SeasimError(
            option,
            value,
            f"a run of at most {limit} control samples (duration x rate; here {seconds:g} s x {rate:g} Hz)",
        )


@dataclass
class ScenarioResult:
    """What a scenario produced: traces (saved by the runner), metrics, figures."""

    traces: dict[str, Trace] = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    figures: list[Path] = field(default_factory=list)
    media: list[Path] = field(default_factory=list)
    """Video and rerun files written (filled by :func:`seasim.scenarios.run_scenario`)."""
    tables: dict[str, str] = field(default_factory=dict)
    """Name -> CSV text of per-run result rows (e.g. a Monte Carlo), saved as ``<name>.csv``."""


@dataclass(frozen=True)
class Scenario:
    """A scenario: its name, one-line summary, options class and ``run(options, out, observers)``.

    ``run`` computes the runs and writes the figures into ``out``; it returns a
    :class:`ScenarioResult` whose traces and metrics :func:`seasim.scenarios.run_scenario` saves.
    """

    name: str
    summary: str
    options: type
    run: Callable[..., ScenarioResult]
    headline: tuple[str, ...] = ()
    """The metrics the command line prints, in this order: dotted keys of ``metrics.json``, ``*``
    matching any part (``"*.overshoot_pct"``: every controller's). Empty: the first scalar
    metrics. The rest are counted, and all are in ``metrics.json``."""


def prepare(options, cls: type, out, name: str):
    """``(options, out)`` of a scenario's ``run``: the validated options (``cls()`` for None) and the
    output folder (``out``, else ``options.out``, else ``out/<name>``), made if missing."""
    options = cls() if options is None else options
    if not isinstance(options, cls):
        raise SeasimError(f"{name} options", type(options).__name__, f"a {cls.__name__} (seasim.scenarios.{name})")
    options.validate()
    out = Path(out) if out is not None else Path(options.out) if options.out is not None else Path("out") / name
    out.mkdir(parents=True, exist_ok=True)
    return options, out
