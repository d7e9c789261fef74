"""Uncertain SEA plants as linear fractional transformations (LFTs) in real parameters.

Each uncertain parameter ``c = c0 (1 + r delta)`` with ``delta`` in [-1, 1] enters once, as a
1x1 real scalar block of Delta = diag(delta_1, ..., delta_n), so the plant is the upper LFT

    y = F_u(M, Delta) u,    [z_D; y] = M(s) [w_D; u],    w_D = Delta z_D.

Gains ``c x`` are pulled out as ``c0 x + w``, ``z = r c0 x``; an inverse mass ``a = f / m`` as
``m0 a = f - w``, ``z = r (f - w)`` (a D-entry ``-r`` in M, so the LFT stops being well posed at
``delta = -1/r``: a multiple ``alpha`` of the box is physical only while ``alpha r < 1``).

- :func:`force_uncertain_plant`: eq. 5 (fixed load), parameters m_m, b_m, K_s (each +-``pct``);
  output F_l.
- :func:`impedance_uncertain_plant`: the free-load plant of :mod:`seasim.design.impedance`,
  parameters m_m, b_m, K_s (+-``pct``), the carried mass m_L = ee_mass + load_mass over a range of
  load masses and the environment stiffness k_e over [0, 2 K_v] by default; outputs x_l, F_l.

The sampled-data loop's zero-order hold and one-sample computation delay are *not* part of M:
they are fixed (known) elements of the loop, see :mod:`seasim.design.robust.loop`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...errors import check
from ...params import PAPER_SEA, SEAParams

__all__ = [
    "UncertainParam",
    "UncertainPlant",
    "force_uncertain_plant",
    "impedance_uncertain_plant",
    "DEFAULT_PCT",
    "DEFAULT_LOAD_RANGE",
    "check_pct",
]

DEFAULT_PCT = 50.0
"""Default relative uncertainty of m_m, b_m, K_s, % (the paper's section 5)."""

DEFAULT_LOAD_RANGE = (0.0, 20.0)
"""Default range of the free load mass (``SEAParams.load_mass``) in the impedance LFT, kg (issue 15)."""


@dataclass(frozen=True)
class UncertainParam:
    """One real uncertain parameter ``value = nominal (1 + rel delta)``, ``delta`` in [-1, 1]."""

    name: str
    """Name (``m_m``, ``b_m``, ``k_s``, ``m_l``, ``k_e``)."""

    nominal: float
    """Centre of the range, in the parameter's unit (kg, N s/m, N/m)."""

    rel: float
    """Half-width of the range relative to ``nominal``, dimensionless (0.5 = +-50 %)."""

    unit: str
    """Unit of ``nominal`` (``kg``, ``N s/m``, ``N/m``)."""

    def value(self, delta: float) -> float:
        """The parameter at ``delta`` (same unit as ``nominal``)."""
        return self.nominal * (1.0 + self.rel * float(delta))


@dataclass(frozen=True)
class UncertainPlant:
    """M(s) = (A, B, C, D) with inputs ``[w_D (n_delta), u (n_u)]`` and outputs ``[z_D (n_delta), y (n_y)]``."""

    kind: str
    """``"force"`` or ``"impedance"``."""

    params: tuple
    """The :class:`UncertainParam` of each Delta channel, in channel order."""

    a: np.ndarray
    """State matrix of M, states [x_m, v_m] (force) or [x_m, v_m, x_l, v_l] (impedance), SI units."""

    b: np.ndarray
    """Input matrix of M (columns: w_D then u = F_m in N)."""

    c: np.ndarray
    """Output matrix of M (rows: z_D then y: F_l in N, or x_l in m and F_l in N)."""

    d: np.ndarray
    """Feedthrough of M."""

    outputs: tuple
    """Names of the measured outputs y."""

    base: SEAParams
    """The SEA the non-uncertain fields (f_max, ee_mass, ...) come from."""

    @property
    def n_delta(self) -> int:
        """Number of real scalar uncertainty blocks."""
        return len(self.params)

    def max_scale(self, direction: npt.ArrayLike) -> float:
        """Largest alpha for which alpha * ``direction`` keeps every parameter > 0 (inf if none shrinks)."""
        out = math.inf
        for p, dlt in zip(self.params, np.asarray(direction, float)):
            if dlt < 0:
                out = min(out, 1.0 / (p.rel * -dlt))
        return out

    def closed_delta(self, delta: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D) of u -> y with Delta = diag(``delta``) closed (the physical plant)."""
        n = self.n_delta
        dl = np.diag(np.asarray(delta, float))
        a, b, c, d = self.a, self.b, self.c, self.d
        b1, b2, c1, c2 = b[:, :n], b[:, n:], c[:n, :], c[n:, :]
        d11, d12, d21, d22 = d[:n, :n], d[:n, n:], d[n:, :n], d[n:, n:]
        x = np.linalg.solve(np.eye(n) - d11 @ dl, np.eye(n))  # (I - D11 Delta)^-1
        return (a + b1 @ dl @ x @ c1, b2 + b1 @ dl @ x @ d12, c2 + d21 @ dl @ x @ c1, d22 + d21 @ dl @ x @ d12)

    def freq(self, omega: npt.ArrayLike) -> np.ndarray:
        """M(j omega) for each frequency: array (n_out, n_in, n_omega)."""
        omega = np.atleast_1d(np.asarray(omega, float))
        nx = self.a.shape[0]
        out = np.empty((self.c.shape[0], self.b.shape[1], omega.size), complex)
        for i, w in enumerate(omega):
            out[:, :, i] = self.c @ np.linalg.solve(1j * w * np.eye(nx) - self.a, self.b) + self.d
        return out

    def sea_params(self, delta: npt.ArrayLike) -> SEAParams:
        """The :class:`~seasim.params.SEAParams` at ``delta`` (for MuJoCo and the exact sampled loop)."""
        vals = {p.name: p.value(dl) for p, dl in zip(self.params, np.asarray(delta, float))}
        base = self.base
        m = vals.get("m_m", base.m_m) / base.m_m
        changes = {
            "m_m": vals.get("m_m", base.m_m),
            "b_m": vals.get("b_m", base.b_m),
            "k_s": vals.get("k_s", base.k_s),
            "nut_mass": base.nut_mass * m,
        }
        if "m_l" in vals:
            changes["load_mass"] = max(vals["m_l"] - base.ee_mass, 0.0)
        if "k_e" in vals:
            changes["env_stiffness"] = max(vals["k_e"], 0.0)
        return base.replace(**changes)

    def describe(self, delta: npt.ArrayLike) -> dict[str, dict[str, float | str]]:
        """Parameter values at ``delta`` by name, with their delta, for reports."""
        return {
            p.name: {
                "value": p.value(dl),
                "unit": p.unit,
                "delta": float(dl),
                "relative_change_pct": 100.0 * p.rel * float(dl),
            }
            for p, dl in zip(self.params, np.asarray(delta, float))
        }


def check_pct(pct: float, field: str = "uncertainty") -> float:
    """Validate an uncertainty in % (0 < pct < 100); the error names ``field``."""
    check(
        isinstance(pct, (int, float)) and not isinstance(pct, bool) and math.isfinite(pct) and 0 < pct < 100,
        field,
        pct,
        "a percentage 0 < p < 100",
    )
    return float(pct)


def force_uncertain_plant(p: SEAParams = PAPER_SEA, pct: float = DEFAULT_PCT) -> UncertainPlant:
    """Eq. 5 with m_m, b_m, K_s each +-``pct`` %: Delta = diag(d_m, d_b, d_k), u = F_m, y = F_l.

    Nut equation (eq. 1 with x_l = 0): m_m x_m'' = F_m - b_m x_m' - F_l, F_l = K_s x_m.
    """
    p.validate()
    r = check_pct(pct) / 100.0
    m0, b0, k0 = p.m_m, p.b_m, p.k_s
    # states x = [x_m, v_m]; inputs [w_m, w_b, w_k, F_m]; outputs [z_m, z_b, z_k, F_l]
    # f = F_m - b0 v - w_b - k0 x - w_k;  v' = (f - w_m)/m0;  z_m = r (f - w_m)
    a = np.array([[0.0, 1.0], [-k0 / m0, -b0 / m0]])
    b = np.array([[0.0, 0.0, 0.0, 0.0], [-1.0 / m0, -1.0 / m0, -1.0 / m0, 1.0 / m0]])
    c = np.array([[-r * k0, -r * b0], [0.0, r * b0], [r * k0, 0.0], [k0, 0.0]])
    d = np.array([[-r, -r, -r, r], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    params = (
        UncertainParam("m_m", m0, r, "kg"),
        UncertainParam("b_m", b0, r, "N s/m"),
        UncertainParam("k_s", k0, r, "N/m"),
    )
    return UncertainPlant("force", params, a, b, c, d, ("F_l",), p)


def impedance_uncertain_plant(
    p: SEAParams = PAPER_SEA,
    pct: float = DEFAULT_PCT,
    load_range: tuple[float, float] = DEFAULT_LOAD_RANGE,
    env_range: tuple[float, float] = (0.0, 120000.0),
) -> UncertainPlant:
    """The free-load plant with m_m, b_m, K_s (+-``pct`` %), m_L and k_e uncertain.

    m_L = ee_mass + load_mass with load_mass in ``load_range`` (kg); k_e in ``env_range`` (N/m; the
    default is [0, 2 K_v] for the paper's K_v = 60 N/mm). Equations (as
    :func:`seasim.design.impedance.free_load_plant`, F_ext = 0, no environment damping)::

        m_m x_m'' = F_m - b_m x_m' - F_s,   F_s = K_s (x_m - x_l)
        m_L x_l'' = F_s - k_e x_l

    Delta = diag(d_m, d_b, d_k, d_L, d_e); u = F_m; y = [x_l, F_l = F_s].
    """
    p.validate()
    r = check_pct(pct) / 100.0
    lo, hi = (float(x) for x in load_range)
    check(0 <= lo < hi, "load_range", load_range, "two load masses 0 <= low < high, kg")
    elo, ehi = (float(x) for x in env_range)
    check(0 <= elo < ehi, "env_range", env_range, "two stiffnesses 0 <= low < high, N/m")
    m0, b0, k0 = p.m_m, p.b_m, p.k_s
    ml0 = p.ee_mass + 0.5 * (lo + hi)
    rl = 0.5 * (hi - lo) / ml0
    ke0 = 0.5 * (elo + ehi)
    re = 0.5 * (ehi - elo) / ke0
    # states [x_m, v_m, x_l, v_l]; inputs [w_m, w_b, w_k, w_L, w_e, F_m]; outputs [z_m, z_b, z_k, z_L, z_e, x_l, F_s]
    # F_s = k0 (x_m - x_l) + w_k;  F_b = b0 v_m + w_b;  F_e = ke0 x_l + w_e
    # f_m = F_m - F_b - F_s; v_m' = (f_m - w_m)/m0; z_m = r (f_m - w_m)
    # f_l = F_s - F_e;       v_l' = (f_l - w_L)/ml0; z_L = rl (f_l - w_L)
    fm_x = np.array([-k0, -b0, k0, 0.0])  # f_m in terms of the state
    fm_u = np.array([0.0, -1.0, -1.0, 0.0, 0.0, 1.0])
    fl_x = np.array([k0, 0.0, -k0 - ke0, 0.0])
    fl_u = np.array([0.0, 0.0, 1.0, 0.0, -1.0, 0.0])
    em = np.array([-1.0, 0, 0, 0, 0, 0])
    el = np.array([0, 0, 0, -1.0, 0, 0])
    a = np.zeros((4, 4))
    a[0, 1] = 1.0
    a[2, 3] = 1.0
    a[1] = fm_x / m0
    a[3] = fl_x / ml0
    b = np.zeros((4, 6))
    b[1] = (fm_u + em) / m0
    b[3] = (fl_u + el) / ml0
    c = np.vstack(
        [
            r * fm_x,
            [0.0, r * b0, 0.0, 0.0],
            [r * k0, 0.0, -r * k0, 0.0],
            rl * fl_x,
            [0.0, 0.0, re * ke0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [k0, 0.0, -k0, 0.0],
        ]
    )
    d = np.zeros((7, 6))
    d[0] = r * (fm_u + em)
    d[3] = rl * (fl_u + el)
    d[6, 2] = 1.0
    params = (
        UncertainParam("m_m", m0, r, "kg"),
        UncertainParam("b_m", b0, r, "N s/m"),
        UncertainParam("k_s", k0, r, "N/m"),
        UncertainParam("m_l", ml0, rl, "kg"),
        UncertainParam("k_e", ke0, re, "N/m"),
    )
    return UncertainPlant("impedance", params, a, b, c, d, ("x_l", "F_l"), p)
