"""Sweepable studies beyond the force step: the impedance controller on the free-load bench and the
exo's static joint torque (registered in :data:`seasim.sweep.studies.STUDIES`).

``impedance``: the zero-reference impedance run of Figure 13 (x_ref = 0, the Gaussian-sine
disturbance at the input) for the paper's SEA with m_m, b_m and K_s scaled by the row's ``m``,
``b``, ``k``; the controller is designed for the nominal SEA (:func:`seasim.design.laws.impedance_law`).
Metrics: :func:`seasim.rig.impedance_run.impedance_metrics` (x_l against the desired x_d, mm; MuJoCo
against LTI, %).

``exo_torque``: one SEA of the exo (no person, gravity off) with its joint locked at ``q_deg``
pushes with a constant ``F_m``; the lock torque against r(q) F_l (:func:`seasim.exo.checks.locked.static_torque`).
Outside the joint's range the range limit takes part of the torque, and ``rel_err`` shows it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..controllers.laws import SCENARIO_RATE_HZ
from ..controllers.registry import KINDS
from ..design.laws import impedance_law
from ..model.names import GAIT_ROLES
from ..params import PAPER_SEA
from ..rig.impedance_run import impedance_metrics, run_impedance
from ..signals import GaussianSine

__all__ = ["make_studies"]

IMPEDANCE_METRICS = (
    "peak_error_mm",
    "rms_error_mm",
    "rms_error_pct",
    "peak_F_l_N",
    "peak_motor_force_N",
    "agreement_pct",
)


def _impedance_law(options: dict):
    return impedance_law(options["controller"], options["weights"], options["rate_hz"])


def _run_impedance(params: dict, options: dict) -> dict:
    p = PAPER_SEA.scaled(m=params["m"], b=params["b"], k=params["k"]).validate()
    law = _impedance_law(options)
    n = int(round(options["duration_s"] * law.rate_hz))
    t = np.arange(n) / law.rate_hz
    w = GaussianSine(options["amplitude_N"]).validate()(t)
    tr = run_impedance(law, np.zeros(n), w, "input", p=p, delay=options["delay"])
    m = impedance_metrics(tr)
    return {k: m[k] for k in IMPEDANCE_METRICS}


@lru_cache(maxsize=1)
def _exo():
    from ..exo.model.shipped import load_exo

    return load_exo(person=False)


def _run_exo_torque(params: dict, options: dict) -> dict:
    from ..exo.checks.locked import static_torque

    model, exo = _exo()
    c = static_torque(
        model, exo, options["sea"], math.radians(params["q_deg"]), F_m=params["F_m"], settle_s=options["settle_s"]
    )
    return {"r_m": c.r_m, "F_l_N": c.F_l_N, "tau_lock_Nm": c.tau_lock_Nm, "rel_err": c.rel_err}


def make_studies(Study, Option):
    """The two studies, built with :mod:`.studies`' ``Study`` and ``Option`` classes."""
    impedance = Study(
        name="impedance",
        summary="the zero-reference impedance run (Figure 13's disturbance) on the free-load bench, "
        "m_m, b_m, K_s scaled by m, b, k",
        parameters={
            "m": (1.0, "scale of the motor mass m_m (1 = paper)"),
            "b": (1.0, "scale of the motor damping b_m (1 = paper)"),
            "k": (1.0, "scale of the spring stiffness K_s (1 = paper)"),
        },
        options={
            "controller": Option("hinf", "impedance controller, designed for the nominal SEA", tuple(KINDS)),
            "weights": Option("paper", "impedance spec / weight set", ("paper", "tuned")),
            "amplitude_N": Option(50.0, "Gaussian-sine disturbance amplitude, N", low=-1000.0, high=1000.0),
            "duration_s": Option(12.0, "simulated time, s", low=0.01, high=60.0),
            "rate_hz": Option(SCENARIO_RATE_HZ, "control rate, Hz", low=10.0, high=1e5),
            "delay": Option(1, "computation delay, samples (0 or 1)", (0, 1)),
        },
        metrics=IMPEDANCE_METRICS,
        run=_run_impedance,
        prepare=_impedance_law,
    )
    exo_torque = Study(
        name="exo_torque",
        summary="static joint torque of one exo SEA (joint locked at q_deg, constant F_m) against r(q) F_l",
        parameters={
            "q_deg": (30.0, "joint angle the joint is locked at, deg"),
            "F_m": (500.0, "constant motor force, N"),
        },
        options={
            "sea": Option("knee_l", "the SEA", GAIT_ROLES),
            "settle_s": Option(1.0, "settling time before the torque is read, s", low=0.1, high=10.0),
        },
        metrics=("r_m", "F_l_N", "tau_lock_Nm", "rel_err"),
        run=_run_exo_torque,
    )
    return impedance, exo_torque
