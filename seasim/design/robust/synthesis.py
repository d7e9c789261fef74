"""The ``robust`` designs: a multi-model, fixed-structure 2-DOF force controller and its impedance cascade.

Why not the S/KS structure: every mixed-sensitivity (S/KS, eq. 7) design on the nominal plant
cancels the fast plant pole (-179 rad/s) with a controller zero; at m_m +50 %, b_m -50 %,
K_s -50 % that pole moves to -55 rad/s and the closed loop keeps poles at -45 +- 108j (zeta 0.38):
38 % overshoot (``docs/robust.md`` has the weight grid that shows no S/KS weights fix it).

The ``robust`` force controller is therefore a fixed-structure two-degree-of-freedom law,

    u = K_r(s) F_ref - K_y(s) F_l,   K_y = k_p + k_i/s + k_d s/(tau_d s + 1),   K_r = b k_p + k_i/s,

(set-point weight b on the proportional term, no derivative on the reference), whose five
parameters were chosen by :func:`optimise_force_gains`: Nelder-Mead over the *exact sampled-data
loops* (ZOH plant, Tustin controller at 10 kHz, one-sample delay) of the nominal plant and the 8
corners at once (multi-model), minimising hinge penalties on the issue's targets (overshoot
<= 8 %, rise time <= 0.9 x and bandwidth >= 1.1 x the paper PID's on the same plant, input
disturbance gain at 2 rad/s <= 0.9 x the PID's, peak motor force of a 10 N step <= 2300 N).
The result is stored in :data:`ROBUST_FORCE_GAINS` (the search takes minutes; the design then
takes milliseconds). Robustness is then *proved* by :mod:`seasim.design.robust.analyse` (mu).

The ``robust`` impedance controller is the cascade of :func:`~seasim.design.impedance.pid_impedance_controller`
with this force law inside: F_ref = sigma (B_v s + K_v)/(tau s + 1) (x_l - x_ref).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any, Literal, overload

import control
import numpy as np
import numpy.typing as npt

from ...errors import check
from ...params import PAPER_SEA, SEAParams

if TYPE_CHECKING:
    from ..impedance import ImpedanceSpec

__all__ = [
    "TwoDofGains",
    "ROBUST_FORCE_GAINS",
    "ROBUST_IMPEDANCE_GAINS",
    "optimise_impedance_gains",
    "force_2dof",
    "force_2dof_runtime",
    "impedance_cascade",
    "optimise_force_gains",
    "force_targets_cost",
]


@dataclass(frozen=True)
class TwoDofGains:
    """Gains of the 2-DOF force law (see the module doc)."""

    kp: float
    """Proportional gain on the measured force, N/N."""

    ki: float
    """Integral gain on the error F_ref - F_l, N/(N s)."""

    kd: float
    """Derivative gain on the measured force, N s/N."""

    tau_d: float
    """Derivative filter time constant, s."""

    b: float
    """Set-point weight of the proportional term on F_ref, dimensionless (1: a 1-DOF PID)."""

    def validate(self) -> "TwoDofGains":
        for name in ("kp", "ki", "kd", "tau_d", "b"):
            v = getattr(self, name)
            check(
                isinstance(v, (int, float)) and math.isfinite(v) and v >= 0,
                f"TwoDofGains.{name}",
                v,
                "a finite number >= 0",
            )
        check(self.tau_d > 0, "TwoDofGains.tau_d", self.tau_d, "a time constant > 0 s")
        return self

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_vector(cls, x: npt.ArrayLike) -> "TwoDofGains":
        """From the optimiser's vector [log kp, log ki, log kd, log tau_d, b]."""
        v = np.asarray(x)
        kp, ki, kd, tau_d = (float(math.exp(e)) for e in v[:4])
        return cls(kp, ki, kd, tau_d, float(v[4])).validate()

    def vector(self) -> np.ndarray:
        return np.array([math.log(self.kp), math.log(self.ki), math.log(self.kd), math.log(self.tau_d), self.b])


ROBUST_FORCE_GAINS = TwoDofGains(
    kp=151.01235, ki=1190.86314, kd=0.292029383, tau_d=1.12822652e-3, b=0.89180102
).validate()
"""The gains found by :func:`optimise_force_gains` (numbers in ``docs/robust.md``)."""

