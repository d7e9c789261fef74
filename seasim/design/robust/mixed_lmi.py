"""The mixed-mu (D, G) upper bound as an LMI, solved with cvxpy/CLARABEL and verified.

For M (n x n) and Delta = diag(real scalars, complex full blocks), beta is an upper bound of mu
if there are D = diag(d_i I) > 0 and G = diag(g_i) (real blocks only) with

    M^H D M - beta^2 D + j (G M - M^H G) < 0        (Fan, Tits and Doyle, IEEE TAC 36(1), 1991).

With ``D = sum d_i E_i`` this is affine in (d, g) for fixed beta: ``sum d_i (M^H E_i M - beta^2 E_i)
+ sum g_i j (E_i M - M^H E_i)``; the constant matrices are cvxpy Parameters, so the problem is
compiled once per block structure and re-solved per frequency and bisection step. Each feasible
(D, G) the solver returns is *re-checked* exactly (:func:`seasim.design.robust.mu.scaled_beta`,
one Hermitian eigenvalue problem), so the reported bound never rests on solver tolerances.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["MixedMuLMI"]


def _embed(h: np.ndarray) -> np.ndarray:
    """Real symmetric embedding [[Re, -Im], [Im, Re]] of a Hermitian matrix."""
    return np.block([[h.real, -h.imag], [h.imag, h.real]])


class MixedMuLMI:
    """A compiled mixed-mu LMI for one block structure (``[("real", 1) | ("complex", n), ...]``)."""

    def __init__(self, blocks: Sequence[tuple[str, int]]) -> None:
        import cvxpy as cp

        self.blocks = list(blocks)
        sizes = [int(n) for _k, n in self.blocks]
        self.n = sum(sizes)
        self.idx = np.cumsum([0] + sizes)
        self.real = [i for i, (k, _n) in enumerate(self.blocks) if k == "real"]
        nb = len(self.blocks)
        self.d = cp.Variable(nb)
        self.g = cp.Variable(len(self.real))
        self.pa = [cp.Parameter((2 * self.n, 2 * self.n), symmetric=True) for _ in range(nb)]
        self.pb = [cp.Parameter((2 * self.n, 2 * self.n), symmetric=True) for _ in self.real]
        expr = sum(self.d[i] * self.pa[i] for i in range(nb))
        if self.real:
            expr = expr + sum(self.g[j] * self.pb[j] for j in range(len(self.real)))
        self.t = cp.Variable()
        cons = [self.d >= 1.0, self.d <= 1e4, expr << self.t * np.eye(2 * self.n)]
        if self.real:
            cons += [self.g >= -1e4, self.g <= 1e4]
        # always feasible (t free): beta is admissible iff the optimal t < 0
        self.problem = cp.Problem(cp.Minimize(self.t), cons)

    def _selectors(self) -> list[np.ndarray]:
        out = []
        for i in range(len(self.blocks)):
            e = np.zeros(self.n)
            e[self.idx[i] : self.idx[i + 1]] = 1.0
            out.append(np.diag(e))
        return out

    def _feasible(self, m: np.ndarray, beta: float) -> tuple[np.ndarray, np.ndarray] | None:
        import cvxpy as cp

        es = self._selectors()
        for i, e in enumerate(es):
            h = m.conj().T @ e @ m - beta**2 * e
            self.pa[i].value = _embed(0.5 * (h + h.conj().T))
        for j, i in enumerate(self.real):
            e = es[i]
            h = 1j * (e @ m - m.conj().T @ e)
            self.pb[j].value = _embed(0.5 * (h + h.conj().T))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                self.problem.solve(solver=cp.CLARABEL)
        except BaseException as exc:  # noqa: BLE001 - CLARABEL can raise a pyo3 PanicException
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            return None
        if self.problem.status not in ("optimal", "optimal_inaccurate") or self.d.value is None:
            return None
        if self.t.value is None or self.t.value >= 0:
            return None
        return np.asarray(self.d.value, float), (np.asarray(self.g.value, float) if self.real else np.zeros(0))

    def bound(
        self,
        m: np.ndarray,
        top: float,
        verify: Callable[[np.ndarray, np.ndarray], float],
        rtol: float = 1e-3,
        max_steps: int = 16,
    ) -> float:
        """Bisect beta in (0, ``top``]; return the best *verified* bound (``top`` if none better).

        ``verify(d, g)`` recomputes the bound of a candidate scaling exactly.
        """
        lo, best = 0.0, float(top)
        for _ in range(max_steps):
            if best - lo <= rtol * best:
                break
            mid = 0.5 * (lo + best)
            sol = self._feasible(m, mid)
            if sol is None:
                lo = mid
                continue
            b = verify(*sol)
            if math.isfinite(b) and b < best:
                best = max(b, mid) if b >= mid else b
            else:
                lo = mid
        return best
