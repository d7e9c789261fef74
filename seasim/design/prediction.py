"""LTI predictions of the sampled-data loops that the MuJoCo bench runs.

The bench's fixed-load physics is the paper's eq. 5 (checked by ``seasim validate``); the
runtime samples F_l at the control rate, runs a discrete controller, holds its output
(ZOH) and applies it ``delay_samples`` later, with the disturbance w held at the same rate
and added at the plant input. :func:`sampled_force_loop` builds exactly that loop with
python-control, so a MuJoCo trace can be compared sample by sample with its prediction.
"""

from __future__ import annotations

import control
import numpy as np

from ..params import SEAParams
from .analysis import delay
from .plant import force_tf
from .response import discrete_response

__all__ = ["sampled_force_loop", "predict", "discrete_response"]


def _delay(dt: float, delay_samples: int) -> control.StateSpace:
    """:func:`~seasim.design.analysis.delay` with the signal names of the interconnection."""
    z = delay(dt, delay_samples)
    return control.ss(z.A, z.B, z.C, z.D, dt, inputs=["u"], outputs=["F_m"], name="delay")


def _sum(dt: float) -> control.StateSpace:
    return control.summing_junction(inputs=["F_m", "w"], output="u_tot", dt=dt, name="sum")


def sampled_force_loop(
    p: SEAParams, controller: control.StateSpace, delay_samples: int = 1, plant: control.StateSpace | None = None
) -> control.StateSpace:
    """Discrete closed loop from ``(F_ref, w)`` to ``(F_l, F_m)`` at the controller's sample time.

    Parameters
    ----------
    p : SEAParams
        The true plant (eq. 5); perturbed parameters give the loop under uncertainty.
    controller : control.StateSpace
        Discrete controller with inputs ``(F_ref, F_l)`` and output F_m (the runtime's law).
    delay_samples : int
        Computation delay between sampling and applying F_m (the runtime's default is 1).
    """
    dt = controller.dt
    plant = plant if plant is not None else control.ss(force_tf(p))  # eq. 5, input F_m + w, output F_l
    Gd = control.c2d(plant, dt, "zoh")
    G = control.ss(Gd.A, Gd.B, Gd.C, Gd.D, dt, inputs=["u_tot"], outputs=["F_l"], name="plant")
    K = control.ss(
        controller.A,
        controller.B,
        controller.C,
        controller.D,
        dt,
        inputs=["F_ref", "F_l"],
        outputs=["u"],
        name="controller",
    )
    return control.interconnect(
        [G, K, _delay(dt, delay_samples), _sum(dt)],
        inplist=["F_ref", "w"],
        outlist=["F_l", "F_m"],
        inputs=["F_ref", "w"],
        outputs=["F_l", "F_m"],
        dt=dt,
    )


def predict(loop: control.StateSpace, ref: np.ndarray, w: np.ndarray | None = None) -> dict:
    """Simulate a sampled loop on sample sequences (reference, disturbance).

    Returns ``t_s`` and one array per loop output, named ``<output>_<unit>`` (``F_l_N``, ``F_m_N``).
    """
    ref = np.asarray(ref, float)
    w = np.zeros_like(ref) if w is None else np.asarray(w, float)
    t = np.arange(len(ref)) * loop.dt
    y = discrete_response(loop, t, np.vstack([ref, w]))
    units = {"F_l": "N", "F_m": "N"}
    out = {"t_s": t}
    for i, name in enumerate(loop.output_labels):
        out[f"{name}_{units[name]}"] = np.array(y[i], dtype=float)
    return out
