"""The sizing figure: each joint's force-speed requirement against the SEA's envelopes."""

from __future__ import annotations

import numpy as np

from ..viz.plotting import plt, save_figure
from .requirement import sea_requirement

__all__ = ["envelope_figure"]


def envelope_figure(demand, sea, drive, report: dict, path, title: str = "") -> str:
    """Motor force F_em against nut speed v_m over one gait cycle, per joint (left leg; the right
    mirrors it), inside the drive's envelopes: the force-speed line |R i + k_e v / c| <= U (solid),
    the peak-current limit (dash-dot), the continuous (thermal) current's force (dotted) and the
    motor's max. speed (dashed, when its data sheet gives one), with the RMS force (marker). Written to ``path`` (PNG); returns it."""
    req = sea_requirement(demand, sea, drive)
    names = [n for n in demand.names if n.endswith("_l")] or list(demand.names)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4.0), squeeze=False)
    fpa, R, kec, U = (
        drive.force_per_amp_N_per_A,
        drive.resistance_ohm,
        drive.torque_constant_Nm_per_A / drive.screw_ratio,
        drive.supply_voltage_V,
    )
    F_i, F_c = drive.current_limited_force_N, fpa * drive.continuous_limit_A
    for ax, name in zip(axes[0], names):
        j = demand.names.index(name)
        v, F = req["v_m"][:, j], req["F_em"][:, j]
        jr = report["joints"][name]
        vlim = 1.15 * max(abs(v).max(), drive.no_load_speed_m_s)
        vv = np.linspace(-vlim, vlim, 200)
        for sgn in (1, -1):
            ax.plot(
                vv,
                np.clip((sgn * U - kec * vv) * fpa / R, -3 * F_i, 3 * F_i),
                "k-",
                lw=1,
                label="voltage limit (force-speed line)" if sgn > 0 else None,
            )
            ax.axhline(sgn * F_i, color="C3", ls="-.", lw=1, label="peak current" if sgn > 0 else None)
            ax.axhline(sgn * F_c, color="C2", ls=":", lw=1.2, label="continuous current (thermal)" if sgn > 0 else None)
            if np.isfinite(drive.max_nut_speed_m_s) and drive.max_nut_speed_m_s < vlim:
                ax.axvline(
                    sgn * drive.max_nut_speed_m_s,
                    color="C4",
                    ls="--",
                    lw=1,
                    label="motor's max. speed" if sgn > 0 else None,
                )
        ax.plot(v, F, "C0", lw=1.3, label="requirement over a cycle")
        ax.plot([0], [jr["required_rms_force_N"]], "C0o", ms=6, label="RMS force")
        ax.set_xlim(-vlim, vlim)
        fl = 1.3 * max(abs(F).max(), F_i)
        ax.set_ylim(-fl, fl)
        ok = "feasible" if not jr["failed"] else "NOT feasible"
        ax.set_title(
            f"{name}: {ok}\nforce x{jr['force_margin']:.2f}, speed x{jr['speed_margin']:.2f}, "
            f"thermal x{jr['thermal_margin']:.2f}",
            fontsize=8,
        )
        ax.set_xlabel("nut speed v_m [m/s]")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("motor force at the nut F_em [N]")
    axes[0][0].legend(fontsize=7, loc="lower left")
    fig.suptitle(
        title or f"{drive.motor}, lead {1e3 * drive.lead_m:g} mm, {drive.mode} mode, U = {U:g} V", fontsize=10, y=1.06
    )
    return str(save_figure(fig, path))
