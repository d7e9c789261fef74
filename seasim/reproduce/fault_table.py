"""Fault-injection table: H-infinity against the PID with each real-device fault on.

For every preset of :data:`seasim.controllers.faults.FAULT_PRESETS` and both controllers, the
``step_uncertainty`` metrics (nominal 10 N step: rise, overshoot, settling, stable; and
``corners_stable`` over the 8 corners of +-50 % in m_m, b_m, K_s) and the
``force_disturbance`` metrics (peak and RMS of F_ref - F_l over t_f +- 3 sigma), each a MuJoCo
run with :class:`~seasim.controllers.faults.FaultyController` between the sensors and the controller.
The runs go through :func:`seasim.sweep.run_many` (deterministic, seeded per task), so the table
is the same whatever the number of workers.
"""

from __future__ import annotations

import math

import numpy as np

from ..controllers.faults import FAULT_PRESETS
from ..controllers.registry import KINDS as REGISTERED_KINDS
from ..design.analysis import corner_scales
from ..design.laws import force_law
from ..errors import SimulationDiverged, check
from ..metrics import peak, rms
from ..params import PAPER_SEA, SEAParams
from ..rig.force_run import resolve_faults, run_force, step_task
from ..signals import PAPER_FORCE_TRAPEZOID, GaussianSine, trapezoid
from ..sweep import run_many

__all__ = ["fault_table", "fault_task", "disturbance_task", "CORNERS", "format_table"]

CORNERS = corner_scales()
KINDS = tuple(REGISTERED_KINDS)
"""The controller kinds the table compares: those registered when it is imported (hinf, pid)."""


def disturbance_task(
    kind: str, weights: str | None, rate_hz: float, faults=None, duration: float = 12.0, sea: SEAParams | None = None
) -> dict:
    """One ``force_disturbance`` run (paper Figures 10-11) with ``faults``: peak and RMS error in the window,
    on SEA ``sea`` (None: the paper's) with the controller designed for it."""
    dist = GaussianSine(50.0, 2.0).validate()
    n = int(round(duration * rate_hz))
    t = np.arange(n) / rate_hz
    sea = PAPER_SEA if sea is None else sea
    law = force_law(kind, weights, rate_hz, sea)
    try:
        tr = run_force(
            law, sea, trapezoid(t, PAPER_FORCE_TRAPEZOID), dist(t), predict_lti=False, faults=resolve_faults(faults)
        )
    except SimulationDiverged as exc:
        return {"peak_error_N": math.nan, "rms_error_N": math.nan, "diverged": str(exc)}
    e = tr["sea/F_ref_N"] - tr["sea/F_l_N"]
    lo, hi = dist.window
    win = (tr.t >= lo) & (tr.t <= hi)
    return {"peak_error_N": peak(e[win]), "rms_error_N": rms(e[win]), "diverged": None}


def fault_task(task: tuple) -> dict:
    """Top-level worker: ``("step", kind, weights, rate, scale, duration, faults, sea)`` or
    ``("disturbance", kind, weights, rate, faults, duration, sea)`` (``sea`` None or left out: the paper's SEA)."""
    if task[0] == "step":
        _, kind, weights, rate, scale, duration, faults, sea = (tuple(task) + (None,))[:8]
        try:
            r = step_task(kind, weights, rate, scale, duration, 10.0, False, faults, sea=sea)
        except SimulationDiverged as exc:
            return {
                "stable": False,
                "rise_time_s": math.nan,
                "overshoot_pct": math.nan,
                "settling_time_s": math.nan,
                "diverged": str(exc),
            }
        r["diverged"] = None
        return r
    _, kind, weights, rate, faults, duration, sea = (tuple(task) + (None,))[:7]
    return disturbance_task(kind, weights, rate, faults, duration, sea)


