"""The paper's Figure 5 (W_e^-1, W_u^-1) and Figure 7 (S vs W_e^-1, KS vs W_u^-1) as PNG.

Drawn with :mod:`seasim.viz.plotting` (matplotlib, Agg backend, the one figure setup and dpi of the
package); files are written atomically. Magnitudes in dB on a
logarithmic frequency axis (rad/s), evaluated on :data:`~seasim.design.analysis.OMEGA`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import control
import numpy as np

from ..viz.plotting import plt, save_figure
from .analysis import OMEGA, loop_functions
from .controller import ControllerDesign
from .impedance import _loop_at_input, impedance_closed_loop, impedance_controller
from .plant import force_tf
from .weights import Weights

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["figure5", "figure7", "write_plots"]


def _db(sys: control.LTI, omega: np.ndarray = OMEGA) -> np.ndarray:
    return 20 * np.log10(np.maximum(np.abs(np.squeeze(control.ss(sys)(1j * omega))), 1e-300))


def _save(fig: Figure, path: os.PathLike) -> Path:
    fig.tight_layout()
    return Path(save_figure(fig, path))


def figure5(weights: Weights, path: os.PathLike, title: str = "") -> Path:
    """Figure 5: |W_e^-1(jw)| and |W_u^-1(jw)| in dB."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.semilogx(OMEGA, _db(weights.we_inv()), label=r"$W_e^{-1}$ (bound on $S$)")
    ax.semilogx(OMEGA, _db(weights.wu_inv()), label=r"$W_u^{-1}$ (bound on $KS$)")
    ax.set_xlabel("frequency [rad/s]")
    ax.set_ylabel("magnitude [dB]")
    ax.set_title(title or f"Figure 5: weighting functions ({weights.name})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))  # off the data
    return _save(fig, path)


def _s_ks(design: ControllerDesign) -> tuple[control.StateSpace, control.StateSpace, str]:
    if design.kind == "force":
        lf = loop_functions(force_tf(design.params), design.k_full)
        return lf["S"], lf["KS"], "N/N"
    k_full = control.ss(design.k_full)
    # the robust cascade is already in runtime form (x_ref, x_l, F_l); the others act on the error
    k = k_full if k_full.ninputs == 3 else impedance_controller(k_full, design.impedance_spec)
    lu = _loop_at_input(design.params, k)
    s = control.feedback(control.ss([], [], [], [[1.0]]), lu)
    cl = impedance_closed_loop(design.params, k)
    ks = control.ss(cl.A, cl.B[:, :1], cl.C[2:3, :], cl.D[2:3, :1]) * design.impedance_spec.position_unit
    return s, ks, "N/mm" if design.impedance_spec.position_unit == 1e-3 else "N/unit"


def figure7(design: ControllerDesign, path: os.PathLike) -> Path:
    """Figure 7: |S| against |W_e^-1| and |KS| against |W_u^-1| for the designed (full-order) controller."""
    s, ks, unit = _s_ks(design)
    w = design.weights
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    axes[0].semilogx(OMEGA, _db(s), label="$S$")
    axes[0].semilogx(OMEGA, _db(w.we_inv()), "--", label=r"$W_e^{-1}$")
    fig.suptitle(f"Figure 7: {design.kind} controller ({w.name} weights), gamma = {design.gamma:.3g}")
    axes[0].set_title("S vs $W_e^{-1}$")
    axes[1].semilogx(OMEGA, _db(ks), label="$KS$")
    axes[1].semilogx(OMEGA, _db(w.wu_inv()), "--", label=r"$W_u^{-1}$")
    axes[1].set_title(f"KS [{unit}] vs $W_u^{{-1}}$")
    for ax in axes:
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("magnitude [dB]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="lower right" if ax is axes[0] else "upper right", framealpha=0.9)
    return _save(fig, path)


def write_plots(design: ControllerDesign, directory: os.PathLike) -> list[Path]:
    """Write ``figure5_<kind>_<weights>.png`` and ``figure7_<kind>_<weights>.png`` into ``directory``."""
    d = Path(directory)
    tag = f"{design.kind}_{design.weights.name}"
    title = f"Figure 5: weighting functions of the {design.kind} design ({design.weights.name})"
    return [figure5(design.weights, d / f"figure5_{tag}.png", title), figure7(design, d / f"figure7_{tag}.png")]
