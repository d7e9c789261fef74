"""Controller files: a designed controller as versioned JSON.

Format ``seasim-controller`` version 1 (one JSON object)::

    format, version, kind, rate_hz, dt, inputs, outputs,
    runtime:    {A, B, C, D}   discrete controller (signals -> F_m), what the runtime loads
    discrete:   {A, B, C, D}   discrete controller on the error
    reduced:    {A, B, C, D}   continuous reduced controller on the error
    continuous: {A, B, C, D}   continuous controller from synthesis (full order)
    gamma, params (SEAParams), weights (Weights), impedance (ImpedanceSpec or null),
    synthesis, report

Python's ``json`` writes floats with ``repr``, so the matrices round-trip bit for bit. Files are
written atomically (:func:`seasim.atomic.write_json`).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import control
import numpy as np

from ..atomic import read_limited, write_json
from ..errors import SeasimError, check
from ..params import SEAParams
from .controller import RUNTIME_INPUTS, ControllerDesign
from .evaluation import clean
from .impedance import ImpedanceSpec
from .weights import Weights

__all__ = ["FORMAT", "VERSION", "save_controller", "load_controller", "design_to_dict", "design_from_dict"]

FORMAT = "seasim-controller"
VERSION = 1


def _mat(m: np.ndarray) -> list[list[float]]:
    return [[float(x) for x in row] for row in np.atleast_2d(np.asarray(m, dtype=float))]


def _ss_dict(sys: control.LTI) -> dict[str, Any]:
    s = control.ss(sys)
    n, m, p = s.nstates, s.ninputs, s.noutputs
    return {
        "A": _mat(s.A) if n else [],
        "B": _mat(s.B) if n else [],
        "C": _mat(s.C) if n else [],
        "D": _mat(s.D),
        "n": n,
        "m": m,
        "p": p,
    }


MAX_STATES = 200
"""Largest controller order a file may hold (a bound on the work of loading it)."""


def _ss_from(
    d: dict,
    dt: float,
    field: str,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
) -> control.StateSpace:
    check(isinstance(d, dict), field, type(d).__name__, "a state-space object with n, m, p, A, B, C, D")
    for key in ("n", "m", "p"):
        v = d.get(key)
        check(
            isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= MAX_STATES,
            f"{field}.{key}",
            v,
            f"an integer in [0, {MAX_STATES}]",
        )
    try:
        n, m, p = int(d["n"]), int(d["m"]), int(d["p"])
        a = np.array(d["A"], dtype=float).reshape(n, n)
        b = np.array(d["B"], dtype=float).reshape(n, m)
        c = np.array(d["C"], dtype=float).reshape(p, n)
        dd = np.array(d["D"], dtype=float).reshape(p, m)
    except (KeyError, TypeError, ValueError) as exc:
        raise SeasimError(field, "…", f"a state-space object with n, m, p, A, B, C, D ({exc})") from None
    for name, mat in (("A", a), ("B", b), ("C", c), ("D", dd)):
        check(bool(np.all(np.isfinite(mat))), f"{field}.{name}", "…", "finite numbers (no NaN or Inf)")
        check(bool(np.all(np.abs(mat) <= 1e150)), f"{field}.{name}", "…", "numbers of magnitude <= 1e150")
    if n:
        poles = np.linalg.eigvals(a)
        if dt:
            radius = float(np.max(np.abs(poles)))
            check(
                radius <= 1.0 + 1e-12,
                f"{field}.A",
                f"spectral radius {radius:.6g}",
                "a stable discrete controller (every pole inside the unit circle)",
            )
        else:
            worst = float(np.max(poles.real))
            check(
                worst <= 1e-9 * max(1.0, float(np.max(np.abs(poles)))),
                f"{field}.A",
                f"pole real part {worst:.6g}",
                "a stable continuous controller (every pole in the left half-plane)",
            )
    kw: dict[str, list[str]] = {}
    if inputs:
        kw["inputs"] = list(inputs)
    if outputs:
        kw["outputs"] = list(outputs)
    return control.ss(a, b, c, dd, dt, **kw)


def design_to_dict(d: ControllerDesign) -> dict:
    """The JSON object of :data:`FORMAT` for ``d``."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "kind": d.kind,
        "rate_hz": d.rate_hz,
        "dt": d.dt,
        "inputs": list(d.inputs),
        "outputs": ["F_m"],
        "units": {"inputs": ["N", "N"] if d.kind == "force" else ["m", "m", "N"], "outputs": ["N"]},
        "computation_delay_included": False,
        "runtime": _ss_dict(d.runtime),
        "discrete": _ss_dict(d.k_discrete),
        "reduced": _ss_dict(d.k_reduced),
        "continuous": _ss_dict(d.k_full),
        "gamma": d.gamma,
        "params": d.params.to_dict(),
        "weights": d.weights.to_dict(),
        "impedance": d.spec.to_dict() if d.spec is not None else None,
        "synthesis": clean(d.synthesis),
        "report": d.report,
    }


