"""MuJoCo cross-checks of the mu analysis (issue 15, point 3).

- :func:`margin_crosscheck`: the lower bound's destabilising parameter set ``worst_params``,
  scaled just inside (``1 - eps``) and just past (``1 + eps``) the margin, run on the MuJoCo rig
  (a small step; force: fixed load, impedance: free load with the parameters' load mass and
  environment stiffness). The growth rate of the oscillation is measured from the trace (the
  envelope of the sample-to-sample differences in two windows) and compared with the exact
  sampled loop's prediction; a divergence diagnosed by the runtime
  (:class:`~seasim.errors.SimulationDiverged`) counts as unstable.
- :func:`monte_carlo`: ``n`` plants drawn uniformly from the box (seeded), each a short MuJoCo
  run; a run is unstable if it diverges or its oscillation grows (same measure). The parallel
  map is passed in (the command passes the sweep engine's :func:`seasim.sweep.engine.run_many`;
  the rig layer does not import the sweep package above it).

Both are MuJoCo physics (the real rig model), not the LTI model; the LTI numbers sit beside them.
"""

from __future__ import annotations

import math

import control
import numpy as np

from ..design.blas import single_thread
from ..design.robust.loop import sampled_stability
from ..errors import SimulationDiverged

__all__ = ["growth_rate", "run_plant", "margin_crosscheck", "monte_carlo", "EPS_LIST", "robust_report"]

EPS_LIST = (0.03, 0.1, 0.2)
"""Relative steps inside / past the lower-bound margin tried by :func:`margin_crosscheck`, dimensionless."""


def growth_rate(t: np.ndarray, y: np.ndarray) -> float:
    """Exponential growth rate (1/s) of the oscillation in ``y``: log of the ratio of max|diff y| in
    the windows [0.75 T, T] and [0.3 T, 0.55 T] over the distance of their centres (0.45 T)."""
    dy = np.abs(np.diff(np.asarray(y, float)))
    n = dy.size
    a1 = float(np.max(dy[int(0.3 * n) : int(0.55 * n)]))
    a2 = float(np.max(dy[int(0.75 * n) :]))
    span = 0.45 * (t[-1] - t[0])
    if a1 <= 0 or a2 <= 0:
        return -math.inf if a2 <= 0 else math.inf
    return math.log(a2 / a1) / span


def run_plant(kind: str, runtime, spec, p, duration: float, rate_hz: float) -> dict:
    """One short MuJoCo run of the runtime controller on the rig with parameters ``p``.

    force: 1 N step of F_ref; impedance: 1 mm step of x_ref. Returns the measured growth rate of
    F_l (force) / x_l (impedance), whether the runtime diagnosed a divergence, and the final value.
    """
    n = max(int(round(duration * rate_hz)), 10)
    try:
        if kind == "force":
            from ..controllers.laws import ForceLaw
            from .force_run import run_force

            law = ForceLaw("hinf", "robust-check", float(rate_hz), runtime)
            tr = run_force(law, p, np.full(n, 1.0), predict_lti=False)
            y = tr["sea/F_l_N"]
        else:
            from ..controllers.laws import ImpedanceLaw

            law = ImpedanceLaw("hinf", "robust-check", float(rate_hz), runtime, spec)
            tr = _impedance_run(law, n, p)
            y = tr["sea/x_l_m"]
    except SimulationDiverged as exc:
        return {
            "diverged": True,
            "diagnosis": str(exc).splitlines()[0][:200],
            "growth_per_s": math.inf,
            "unstable": True,
        }
    g = growth_rate(tr.t, y)
    return {
        "diverged": False,
        "diagnosis": None,
        "growth_per_s": g,
        "unstable": bool(g > 0),
        "final_value": float(y[-1]),
    }


def _impedance_run(law, n, p):
    """The impedance rig run without the LTI prediction (it is not needed here)."""
    from ..runtime import SEAChannels, simulate
    from .impedance_run import DISTURBANCE_AT
    from .model import RigOptions, load_rig

    model = load_rig(p, RigOptions(load="free"))
    channels = SEAChannels.from_model(model, disturbance=DISTURBANCE_AT["input"])
    return simulate(
        model,
        law.runtime(channels.n),
        n / law.rate_hz,
        law.rate_hz,
        {"x_ref": np.full(n, 1e-3)},
        channels=channels,
        delay_samples=1,
        max_power_W=(p.f_max * p.v_max),
    )


def _pick_eps(up, parts, worst_delta, delay_samples, eps_list):
    """Smallest eps whose predicted growth rates, inside and past, are both at least 0.5 1/s in size."""
    rate = 1.0 / parts["dt"]
    room = up.max_scale(worst_delta)  # beyond this multiple some parameter is <= 0
    eps_list = [e for e in eps_list if 1.0 + e < 0.999 * room] or [min(eps_list[0], 0.5 * (room - 1.0))]
    for eps in eps_list:
        sig = [
            math.log(sampled_stability(up, parts, [f * x for x in worst_delta], delay_samples)[0]) * rate
            for f in (1.0 - eps, 1.0 + eps)
        ]
        if min(abs(x) for x in sig) >= 0.5:
            return eps
    return eps_list[-1]


