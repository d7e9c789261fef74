"""H-infinity impedance control (paper section 4, Figure 6) for the SEA with a free load.

Desired impedance (eq. 13): Z(s) = X_l/F_l = 1/(B_v s + K_v), B_v = 1 N s/mm, K_v = 60 N/mm.
Following Figure 6, the controller K(s) acts on the end-effector position error

    e = x_ref + sigma Z(s) F_l - x_l,          F_m = K(s) e,

so Z(s) is part of the augmented plant and of the runtime controller. ``sigma = +1`` is the
paper as printed (with F_l = K_s (x_m - x_l), the spring force on the load, eq. 2);
``sigma = -1`` reads the paper's F_l as the force the load exerts on the end-effector.
The two are not equivalent for a free load (``docs/design.md``): with sigma = +1 the target
behaviour x_l = Z F_l on a mass m_L has the real pole ``(B_v + sqrt(B_v^2 + 4 m_L K_v)) / (2 m_L)``
> 0 (236 rad/s for 5.3 kg), so G_imp has a right-half-plane zero there; with sigma = -1 the
target is a mass on a spring-damper (passive).

Load model (not in the paper, all parameters of :class:`~seasim.params.SEAParams`): the
end-effector (``ee_mass``) and the load (``load_mass``) move together as one mass m_L,
coupled to the nut by K_s and to ground by ``env_stiffness``/``env_damping`` (default 0: free)::

    m_m x_m'' = F_m - b_m x_m' - K_s (x_m - x_l)
    m_L x_l'' = K_s (x_m - x_l) - k_e x_l - b_e x_l' + F_ext

A free load has a rigid-body pole at s = 0, which makes hinfsyn fail (assumption A3/A4: no
jw-axis modes). The synthesis therefore uses a small design environment stiffness
(:attr:`ImpedanceSpec.design_env_stiffness`, default 1000 N/m = 1.7 % of K_v, which moves the pole to
about -0.08 rad/s); all analysis uses the true (free) plant.

Units: the weights act on the position error in ``position_unit`` (mm by default, the unit the
paper gives B_v and K_v in) and on F_m in N; the runtime controller is in SI (m, N).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import control
import numpy as np

from ..controllers.pid import PAPER_PID, PIDGains, pid_discrete
from ..errors import check
from ..params import SEAParams
from .analysis import bandwidth, corners, delay, hinf_norm, is_stable, lti_step_metrics, margins, weight_check
from .pid import pid_tf
from .weights import Weights

__all__ = [
    "ImpedanceSpec",
    "PAPER_IMPEDANCE",
    "TUNED_IMPEDANCE",
    "ROBUST_IMPEDANCE",
    "IMPEDANCE_SPECS",
    "impedance_tf",
    "free_load_plant",
    "impedance_augmented_plant",
    "impedance_controller",
    "impedance_closed_loop",
    "impedance_analysis",
    "pid_impedance_controller",
    "z_fit",
]


@dataclass(frozen=True)
class ImpedanceSpec:
    """Desired impedance and the modelling choices of the impedance design."""

    b_v: float = 1000.0
    """Desired damping B_v, N s/m. Paper section 5: 1 N s/mm."""

    k_v: float = 60000.0
    """Desired stiffness K_v, N/m. Paper section 5: 60 N/mm."""

    z_sign: int = 1
    """sigma in e = x_ref + sigma Z F_l - x_l: +1 as printed (F_l = spring force on the load), -1 (force of the load
    on the end-effector). Dimensionless."""

    position_unit: float = 1e-3
    """Length unit of the position error seen by the weights, m (1e-3: mm, the unit of the paper's B_v, K_v)."""

    design_env_stiffness: float = 1000.0
    """Environment stiffness used in synthesis only (moves the free load's rigid-body pole off s = 0), N/m."""

    load_masses: tuple = (0.0, 1.0, 5.0, 10.0, 20.0)
    """Load masses (SEAParams.load_mass, added to ee_mass) of the robust-stability check, kg."""

    name: str = "custom"
    """Label for reports and controller files."""

    def validate(self) -> "ImpedanceSpec":
        """Check every field; raise :class:`~seasim.errors.SeasimError` naming the first bad one."""
        for name in ("b_v", "k_v", "position_unit", "design_env_stiffness"):
            v = getattr(self, name)
            check(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0,
                f"ImpedanceSpec.{name}",
                v,
                "a finite number > 0",
            )
        check(self.z_sign in (1, -1), "ImpedanceSpec.z_sign", self.z_sign, "+1 or -1")
        check(
            isinstance(self.load_masses, tuple)
            and len(self.load_masses) > 0
            and all(isinstance(m, (int, float)) and math.isfinite(m) and m >= 0 for m in self.load_masses),
            "ImpedanceSpec.load_masses",
            self.load_masses,
            "a non-empty tuple of masses >= 0 kg",
        )
        return self

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["load_masses"] = list(self.load_masses)
        return d

    @classmethod
    def from_dict(cls, data: dict) -> "ImpedanceSpec":
        known = {f.name for f in dataclasses.fields(cls)}
        for key in data:
            check(key in known, f"ImpedanceSpec.{key}", data[key], "one of " + ", ".join(sorted(known)))
        data = dict(data)
        if "load_masses" in data:
            data["load_masses"] = tuple(data["load_masses"])
        return cls(**data).validate()


PAPER_IMPEDANCE = ImpedanceSpec(z_sign=1, name="paper").validate()
"""The paper: Z = 1/(B_v s + K_v) with B_v = 1 N s/mm, K_v = 60 N/mm, reference x_ref + Z F_l."""

TUNED_IMPEDANCE = ImpedanceSpec(z_sign=-1, name="tuned").validate()
"""Same Z, with F_l read as the force of the load on the end-effector (passive target, no RHP zero)."""

ROBUST_IMPEDANCE = ImpedanceSpec(z_sign=-1, name="robust").validate()
"""The ``robust`` set's spec: the ``tuned`` reading of Z (passive target)."""

IMPEDANCE_SPECS = {s.name: s for s in (PAPER_IMPEDANCE, TUNED_IMPEDANCE, ROBUST_IMPEDANCE)}


def impedance_tf(spec: ImpedanceSpec) -> control.TransferFunction:
    """Z(s) = 1/(B_v s + K_v), m/N (eq. 13)."""
    spec.validate()
    return control.tf([1.0], [spec.b_v, spec.k_v])


def free_load_plant(p: SEAParams, env_stiffness: float | None = None) -> control.StateSpace:
    """Free-load SEA: inputs ``[F_m, F_ext]`` (N), outputs ``[x_l, F_l]`` (m, N), states [x_m, v_m, x_l, v_l]."""
    p.validate()
    ke = p.env_stiffness if env_stiffness is None else env_stiffness
    be, ml, mm, k, b = p.env_damping, p.ee_mass + p.load_mass, p.m_m, p.k_s, p.b_m
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k / mm, -b / mm, k / mm, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [k / ml, 0.0, -(k + ke) / ml, -be / ml],
        ]
    )
    bmat = np.array([[0.0, 0.0], [1.0 / mm, 0.0], [0.0, 0.0], [0.0, 1.0 / ml]])
    c = np.array([[0.0, 0.0, 1.0, 0.0], [k, 0.0, -k, 0.0]])
    return control.ss(
        a,
        bmat,
        c,
        np.zeros((2, 2)),
        inputs=["F_m", "F_ext"],
        outputs=["x_l", "F_l"],
        states=["x_m", "v_m", "x_l", "v_l"],
    )


