"""The figures of an ``exo_gait`` run, numbered, against % of the gait cycle, legends off the data.

1. joint angles q against the CPG reference q_ref, per SEA, every cycle overlaid;
2. SEA forces: F_l against the force reference F_ref per SEA, every cycle overlaid, +-F_max dotted
   where the force comes within half of it (each title gives the peak spring deflection in % of its travel);
3. cuff interaction forces per cuff, every cycle overlaid;
4. the SEAs' energy balance over the run (bars).

Cycle k covers ``[k T, (k + 1) T)`` from the start of the run (T = ``--period``); the first cycle
holds the start-up ramp and is drawn lighter.
"""

from __future__ import annotations

import numpy as np

from ..exo.control.cuffs import cuff_forces
from ..viz.plotting import plt, save_figure

__all__ = ["by_cycle", "gait_figures", "FIGURE_NAMES"]

FIGURE_NAMES = ("exo_gait_joints.png", "exo_gait_forces.png", "exo_gait_cuffs.png", "exo_gait_energy.png")
"""File names of figures 1-4 (``--figure-format`` sets the suffix)."""


def by_cycle(t, y, period: float):
    """``(percent, values)`` with a NaN at each cycle start: one line per gait cycle against % of the cycle."""
    rel = np.asarray(t, float) - float(t[0])
    pct = 100.0 * np.mod(rel, period) / period
    wrap = np.flatnonzero(np.diff(pct) < 0) + 1
    return np.insert(pct, wrap, np.nan), np.insert(np.asarray(y, float), wrap, np.nan)


def _cycles(ax, t, y, period, style, label, first_style=None):
    """``y`` against % of the cycle: the first cycle lighter, the others in ``style``."""
    first = (t - t[0]) < period
    if first.any() and (~first).any():
        ax.plot(*by_cycle(t[first], y[first], period), style, lw=0.8, alpha=0.3)
        ax.plot(*by_cycle(t[~first], y[~first], period), style, lw=1.0, alpha=0.8, label=label)
    else:
        ax.plot(*by_cycle(t, y, period), style, lw=1.0, alpha=0.8, label=label)


def _legend_below(fig, ax, ncol: int) -> None:
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, bbox_to_anchor=(0.5, -0.01))
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))


def _grid(names):
    fig, axes = plt.subplots(3, 2, figsize=(10, 7.8), sharex=True)
    for ax in axes[-1]:
        ax.set_xlabel("gait cycle [%]")
    for ax in axes.ravel():
        ax.set_xlim(0, 100)
        ax.grid(True, alpha=0.3)
    return fig, [axes[i % 3, i // 3] for i in range(len(names))]


def gait_figures(trace, exo, names, metrics, out) -> list:
    """Figures 1-4 of an exo_gait run (see the module docstring) into ``out``; returns their paths."""
    t = trace.t
    period = float(metrics["period_s"])
    ncyc = f"{metrics['cycles']:g} cycles of {period:g} s"
    fig, axes = _grid(names)
    for ax, name in zip(axes, names):
        ax.plot(
            *by_cycle(t, np.degrees(trace[f"{name}/q_ref_rad"]), period), "k--", lw=1.2, label="reference q_ref (CPG)"
        )
        _cycles(ax, t, np.degrees(trace[f"{name}/q_rad"]), period, "C0", "joint angle q, every cycle")
        ax.set_title(f"{name}: RMS error {metrics['joints'][name]['rms_error_deg']:.2f} deg", fontsize=9)
        ax.set_ylabel(f"{name} [deg]")
    fig.suptitle(
        f"exo_gait, figure 1: joint angles over the gait cycle ({ncyc}; inner loop {metrics['inner_loop']})",
        fontsize=10,
    )
    _legend_below(fig, axes[0], 2)
    paths = [save_figure(fig, out / FIGURE_NAMES[0])]

    fig, axes = _grid(names)
    for i, (ax, name) in enumerate(zip(axes, names)):
        fmax = exo.mounts[i].params.f_max
        ax.plot(*by_cycle(t, trace[f"{name}/F_ref_N"], period), "k--", lw=0.9, alpha=0.8, label="force reference F_ref")
        _cycles(ax, t, trace[f"{name}/F_l_N"], period, "C3", "spring force F_l, every cycle")
        j = metrics["joints"][name]
        if j["peak_F_l_N"] > 0.5 * fmax or i == 0:  # (far below F_max: the limits would flatten the curves)
            ax.axhline(fmax, color="0.4", lw=0.8, ls=":", label="+-F_max")
            ax.axhline(-fmax, color="0.4", lw=0.8, ls=":")
        ax.set_title(
            f"{name}: peak F_l {j['peak_F_l_N']:.0f} N, deflection {j['spring_deflection_pct_of_travel']:.0f} % "
            "of travel",
            fontsize=9,
        )
        ax.set_ylabel(f"{name} force [N]")
    fig.suptitle(f"exo_gait, figure 2: SEA forces over the gait cycle ({ncyc})", fontsize=10)
    _legend_below(fig, axes[0], 3)
    paths.append(save_figure(fig, out / FIGURE_NAMES[1]))

    cuffs = cuff_forces(trace.columns, exo)
    fig, ax3 = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    for k, side in enumerate("lr"):
        ax = ax3[k]
        for c, (cuff, f) in enumerate((n, f) for n, f in cuffs.items() if n.endswith("_" + side)):
            _cycles(ax, t, f, period, f"C{c}", cuff.removesuffix("_" + side))
        ax.set_title(f"{'left' if side == 'l' else 'right'} leg", fontsize=9)
        ax.set_xlabel("gait cycle [%]")
        ax.set_xlim(0, 100)
        ax.grid(True, alpha=0.3)
        if not cuffs:
            ax.text(0.5, 0.5, "no person in this model: no cuffs", transform=ax.transAxes, ha="center")
    ax3[0].set_ylabel("cuff interaction force [N]")
    fig.suptitle(
        f"exo_gait, figure 3: cuff interaction forces (strap force magnitude) over the gait cycle ({ncyc})", fontsize=10
    )
    if cuffs:
        _legend_below(fig, ax3[0], 3)
    paths.append(save_figure(fig, out / FIGURE_NAMES[2]))

    fig, ax = plt.subplots(figsize=(9, 3.8))
    keys = ("motor_positive_work_J", "motor_work_J", "motor_dissipation_J", "work_on_joint_J", "residual_J")
    x = np.arange(len(names))
    for j, k in enumerate(keys):
        ax.bar(x + (j - 2) * 0.16, [metrics["energy"][n][k] for n in names], 0.16, label=k.removesuffix("_J"))
    ax.set_xticks(x, names)
    ax.set_ylabel("energy [J]")
    ax.set_title(f"exo_gait, figure 4: SEA energy balance over the run ({ncyc})", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, alpha=0.3, axis="y")
    paths.append(save_figure(fig, out / FIGURE_NAMES[3]))
    return paths