ROBUST_IMPEDANCE_GAINS = TwoDofGains(
    kp=7.862840339996993,
    ki=0.7523062293333818,
    kd=0.1437526150715804,
    tau_d=0.0015524535515612308,
    b=0.7970637736165382,
).validate()
"""Inner force-law gains of the impedance cascade, found by :func:`optimise_impedance_gains`."""


def force_2dof(g: TwoDofGains = ROBUST_FORCE_GAINS) -> tuple[control.TransferFunction, control.TransferFunction]:
    """Continuous (K_r, K_y) as transfer functions from F_ref and F_l to F_m."""
    g.validate()
    s = control.tf("s")
    ky = g.kp + g.ki / s + g.kd * s / (g.tau_d * s + 1)
    kr = g.b * g.kp + g.ki / s
    return control.minreal(kr, verbose=False), control.minreal(ky, verbose=False)


def force_2dof_runtime(
    g: TwoDofGains = ROBUST_FORCE_GAINS, dt: float = 1e-4, method: str = "tustin"
) -> control.StateSpace:
    """Discrete runtime law, inputs (F_ref, F_l) -> F_m, one state space (Tustin)."""
    kr, ky = force_2dof(g)
    k = control.ss(control.tf([[kr.num[0][0], (-ky).num[0][0]]], [[kr.den[0][0], (-ky).den[0][0]]]))
    k = control.minreal(k, verbose=False)
    kd = control.c2d(k, dt, method)
    return control.ss(kd.A, kd.B, kd.C, kd.D, dt, inputs=["F_ref", "F_l"], outputs=["F_m"])


def impedance_cascade(
    spec: ImpedanceSpec, g: TwoDofGains = ROBUST_FORCE_GAINS, dt: float | None = None
) -> control.StateSpace:
    """Runtime impedance law (x_ref, x_l, F_l) -> F_m: Z^-1 outer filter, the 2-DOF force law inside.

    F_ref = sigma (B_v s + K_v)/(tau_d s + 1) (x_l - x_ref) (as the PID cascade of
    :func:`~seasim.design.impedance.pid_impedance_controller`, same filter constant).
    """
    kr, ky = force_2dof(g)
    zinv = control.tf([spec.b_v, spec.k_v], [g.tau_d, 1.0])
    s = spec.z_sign
    f_ref = control.ss(
        control.tf([[(-s * zinv).num[0][0], (s * zinv).num[0][0]]], [[zinv.den[0][0], zinv.den[0][0]]])
    )  # (x_ref, x_l) -> F_ref
    law = control.ss(control.tf([[kr.num[0][0], (-ky).num[0][0]]], [[kr.den[0][0], (-ky).den[0][0]]]))
    # F_m = law(F_ref, F_l); inputs (x_ref, x_l, F_l)
    pre = control.append(f_ref, control.ss([], [], [], [[1.0]]))  # (x_ref, x_l, F_l) -> (F_ref, F_l)
    out = control.minreal(control.ss(law) * pre, verbose=False)
    if dt:
        out = control.c2d(out, dt, "tustin")
    return control.ss(out.A, out.B, out.C, out.D, out.dt, inputs=["x_ref", "x_l", "F_l"], outputs=["F_m"])


@overload
def force_targets_cost(
    g: TwoDofGains, p: SEAParams = PAPER_SEA, dt: float = 1e-4, details: Literal[False] = False
) -> float: ...


@overload
def force_targets_cost(
    g: TwoDofGains, p: SEAParams = PAPER_SEA, dt: float = 1e-4, *, details: Literal[True]
) -> tuple[float, dict[str, dict[str, Any]]]: ...


def force_targets_cost(
    g: TwoDofGains, p: SEAParams = PAPER_SEA, dt: float = 1e-4, details: bool = False
) -> float | tuple[float, dict[str, dict[str, Any]]]:
    """The multi-model cost of :func:`optimise_force_gains` (0 when every target holds with margin)."""
    from ...controllers.pid import PAPER_PID, pid_runtime_ss
    from ..analysis import corners
    from .targets import force_loop_targets

    plants = [("nominal", p)] + corners(p)
    rt = force_2dof_runtime(g, dt)
    pid = pid_runtime_ss(PAPER_PID, dt)
    cost = 0.0
    rows: dict[str, dict[str, Any]] = {}
    for label, pc in plants:
        m, r = force_loop_targets(rt, pc), force_loop_targets(pid, pc)
        rows[label] = {"design": m, "pid": r}
        if m is None:
            return (math.inf, rows) if details else math.inf
        assert r is not None, f"the paper PID's sampled loop is unstable at {label}"
        cost += (
            10 * max(0.0, m["overshoot_pct"] - 8)
            + 100 * max(0.0, m["rise_time_s"] / r["rise_time_s"] - 0.9)
            + 100 * max(0.0, 1.1 - m["bandwidth_rad_s"] / r["bandwidth_rad_s"])
            + 100 * max(0.0, m["disturbance_gain_at_2rad_s"] / r["disturbance_gain_at_2rad_s"] - 0.9)
            + max(0.0, m["peak_motor_force_10N_N"] - 2300.0)
        )
    return (cost, rows) if details else cost