def _named(sys: control.LTI, inputs: Sequence[str], outputs: Sequence[str]) -> control.StateSpace:
    s = control.ss(sys)
    return control.ss(s.A, s.B, s.C, s.D, s.dt, inputs=inputs, outputs=outputs)


def impedance_augmented_plant(p: SEAParams, weights: Weights, spec: ImpedanceSpec) -> control.StateSpace:
    """Augmented plant for synthesis: inputs ``[w1, w2, u]``, outputs ``[z1, z2, y]``.

    ``w1``: input disturbance (N, scaled by ``weights.w_d``), ``w2``: x_ref in ``position_unit``,
    ``u = F_m`` (N); ``y = e = w2 + (sigma Z F_l - x_l)/position_unit``, ``z1 = W_e e``, ``z2 = W_u u``.
    The controller is used as ``u = K y`` (y is already the error r - y).
    """
    spec.validate()
    weights.validate()
    ke = max(p.env_stiffness, spec.design_env_stiffness)
    plant = free_load_plant(p, env_stiffness=ke)
    g = _named(control.ss(plant.A, plant.B[:, :1], plant.C, plant.D[:, :1]), ["ug"], ["x_l", "F_l"])
    z = _named(impedance_tf(spec), ["F_l"], ["xz"])
    usum = control.summing_junction(inputs=["u", "wd"], output="ug")
    wd = _named(control.ss([], [], [], [[weights.w_d]]), ["w1"], ["wd"])
    unit = spec.position_unit
    err = _named(control.ss([], [], [], [[1.0, spec.z_sign / unit, -1.0 / unit]]), ["w2", "xz", "x_l"], ["y"])
    we = _named(weights.we(), ["y"], ["z1"])
    wu = _named(weights.wu(), ["u"], ["z2"])
    return control.interconnect([g, z, usum, wd, err, we, wu], inplist=["w1", "w2", "u"], outlist=["z1", "z2", "y"])