def fault_table(
    weights: str,
    rate_hz: float,
    quick: bool = True,
    workers: int | None = None,
    presets=None,
    sea: SEAParams | None = None,
) -> dict:
    """Step and disturbance metrics of both controllers with each fault preset on.

    Parameters
    ----------
    weights : str
        H-infinity weight set (``"paper"`` or ``"tuned"``).
    rate_hz : float
        Control rate, Hz.
    quick : bool
        Shorter runs: 0.25 s steps (instead of 0.5 s) and the disturbance run cut to 0 .. 8 s
        (the metric window t_f +- 3 sigma = 2 .. 8 s is whole in both).
    workers : int, optional
        Processes for :func:`seasim.sweep.run_many` (1: in this process).
    presets : sequence of str, optional
        Names in :data:`~seasim.controllers.faults.FAULT_PRESETS` (default: all, ``"none"`` first).
    sea : SEAParams, optional
        Nominal SEA of the runs and the designs (default: the paper's; ``seasim reproduce --sea-params``).

    Returns
    -------
    dict
        ``{"weights", "rate_hz", "quick", "faults": {preset: SensorFaults.to_dict()},
        "rows": {preset: {"hinf"|"pid": {"rise_time_s", "overshoot_pct", "settling_time_s", "stable",
        "corners_stable", "corners_stable_count", "peak_error_N", "rms_error_N", "diverged"}}}}``;
        ``diverged`` lists the runs that stopped with :class:`~seasim.errors.SimulationDiverged`.
    """

    names = list(presets) if presets is not None else list(FAULT_PRESETS)
    for name in names:
        check(name in FAULT_PRESETS, "fault preset", name, "one of " + ", ".join(FAULT_PRESETS))
    step_s, dist_s = (0.25, 8.0) if quick else (0.5, 12.0)
    tasks, index = [], []
    for name in names:
        for kind in KINDS:
            w = weights if kind == "hinf" else None
            for scale in [(1.0, 1.0, 1.0)] + CORNERS:
                tasks.append(("step", kind, w, float(rate_hz), scale, step_s, name, sea))
                index.append((name, kind, "step"))
            tasks.append(("disturbance", kind, w, float(rate_hz), name, dist_s, sea))
            index.append((name, kind, "disturbance"))
    results = run_many(fault_task, tasks, workers=workers, progress=False, desc="fault runs")
    rows: dict = {name: {kind: {"steps": [], "dist": None} for kind in KINDS} for name in names}
    for (name, kind, what), r in zip(index, results):
        if what == "step":
            rows[name][kind]["steps"].append(r)
        else:
            rows[name][kind]["dist"] = r
    table = {}
    for name in names:
        table[name] = {}
        for kind in KINDS:
            steps, dist = rows[name][kind]["steps"], rows[name][kind]["dist"]
            nom, corners = steps[0], steps[1:]
            diverged = [r["diverged"] for r in steps + [dist] if r.get("diverged")]
            table[name][kind] = {
                "rise_time_s": float(nom["rise_time_s"]),
                "overshoot_pct": float(nom["overshoot_pct"]),
                "settling_time_s": float(nom["settling_time_s"]),
                "stable": bool(nom["stable"]),
                "corners_stable": bool(all(c["stable"] for c in corners)),
                "corners_stable_count": int(sum(bool(c["stable"]) for c in corners)),
                "peak_error_N": float(dist["peak_error_N"]),
                "rms_error_N": float(dist["rms_error_N"]),
                "diverged": diverged,
            }
    return {
        "weights": weights,
        "rate_hz": float(rate_hz),
        "quick": bool(quick),
        "step_duration_s": step_s,
        "disturbance_duration_s": dist_s,
        "faults": {name: FAULT_PRESETS[name].to_dict() for name in names},
        "rows": table,
    }


def format_table(result: dict) -> str:
    """The table of :func:`fault_table` as Markdown (one row per fault and controller)."""
    lines = [
        "| fault | controller | rise [ms] | overshoot [%] | settling [ms] | stable | corners stable "
        "| disturbance peak err [N] | RMS err [N] |",
        "|" + "---|" * 9,
    ]
    for name, by_kind in result["rows"].items():
        for kind, r in by_kind.items():
            lines.append(
                f"| {name} | {kind} | {1e3 * r['rise_time_s']:.2f} | {r['overshoot_pct']:.1f} | "
                f"{1e3 * r['settling_time_s']:.1f} | {r['stable']} | {r['corners_stable_count']}/8 | "
                f"{r['peak_error_N']:.3f} | {r['rms_error_N']:.3f} |"
            )
    return "\n".join(lines) + "\n"