def margin_crosscheck(
    kind: str, runtime, spec, up, parts, worst_delta, eps_list=EPS_LIST, delay_samples: int = 1
) -> dict:
    """Run ``worst_delta`` scaled by 1 - eps and 1 + eps in MuJoCo (see the module doc).

    eps is the first of ``eps_list`` (keeping every parameter > 0) for which the exact sampled loop
    predicts a growth or decay of at least 0.5 1/s on both sides (so that a run of at most 6 s shows it); the runs last
    4 / |growth rate| (0.5 to 6 s).
    """
    if worst_delta is None:
        return {"ran": False, "reason": "no destabilising parameter set found (mu lower bound 0 on the searched box)"}
    rate = 1.0 / parts["dt"]
    eps = _pick_eps(up, parts, worst_delta, delay_samples, eps_list)
    out = {"ran": True, "eps": eps}
    for label, f in (("inside", 1.0 - eps), ("outside", 1.0 + eps)):
        delta = [f * x for x in worst_delta]
        rad, w = sampled_stability(up, parts, delta, delay_samples)
        sigma = math.log(rad) * rate
        duration = float(np.clip(4.0 / max(abs(sigma), 1e-9), 0.5, 6.0))
        p = up.sea_params(delta)
        res = run_plant(kind, runtime, spec, p, duration, rate)
        out[label] = {
            "scale": f,
            "delta": delta,
            "params": {k: v["value"] for k, v in up.describe(delta).items()},
            "predicted_pole_radius": rad,
            "predicted_growth_per_s": sigma,
            "predicted_frequency_rad_s": w,
            "duration_s": duration,
            **res,
        }
    out["passes"] = bool((not out["inside"]["unstable"]) and out["outside"]["unstable"])
    return out


def _mc_task(task):
    kind, mats, spec, params, duration, rate = task
    a, b, c, d, dt = mats
    runtime = control.ss(a, b, c, d, dt)
    with single_thread():
        r = run_plant(kind, runtime, spec, params, duration, rate)
    return {"unstable": r["unstable"], "diverged": r["diverged"], "growth_per_s": r["growth_per_s"]}


def monte_carlo(
    kind: str,
    runtime,
    spec,
    up,
    parts,
    n: int = 1000,
    seed: int = 0,
    duration: float = 0.3,
    map_fn=None,
    delay_samples: int = 1,
) -> dict:
    """``n`` plants uniform in the box, each a short MuJoCo step run (see the module doc).

    ``map_fn(func, tasks)`` maps a picklable top-level function over picklable tasks in order
    (default: the builtin ``map`` in this process).
    """
    rng = np.random.default_rng(seed)
    deltas = rng.uniform(-1.0, 1.0, (n, up.n_delta))
    rate = 1.0 / parts["dt"]
    k = control.ss(runtime)
    mats = (k.A, k.B, k.C, k.D, float(k.dt))
    tasks = [(kind, mats, spec, up.sea_params(d), duration, rate) for d in deltas]
    rows = list((map_fn or map)(_mc_task, tasks))
    radii = [sampled_stability(up, parts, d, delay_samples)[0] for d in deltas]
    unstable = [i for i, r in enumerate(rows) if r["unstable"]]
    return {
        "n": n,
        "seed": seed,
        "duration_s": duration,
        "unstable_runs": len(unstable),
        "diverged_runs": sum(1 for r in rows if r["diverged"]),
        "max_growth_per_s": float(max(r["growth_per_s"] for r in rows)),
        "lti_unstable": int(sum(1 for r in radii if r >= 1.0)),
        "lti_max_pole_radius": float(max(radii)),
        "unstable_deltas": [deltas[i].tolist() for i in unstable[:10]],
        "passes": not unstable,
    }


def robust_report(
    design, pct: float = 50.0, physics: bool = True, mc_n: int = 1000, map_fn=None, n_omega: int = 40, seed: int = 0
) -> dict:
    """mu analysis of a :class:`~seasim.design.controller.ControllerDesign` plus both MuJoCo cross-checks.

    The Monte Carlo runs only for a design with ``km_lower >= 1`` (guaranteed over the box);
    ``mc_n = 0`` or ``physics=False`` skip the MuJoCo parts.
    """
    from ..design.robust.analyse import robust_analysis, uncertain_plant_for
    from ..design.robust.loop import controller_parts

    kind = design.kind
    res = robust_analysis(kind, design.runtime, design.weights, design.spec, design.params, pct, n_omega=n_omega)
    res["controller"] = {
        "kind": kind,
        "weights": design.weights.name,
        "rate_hz": design.rate_hz,
        "order_reduced": design.order_reduced,
    }
    if not physics:
        res["physics"] = None
        return res
    up = uncertain_plant_for(kind, design.params, pct, design.spec)
    parts = controller_parts(design.runtime, kind)
    wd = res["worst_params"]["delta"] if res["worst_params"] else None
    with single_thread():
        phys = {"margin": margin_crosscheck(kind, design.runtime, design.spec, up, parts, wd)}
    if mc_n and res["km_lower"] >= 1.0:
        phys["monte_carlo"] = monte_carlo(kind, design.runtime, design.spec, up, parts, mc_n, seed, map_fn=map_fn)
    else:
        phys["monte_carlo"] = {
            "ran": False,
            "reason": ("km_lower < 1: stability over the box is not guaranteed" if mc_n else "not requested"),
        }
    res["physics"] = phys
    return res