def impedance_controller(k_err: control.LTI, spec: ImpedanceSpec, dt: float | None = None) -> control.StateSpace:
    """Runtime form: inputs ``(x_ref, x_l, F_l)`` [m, m, N] -> F_m [N].

    ``k_err`` maps the error in ``position_unit`` to F_m (continuous or discrete with ``dt``);
    Z(s) is discretised like the controller (Tustin) when ``dt`` is given.
    """
    z = impedance_tf(spec)
    k = control.ss(k_err)
    if dt:
        z = control.c2d(control.ss(z), dt, "tustin")
    z = control.ss(z)
    unit = spec.position_unit
    # prefilter: e = (x_ref - x_l + sigma Z F_l)/unit, states of Z
    pa, pb, pc, pd = z.A, z.B, z.C, z.D
    nz = pa.shape[0]
    bpre = np.hstack([np.zeros((nz, 2)), pb])
    cpre = spec.z_sign * pc / unit
    dpre = np.array([[1.0 / unit, -1.0 / unit, spec.z_sign * pd[0, 0] / unit]])
    pre = control.ss(pa, bpre, cpre, dpre, dt if dt else 0)
    out = k * pre
    return control.ss(out.A, out.B, out.C, out.D, out.dt, inputs=["x_ref", "x_l", "F_l"], outputs=["F_m"])


def pid_impedance_controller(
    spec: ImpedanceSpec, dt: float | None = None, gains: PIDGains | None = None
) -> control.StateSpace:
    """Baseline: the paper's PID force loop tracking F_ref = sigma (B_v s + K_v)/(tau_d s + 1) (x_l - x_ref).

    A perfect force loop then gives x_l = x_ref + sigma Z F_l exactly. Inputs ``(x_ref, x_l, F_l)``.
    """
    g = gains or PAPER_PID
    zinv = control.tf([spec.b_v, spec.k_v], [g.tau_d, 1.0])
    if dt:
        zinv = control.c2d(control.ss(zinv), dt, "tustin")
        pid = pid_discrete(g, dt)
    else:
        pid = control.ss(pid_tf(g))
    zi = control.ss(zinv)
    pid = control.ss(pid)
    s = spec.z_sign
    # F_ref = s*zinv*(x_l - x_ref); e_F = F_ref - F_l; F_m = PID(e_F)
    bpre = zi.B @ np.array([[-s, s, 0.0]])
    cpre = zi.C
    dpre = zi.D @ np.array([[-s, s, 0.0]]) + np.array([[0.0, 0.0, -1.0]])
    pre = control.ss(zi.A, bpre, cpre, dpre, dt if dt else 0)
    out = pid * pre
    return control.ss(out.A, out.B, out.C, out.D, out.dt, inputs=["x_ref", "x_l", "F_l"], outputs=["F_m"])