def optimise_force_gains(start: TwoDofGains | None = None, maxfev: int = 500) -> tuple[TwoDofGains, float]:
    """Nelder-Mead on :func:`force_targets_cost` from ``start`` (default: the paper PID, b = 1).

    Returns ``(gains, cost)``. Slow (minutes): each evaluation runs 18 sampled-data loops.
    """
    from scipy.optimize import minimize

    from ...controllers.pid import PAPER_PID

    x0 = (start or TwoDofGains(PAPER_PID.kp, PAPER_PID.ki, PAPER_PID.kd, PAPER_PID.tau_d, 1.0)).vector()

    def f(x: np.ndarray) -> float:
        try:
            return force_targets_cost(TwoDofGains.from_vector(x))
        except Exception:  # noqa: BLE001 - an invalid point of the search (negative b, ...)
            return 1e9

    res = minimize(f, x0, method="Nelder-Mead", options={"maxfev": maxfev, "adaptive": True})
    return TwoDofGains.from_vector(res.x), float(res.fun)


def impedance_stability_cost(g: TwoDofGains, spec: ImpedanceSpec, dt: float = 1e-4) -> float:
    """Multi-model cost of the impedance cascade: the exact sampled loop's spectral radius at the 43
    points (32 vertices, 10 face centres, the centre) of the 5-parameter box of
    :func:`~seasim.design.robust.uncertainty.impedance_uncertain_plant` must stay <= 0.9985, the
    nominal (5 kg, free) X_l/F_l must follow sigma Z within 3 dB / 30 deg up to >= 35 rad/s, and
    tau_d >= 2 dt."""
    import itertools

    from ..impedance import Z_OMEGA, impedance_closed_loop, impedance_tf, z_fit
    from .analyse import uncertain_plant_for
    from .loop import controller_parts, sampled_stability

    up = uncertain_plant_for("impedance", PAPER_SEA, 50.0, spec)
    pts = [np.array(v, float) for v in itertools.product((-1.0, 1.0), repeat=5)] + [np.zeros(5)]
    for i in range(5):
        for sgn in (-1.0, 1.0):
            e = np.zeros(5)
            e[i] = sgn
            pts.append(e)
    k = impedance_cascade(spec, g, dt)
    parts = controller_parts(k, "impedance")
    worst = max(sampled_stability(up, parts, d)[0] for d in pts)
    w = Z_OMEGA[Z_OMEGA < 3000]
    zt = spec.z_sign * np.squeeze(impedance_tf(spec)(1j * w))
    h = impedance_closed_loop(PAPER_SEA, k, dt, 1)(np.exp(1j * w * dt))
    zf = z_fit(h[0, 1] / h[1, 1], zt, w)
    return max(worst - 0.9985, 0.0) * 1e6 + 100 * max(0.0, 1 - zf / 35) + 100 * max(0.0, 2 * dt / g.tau_d - 1)


def optimise_impedance_gains(
    spec: ImpedanceSpec, start: TwoDofGains | None = None, maxfev: int = 500
) -> tuple[TwoDofGains, float]:
    """Nelder-Mead on :func:`impedance_stability_cost` from ``start`` (default :data:`ROBUST_FORCE_GAINS`)."""
    from scipy.optimize import minimize

    x0 = (start or ROBUST_FORCE_GAINS).vector()

    def f(x: np.ndarray) -> float:
        try:
            return impedance_stability_cost(TwoDofGains.from_vector(x), spec)
        except Exception:  # noqa: BLE001 - an invalid point of the search
            return 1e9

    res = minimize(f, x0, method="Nelder-Mead", options={"maxfev": maxfev, "adaptive": True})
    return TwoDofGains.from_vector(res.x), float(res.fun)