def design_from_dict(data: dict) -> ControllerDesign:
    """Inverse of :func:`design_to_dict`; a wrong format, version, a missing or mistyped field, a
    non-finite or unstable controller raises our error naming the field."""
    check(isinstance(data, dict), "controller file", type(data).__name__, "a JSON object")
    try:
        d = _design_from_dict(data)
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        if isinstance(exc, SeasimError):
            raise
        what = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        raise SeasimError(
            "controller file",
            type(exc).__name__,
            f"every field of format '{FORMAT}' version {VERSION} with its type ({' '.join(str(what).split())[:160]})",
        ) from None
    if d.kind == "force":
        from .analysis import is_stable
        from .prediction import sampled_force_loop

        check(
            is_stable(sampled_force_loop(d.params, d.runtime)),
            "runtime",
            "…",
            "a controller that stabilises the sampled loop of the file's SEA (params)",
        )
    return d


def _design_from_dict(data: dict) -> ControllerDesign:
    check(data.get("format") == FORMAT, "format", data.get("format"), f"'{FORMAT}'")
    check(data.get("version") == VERSION, "version", data.get("version"), f"{VERSION}")
    # JSON values, each checked before it is used
    kind: Any = data.get("kind")
    check(kind in RUNTIME_INPUTS, "kind", kind, "one of force, impedance")
    rate: Any = data.get("rate_hz")
    check(
        isinstance(rate, (int, float)) and not isinstance(rate, bool) and math.isfinite(rate) and 1 <= rate <= 1e6,
        "rate_hz",
        rate,
        "a rate in [1, 1e6] Hz",
    )
    dt = 1.0 / rate
    check(abs(float(data.get("dt", dt)) - dt) <= 1e-15 * max(1.0, dt), "dt", data.get("dt"), f"1/rate_hz = {dt!r}")
    gamma = data.get("gamma")
    check(
        isinstance(gamma, (int, float)) and not isinstance(gamma, bool) and math.isfinite(gamma) and gamma > 0,
        "gamma",
        gamma,
        "a finite number > 0",
    )
    spec = ImpedanceSpec.from_dict(data["impedance"]) if data.get("impedance") is not None else None
    check(kind == "force" or spec is not None, "impedance", None, "an ImpedanceSpec object for kind impedance")
    return ControllerDesign(
        kind=kind,
        params=SEAParams.from_dict(data["params"]),
        weights=Weights.from_dict(data["weights"]),
        rate_hz=float(rate),
        gamma=float(data["gamma"]),
        k_full=_ss_from(data["continuous"], 0, "continuous"),
        k_reduced=_ss_from(data["reduced"], 0, "reduced"),
        k_discrete=_ss_from(data["discrete"], dt, "discrete"),
        runtime=_ss_from(data["runtime"], dt, "runtime", RUNTIME_INPUTS[kind], ["F_m"]),
        spec=spec,
        synthesis=dict(data.get("synthesis") or {}),
        report=data.get("report"),
    )


def save_controller(d: ControllerDesign, path: os.PathLike) -> Path:
    """Write ``d`` to ``path`` as JSON (atomically)."""
    return write_json(path, design_to_dict(d))


def load_controller(path: os.PathLike) -> ControllerDesign:
    """Read a controller file; unreadable or malformed files raise :class:`~seasim.errors.SeasimError`."""
    path = Path(path)
    raw = read_limited(path, "controller file", MAX_FILE_BYTES, "a readable JSON file")
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        why = " ".join(str(exc).split())[:160] if not isinstance(exc, RecursionError) else "nested too deeply"
        raise SeasimError("controller file", str(path), f"a readable JSON file ({why})") from None
    return design_from_dict(data)


MAX_FILE_BYTES = 20_000_000
"""Largest controller file read, bytes."""