def impedance_closed_loop(
    p: SEAParams, controller: control.LTI, dt: float | None = None, delay_samples: int = 1
) -> control.StateSpace:
    """Closed loop of the free-load plant with a runtime-form controller.

    Inputs ``[x_ref, F_ext, d]`` (d: disturbance added to F_m), outputs ``[x_l, F_l, F_m]``.
    With ``dt`` the plant is ZOH-discretised and the controller output is delayed ``delay_samples``.
    """
    plant = free_load_plant(p)
    if dt:
        plant = control.c2d(plant, dt, "zoh")
    g = _named(plant, ["u", "F_ext"], ["x_l", "F_l"])
    k = _named(controller, ["x_ref", "x_l", "F_l"], ["F_m"])
    usum = control.summing_junction(inputs=["F_md", "d"], output="u")
    if dt:
        dl = _named(delay(dt, delay_samples), ["F_m"], ["F_md"])
    else:
        dl = _named(control.ss([], [], [], [[1.0]]), ["F_m"], ["F_md"])
    return control.interconnect([g, k, usum, dl], inplist=["x_ref", "F_ext", "d"], outlist=["x_l", "F_l", "F_m"])


def _loop_at_input(
    p: SEAParams, controller: control.LTI, dt: float | None = None, delay_samples: int = 1
) -> control.StateSpace:
    """L_u: the loop broken at the motor-force input (negative-feedback convention)."""
    plant = free_load_plant(p)
    if dt:
        plant = control.c2d(plant, dt, "zoh")
    g = _named(control.ss(plant.A, plant.B[:, :1], plant.C, plant.D[:, :1], plant.dt), ["u"], ["x_l", "F_l"])
    k = _named(controller, ["x_ref", "x_l", "F_l"], ["F_m"])
    zero = _named(control.ss([], [], [], [[0.0]], dt if dt else 0), ["r0"], ["x_ref"])
    parts = [g, k, zero]
    if dt:
        parts.append(_named(delay(dt, delay_samples), ["F_m"], ["F_md"]))
        out = "F_md"
    else:
        out = "F_m"
    ol = control.interconnect(parts, inplist=["u", "r0"], outlist=[out])
    ol = control.ss(ol.A, ol.B[:, :1], ol.C, ol.D[:, :1], ol.dt)
    return -ol


def z_fit(ratio: np.ndarray, z: np.ndarray, omega: np.ndarray, mag_db: float = 3.0, phase_deg: float = 30.0) -> float:
    """Highest frequency up to which ``ratio`` stays within ``mag_db`` and ``phase_deg`` of ``z`` (from omega[0]).

    0.0 if it already fails at ``omega[0]``; inf if it never fails on the grid.
    """
    r = ratio / z
    bad = (np.abs(20 * np.log10(np.abs(r))) > mag_db) | (np.abs(np.angle(r, deg=True)) > phase_deg)
    idx = np.nonzero(bad)[0]
    if idx.size == 0:
        return math.inf
    return float(omega[idx[0] - 1]) if idx[0] > 0 else 0.0


Z_OMEGA = np.logspace(-1, 3, 400)
"""Frequency grid of the impedance fit, rad/s."""


