"""The sweep file: a TOML description of a study of many runs, validated field by field.

Example (``docs/performance.md`` has the full reference)::

    scenario = "step"            # a study of seasim.sweep.studies.STUDIES
    seed = 7                     # integer >= 0
    samples = 64                 # random draws per grid point (integer >= 1)
    metrics = ["rise_time_s", "overshoot_pct", "settling_time_s"]   # default: all of the study's

    [options]                    # fixed for every row
    controller = "pid"
    duration_s = 0.4

    [parameters]                 # varied per row; a parameter left out keeps its default
    m = { distribution = "uniform", low = 0.5, high = 1.5 }
    b = { distribution = "normal", mean = 1.0, std = 0.2, low = 0.5, high = 1.5 }
    k = { distribution = "grid", values = [0.5, 1.0, 1.5] }

Rows are the Cartesian product of the grids (in parameter-name order) times ``samples`` draws.
Every mistake raises :class:`~seasim.errors.SeasimError` naming the field
(``parameters.m.low``) and what is allowed.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

from ..atomic import read_limited
from ..errors import SeasimError, check
from .studies import get_study

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    try:
        import tomli as tomllib
    except ModuleNotFoundError:
        tomllib = None

__all__ = [
    "Distribution",
    "SweepSpec",
    "load_spec",
    "parse_spec",
    "DISTRIBUTIONS",
    "TOP_LEVEL_KEYS",
    "MAX_ROWS",
    "MAX_GRID_VALUES",
    "MAX_SPEC_BYTES",
]

DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "grid": ("values",),
    "constant": ("value",),
}
"""Distribution name -> its required fields (``normal`` also takes optional ``low``/``high`` bounds)."""

_OPTIONAL = {"normal": ("low", "high")}

TOP_LEVEL_KEYS = ("scenario", "seed", "samples", "metrics", "options", "parameters")

MAX_ROWS = 100_000
"""Most rows a sweep may have (grid points x samples): a bound on the work and memory of one sweep."""

MAX_GRID_VALUES = 10_000
"""Most values one grid may list."""

MAX_SPEC_BYTES = 1_000_000
"""Largest sweep file read, bytes."""

MAX_SEED = 2**63 - 1


def _number(field: str, value, allowed: str = "a finite number") -> float:
    check(
        isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value), field, value, allowed
    )
    return float(value)


@dataclass(frozen=True)
class Distribution:
    """How one parameter varies across rows."""

    kind: str
    """One of :data:`DISTRIBUTIONS`."""
    args: tuple
    """``(low, high)``, ``(mean, std, low, high)`` (bounds may be -inf/inf), ``(values...)`` or ``(value,)``."""

    @property
    def is_grid(self) -> bool:
        return self.kind == "grid"

    def draw(self, rng) -> float:
        """One value from ``rng`` (a :class:`numpy.random.Generator`); grids and constants draw nothing."""
        if self.kind == "uniform":
            low, high = self.args
            return float(rng.uniform(low, high))
        if self.kind == "normal":
            mean, std, low, high = self.args
            for _ in range(10_000):  # truncated normal by rejection
                x = float(rng.normal(mean, std))
                if low <= x <= high:
                    return x
            raise SeasimError("normal distribution bounds", (low, high), "bounds that hold some probability")
        return float(self.args[0])

    @classmethod
    def parse(cls, field: str, value) -> "Distribution":
        """From the spec's table (or a bare number: a constant)."""
        if not isinstance(value, dict):
            return cls("constant", (_number(field, value, "a number or a table with a distribution"),))
        kind = value.get("distribution")
        check(
            isinstance(kind, str) and kind in DISTRIBUTIONS,
            f"{field}.distribution",
            kind,
            "one of " + ", ".join(DISTRIBUTIONS),
        )
        required, optional = DISTRIBUTIONS[kind], _OPTIONAL.get(kind, ())
        for key in value:
            check(
                key in ("distribution",) + required + optional,
                f"{field}.{key}",
                value[key],
                f"the fields of a {kind} distribution: " + ", ".join(required + optional),
            )
        for key in required:
            check(
                key in value,
                f"{field}.{key}",
                None,
                f"a value (a {kind} distribution needs " + ", ".join(required) + ")",
            )
        if kind == "grid":
            values = value["values"]
            check(
                isinstance(values, list) and 1 <= len(values) <= MAX_GRID_VALUES,
                f"{field}.values",
                values,
                f"a non-empty list of at most {MAX_GRID_VALUES} numbers",
            )
            return cls("grid", tuple(_number(f"{field}.values", v) for v in values))
        if kind == "constant":
            return cls("constant", (_number(f"{field}.value", value["value"]),))
        if kind == "uniform":
            low, high = _number(f"{field}.low", value["low"]), _number(f"{field}.high", value["high"])
            check(low < high, f"{field}.high", high, f"a number > low = {low}")
            check(math.isfinite(high - low), f"{field}.high", high, f"a number with high - low finite (low = {low})")
            return cls("uniform", (low, high))
        mean, std = _number(f"{field}.mean", value["mean"]), _number(f"{field}.std", value["std"])
        check(std > 0, f"{field}.std", std, "a number > 0")
        low = _number(f"{field}.low", value.get("low", -math.inf), "a number") if "low" in value else -math.inf
        high = _number(f"{field}.high", value.get("high", math.inf), "a number") if "high" in value else math.inf
        check(low < high, f"{field}.high", high, f"a number > low = {low}")
        cdf = [
            0.5 * math.erfc(-(x - mean) / (std * math.sqrt(2))) if math.isfinite(x) else float(x > 0)
            for x in (low, high)
        ]
        check(
            cdf[1] - cdf[0] >= 1e-3,
            f"{field}.low",
            low,
            f"bounds holding at least 0.1 % of the normal "
            f"distribution's probability (mean {mean}, std {std}, high {high})",
        )
        return cls("normal", (mean, std, low, high))

    def support(self) -> tuple[float, float]:
        """Smallest and largest value this distribution can give (inf for an unbounded normal)."""
        if self.kind == "normal":
            return self.args[2], self.args[3]
        if self.kind == "uniform":
            return self.args
        return min(self.args), max(self.args)

    def to_dict(self) -> dict:
        names = {"uniform": ("low", "high"), "normal": ("mean", "std", "low", "high"), "constant": ("value",)}
        if self.kind == "grid":
            return {"distribution": "grid", "values": list(self.args)}
        return {
            "distribution": self.kind,
            **{k: (v if math.isfinite(v) else str(v)) for k, v in zip(names[self.kind], self.args)},
        }


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file."""

    scenario: str
    """Study name (:data:`seasim.sweep.studies.STUDIES`)."""
    seed: int
    """Base seed; row (g, s) draws from ``numpy.random.default_rng([seed, g, s])``."""
    samples: int
    """Random draws per grid point."""
    metrics: tuple
    """Result columns kept, in order."""
    options: dict
    """Study options, all of them (defaults filled in)."""
    parameters: dict
    """Parameter name -> :class:`Distribution`, all of the study's (defaults as constants)."""
    source: str = ""
    """Where the spec came from (a path), for messages."""

    def to_dict(self) -> dict:
        """Canonical plain form (what the fingerprint hashes)."""
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "samples": self.samples,
            "metrics": list(self.metrics),
            "options": dict(self.options),
            "parameters": {k: d.to_dict() for k, d in self.parameters.items()},
        }

    @property
    def fingerprint(self) -> str:
        """SHA-256 of :meth:`to_dict`: a resumed sweep must have the same one."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def parameter_names(self) -> tuple:
        return tuple(self.parameters)

    @property
    def grid_points(self) -> list[tuple]:
        """Every combination of the grid values, in parameter-name order (``[()]`` without grids)."""
        points = [()]
        for name, dist in self.parameters.items():
            if dist.is_grid:
                points = [p + ((name, v),) for p in points for v in dist.args]
        return points

    @property
    def n_rows(self) -> int:
        n = self.samples
        for dist in self.parameters.values():
            if dist.is_grid:
                n *= len(dist.args)
        return n

    def rows(self) -> list[dict]:
        """Every row: ``{"index", "grid", "sample", <parameter>: value...}``, in index order.

        The draws of row (g, s) come from their own generator seeded with ``[seed, g, s]``, one
        value per random parameter in name order: a row never depends on which worker runs it,
        nor on how many samples the sweep has.
        """
        import numpy as np

        out = []
        for g, point in enumerate(self.grid_points):
            fixed = dict(point)
            for s in range(self.samples):
                rng = np.random.default_rng([self.seed, g, s])
                row = {"index": len(out), "grid": g, "sample": s}
                for name, dist in self.parameters.items():
                    row[name] = fixed[name] if dist.is_grid else dist.draw(rng)
                out.append(row)
        return out


def parse_spec(data: dict, source: str = "") -> SweepSpec:
    """Validate a spec already read from TOML (a dict) into a :class:`SweepSpec`."""
    check(isinstance(data, dict), "sweep file", type(data).__name__, "a TOML table")
    for key in data:
        check(key in TOP_LEVEL_KEYS, key, data[key], "a known key: " + ", ".join(TOP_LEVEL_KEYS))
    check("scenario" in data, "scenario", None, "a study name (it is required)")
    check(isinstance(data["scenario"], str), "scenario", data["scenario"], "a study name (a string)")
    study = get_study(data["scenario"], "scenario")
    seed = data.get("seed", 0)
    check(
        isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed <= MAX_SEED,
        "seed",
        seed,
        "an integer in [0, 2**63 - 1]",
    )
    samples = data.get("samples", 1)
    check(
        isinstance(samples, int) and not isinstance(samples, bool) and 1 <= samples <= MAX_ROWS,
        "samples",
        samples,
        f"an integer in [1, {MAX_ROWS}]",
    )
    metrics = data.get("metrics", list(study.metrics))
    check(
        isinstance(metrics, list) and len(metrics) >= 1,
        "metrics",
        metrics,
        "a non-empty list of: " + ", ".join(study.metrics),
    )
    for m in metrics:
        check(isinstance(m, str) and m in study.metrics, "metrics", m, "names among: " + ", ".join(study.metrics))
    check(len(set(metrics)) == len(metrics), "metrics", metrics, "names listed once each")
    raw_options = data.get("options", {})
    check(isinstance(raw_options, dict), "options", raw_options, "a table of study options")
    options = {}
    for name in raw_options:
        check(
            name in study.options,
            f"options.{name}",
            raw_options[name],
            f"an option of the {study.name!r} study: " + ", ".join(study.options),
        )
    for name, opt in study.options.items():
        options[name] = opt.validate(f"options.{name}", raw_options[name]) if name in raw_options else opt.default
    raw_params = data.get("parameters", {})
    check(isinstance(raw_params, dict), "parameters", raw_params, "a table of parameter distributions")
    for name in raw_params:
        check(
            name in study.parameters,
            f"parameters.{name}",
            raw_params[name],
            f"a parameter of the {study.name!r} study: " + ", ".join(study.parameters),
        )
    parameters = {}
    for name in sorted(study.parameters):
        if name in raw_params:
            parameters[name] = Distribution.parse(f"parameters.{name}", raw_params[name])
        else:
            parameters[name] = Distribution("constant", (float(study.parameters[name][0]),))
        lo, hi = study.bounds.get(name, (-math.inf, math.inf))
        low, high = parameters[name].support()
        if parameters[name].kind == "normal":
            low = high = parameters[name].args[0]  # unbounded draws outside: rows marked invalid
            for x in parameters[name].args[2:]:
                if math.isfinite(x):
                    low, high = min(low, x), max(high, x)
        check(
            lo <= low and high <= hi,
            f"parameters.{name}",
            raw_params.get(name),
            f"values in [{lo:g}, {hi:g}] ({study.parameters[name][1]})",
        )
    spec = SweepSpec(study.name, seed, samples, tuple(metrics), options, parameters, source)
    check(
        spec.n_rows <= MAX_ROWS,
        "samples",
        samples,
        f"a sweep of at most {MAX_ROWS} rows (grid points x "
        f"samples; this one has {spec.n_rows}): split it into several sweeps",
    )
    if study.check is not None:
        study.check(options)
    return spec


def load_spec(path) -> SweepSpec:
    """Read and validate the sweep file ``path`` (TOML)."""
    path = Path(path)
    raw = read_limited(path, "sweep file", MAX_SPEC_BYTES, "a readable TOML file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SeasimError("sweep file", str(path), "a UTF-8 text file (TOML); this one is binary") from None
    if tomllib is None:  # pragma: no cover - Python 3.10 without tomli
        raise SeasimError("sweep file", str(path), "Python >= 3.11 (tomllib) or the tomli package to read TOML")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SeasimError("sweep file", str(path), f"valid TOML ({' '.join(str(exc).split())})") from None
    except RecursionError:
        raise SeasimError("sweep file", str(path), "TOML nested at most a few hundred levels deep") from None
    return parse_spec(data, str(path))
