"""The exo_walk figures: balance (CoP, planned ZMP, support polygon), ground forces, joints, feet."""

from __future__ import annotations

import numpy as np

from ...viz.plotting import plt, save_figure

__all__ = ["walk_figures"]


def walk_figures(run, out, name: str = "exo_walk") -> list:
    """Write the four figures of ``run`` (:class:`~.run.WalkRun`) into ``out``; returns their paths."""
    rec, plan, m = run.ground, run.plan, run.metrics
    n = rec.n
    t = rec.t[:n]
    paths = []
    fig, ax = plt.subplots(figsize=(10, 4.5))
    ax.fill_between(plan.t, plan.support[:, 0], plan.support[:, 1], color="0.85", label="planned support (heel-toe)")
    ax.plot(plan.t, plan.zmp_desired, "k:", lw=1, label="desired ZMP")
    ax.plot(
        plan.t,
        plan.dyn.zmp_x,
        "C0",
        lw=1.5,
        label=f"planned ZMP (model dynamics), {m['zmp_in_support_pct']:.1f} % in support",
    )
    ax.plot(
        t, rec.cop_total, "C3", lw=0.8, label=f"measured CoP (RMS vs ZMP {m['cop_zmp_rms_mm'] or float('nan'):.1f} mm)"
    )
    ax.plot(plan.t, plan.pelvis[:, 0], "C2--", lw=1, label="planned pelvis")
    ax.plot(t, rec.pelvis[:n, 0], "C2", lw=1, label="pelvis")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("x along the walkway [m]")
    ax.set_title(
        f"{name}: balance, {m['steps_completed']}/{m['steps_planned']} steps, BWS {100 * m['bws_fraction']:.0f} %"
    )
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, alpha=0.3)
    paths.append(save_figure(fig, out / f"{name}_balance.png"))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    w = m["body_weight_N"]
    for leg, s in enumerate("lr"):
        a1.plot(t, rec.fz[:n, leg] / w, f"C{leg}", lw=1, label=f"vertical GRF {s}")
        a2.plot(t, rec.fx[:n, leg] / w, f"C{leg}", lw=1, label=f"forward GRF {s}")
    a1.plot(t, rec.fz[:n].sum(axis=1) / w, "k", lw=1, label="both feet")
    a1.plot(t, rec.bws[:n] / w, "C2--", lw=1, label="BWS")
    a1.set_ylabel("force / body weight")
    a2.set_ylabel("force / body weight")
    a2.set_xlabel("time [s]")
    for a in (a1, a2):
        a.legend(fontsize=7, ncol=4)
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{name}: ground reaction forces (peak vertical {m['peak_vertical_grf_ratio']:.2f} (1 - f) W)")
    paths.append(save_figure(fig, out / f"{name}_grf.png"))
    tr = run.trace
    fig, axes = plt.subplots(3, 2, figsize=(10, 7.5), sharex=True)
    for i, nm in enumerate(run.exo.names):
        ax = axes[i % 3, i // 3]
        ax.plot(tr.t, np.degrees(tr[f"{nm}/q_ref_rad"]), "k--", lw=1, label="reference")
        ax.plot(
            tr.t,
            np.degrees(tr[f"{nm}/q_rad"]),
            "C0",
            lw=1,
            label=f"exo (RMS err {m['joints'][nm]['rms_error_deg']:.2f} deg, sat {m['saturation_pct'][nm]:.0f} %)",
        )
        ax.set_ylabel(f"{nm} [deg]")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(f"{name}: joint angles, {m['inner_loop']}")
    paths.append(save_figure(fig, out / f"{name}_joints.png"))
    fig, ax = plt.subplots(figsize=(10, 4))
    off = 0.5 * (plan.support[0, 0] + plan.support[0, 1]) - plan.feet[0, 0, 0]
    for leg, s in enumerate("lr"):
        ax.plot(plan.t, plan.feet[:, leg, 0] + off, f"C{leg}--", lw=1, label=f"planned sole centre {s}")
        ax.plot(t, rec.sole[:n, leg, 0], f"C{leg}", lw=1, label=f"sole centre {s}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("x [m]")
    ax.set_title(f"{name}: feet (max stance slip {m['max_stance_slip_mm']:.2f} mm)")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    paths.append(save_figure(fig, out / f"{name}_feet.png"))
    return paths