def impedance_analysis(
    p: SEAParams,
    controller: control.LTI,
    spec: ImpedanceSpec,
    weights: Weights | None = None,
    dt: float | None = None,
    delay_samples: int = 1,
    robustness: bool = True,
    with_margins: bool = True,
) -> dict[str, Any]:
    """Metrics of an impedance controller (runtime form) on the free-load plant.

    ``bandwidth_rad_s`` and the step are x_ref -> x_l; S and KS are those of the loop broken at
    F_m (KS from x_ref to F_m in N per ``position_unit``); ``z_fit_rad_s`` is the highest frequency
    up to which X_l/F_l (response to a force on the load) stays within 3 dB and 30 deg of sigma Z.
    ``with_margins=False`` skips the (slow, frd-based) gain and phase margins.
    """
    cl = impedance_closed_loop(p, controller, dt, delay_samples)
    out: dict[str, Any] = {"stable": is_stable(cl)}
    if not out["stable"]:
        out.update(
            {
                k: math.nan
                for k in (
                    "bandwidth_rad_s",
                    "overshoot_pct",
                    "rise_time_s",
                    "gain_margin_db",
                    "phase_margin_deg",
                    "hinf_norm_S",
                    "hinf_norm_KS",
                )
            }
        )
        out["z_fit_rad_s"] = 0.0
        out["weights_met"] = False
    else:
        txr = control.ss(cl.A, cl.B[:, :1], cl.C[:1, :], cl.D[:1, :1], cl.dt)
        bw = bandwidth(txr, dt)
        st = lti_step_metrics(txr, dt, bw)
        lu = _loop_at_input(p, controller, dt, delay_samples)
        one = control.ss([], [], [], [[1.0]], dt if dt else 0)
        s_sys = control.feedback(one, lu)
        ks_sys = control.ss(cl.A, cl.B[:, :1], cl.C[2:3, :], cl.D[2:3, :1], cl.dt) * spec.position_unit
        m = margins(lu) if with_margins else {"gain_margin_db": math.nan, "phase_margin_deg": math.nan}
        out.update(
            {
                "bandwidth_rad_s": bw,
                "overshoot_pct": st["overshoot_pct"],
                "rise_time_s": st["rise_time_s"],
                "gain_margin_db": m["gain_margin_db"],
                "phase_margin_deg": m["phase_margin_deg"],
                "hinf_norm_S": hinf_norm(s_sys),
                "hinf_norm_KS": hinf_norm(ks_sys),
            }
        )
        if weights is not None and not dt:
            out.update(weight_check(s_sys, ks_sys, weights))
        w = Z_OMEGA[Z_OMEGA < math.pi / dt] if dt else Z_OMEGA
        h = cl(np.exp(1j * w * dt)) if dt else cl(1j * w)
        ratio = h[0, 1] / h[1, 1]
        zt = spec.z_sign * np.squeeze(impedance_tf(spec)(1j * w))
        out["z_fit_rad_s"] = z_fit(ratio, zt, w)
        mag_only = np.abs(20 * np.log10(np.abs(ratio / zt))) > 3.0
        out["z_fit_magnitude_only_rad_s"] = (
            float(w[np.argmax(mag_only) - 1])
            if mag_only.any() and np.argmax(mag_only) > 0
            else (0.0 if mag_only.any() else math.inf)
        )
    if robustness:
        out["corners_unstable"] = [
            label for label, pc in corners(p) if not is_stable(impedance_closed_loop(pc, controller, dt, delay_samples))
        ]
        out["corners_stable"] = not out["corners_unstable"]
        loads: dict[str, bool] = {}
        for ml in spec.load_masses:
            loads[f"{ml:g}"] = is_stable(
                impedance_closed_loop(p.replace(load_mass=float(ml)), controller, dt, delay_samples)
            )
        out["load_masses_stable"] = loads
        out["stiff_env_stable"] = is_stable(
            impedance_closed_loop(p.replace(env_stiffness=2 * spec.k_v), controller, dt, delay_samples)
        )
    return out
