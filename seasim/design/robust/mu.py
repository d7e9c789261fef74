"""Structured singular value bounds of a frequency response with real-scalar and complex blocks.

Two upper bounds are computed:

- :func:`complex_upper` - dkpy's ``SsvLmiBisection`` (LMI, CLARABEL) with every block complex:
  a real parameter treated as a complex disc, so this bounds the *complex* mu, which is an upper
  bound of the mixed (real) mu too. dkpy 0.1.9 refuses real blocks ("Real diagonal perturbations
  are not yet supported"), hence
- :func:`mixed_upper` - the mixed-mu (D, G) bound of Fan, Tits and Doyle (IEEE TAC 36(1), 1991)
  as the generalised eigenvalue problem of Young, Newlin and Doyle (1995): for D > 0 (block
  diagonal, commuting with Delta) and G = G^H (nonzero on the real blocks only),

      beta^2 = lambda_max( D^-1/2 [M^H D M + j (G M - M^H G)] D^-1/2 )

  is an upper bound of mu for *any* such (D, G); it is minimised over (log D, G) with
  Nelder-Mead starting from G = 0 and the Osborne-like D balancing M. Any point is a valid bound,
  so an imperfect minimisation can only make it conservative, never optimistic. With G = 0 it is
  the complex D bound (checked against dkpy in the tests).

Blocks are given as a list of ``("real", 1)`` (a real scalar) or ``("complex", n)`` (a complex
full n x n block).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal, overload

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

if TYPE_CHECKING:
    from .mixed_lmi import MixedMuLMI

__all__ = ["mixed_upper", "mixed_upper_curve", "complex_upper", "rank_one_real_mu", "scaled_beta"]

Blocks = Sequence[tuple[str, int]]
"""A block structure: ``("real", 1)`` or ``("complex", n)`` per block, in the order of M's rows."""


def _sizes(blocks: Blocks) -> list[int]:
    return [int(n) for _kind, n in blocks]


def _expand(blocks: Blocks, dvec: np.ndarray, gvec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d: list[float] = []
    g: list[float] = []
    gi = 0
    for (kind, n), dv in zip(blocks, dvec):
        d += [dv] * n
        if kind == "real":
            g += [gvec[gi]] * n
            gi += 1
        else:
            g += [0.0] * n
    return np.array(d), np.array(g)


def _beta(m: np.ndarray, d: np.ndarray, g: np.ndarray) -> float:
    dm = np.diag(d)
    gm = np.diag(g)
    h = m.conj().T @ dm @ m + 1j * (gm @ m - m.conj().T @ gm)
    s = 1.0 / np.sqrt(d)
    h = (s[:, None] * h) * s[None, :]
    h = 0.5 * (h + h.conj().T)
    lam = float(np.linalg.eigvalsh(h)[-1])
    return math.sqrt(max(lam, 0.0))


@overload
def mixed_upper(
    m: np.ndarray,
    blocks: Blocks,
    use_g: bool = True,
    tries: int = 2,
    start: npt.ArrayLike | None = None,
    return_scaling: Literal[False] = False,
) -> float: ...


@overload
def mixed_upper(
    m: np.ndarray,
    blocks: Blocks,
    use_g: bool = True,
    tries: int = 2,
    start: npt.ArrayLike | None = None,
    *,
    return_scaling: Literal[True],
) -> tuple[float, np.ndarray]: ...


def mixed_upper(
    m: np.ndarray,
    blocks: Blocks,
    use_g: bool = True,
    tries: int = 2,
    start: npt.ArrayLike | None = None,
    return_scaling: bool = False,
) -> float | tuple[float, np.ndarray]:
    """Upper bound of mu_Delta(M) for the block structure ``blocks`` (see the module doc).

    ``use_g=False`` restricts to G = 0 (the complex-mu D bound). ``start``: a scaling vector
    (log D without the last block, then G) from a neighbouring frequency to start from; with
    ``return_scaling`` the result is ``(bound, scaling)``.
    """
    m = np.asarray(m, complex)
    sizes = _sizes(blocks)
    assert sum(sizes) == m.shape[0] == m.shape[1], (sizes, m.shape)
    nb = len(blocks)
    nr = sum(1 for k, _n in blocks if k == "real")
    # initial D: balance row/column norms of the block partitions (last block fixed to 1)
    idx = np.cumsum([0] + sizes)
    rown = np.array([np.linalg.norm(m[idx[i] : idx[i + 1], :]) + 1e-300 for i in range(nb)])
    coln = np.array([np.linalg.norm(m[:, idx[i] : idx[i + 1]]) + 1e-300 for i in range(nb)])
    logd0 = np.log(coln / rown)  # D^(1/2) M D^(-1/2) balancing: d_i ~ col_i / row_i
    logd0 = logd0 - logd0[-1]

    def f(x: np.ndarray) -> float:
        logd = np.concatenate([x[: nb - 1], [0.0]])
        gv = x[nb - 1 :] if use_g else np.zeros(nr)
        d, g = _expand(blocks, np.exp(np.clip(logd, -60, 60)), gv)
        return _beta(m, d, g)

    x0 = np.concatenate([logd0[: nb - 1], np.zeros(nr if use_g else 0)])
    starts = [x0, np.zeros_like(x0)] + ([np.asarray(start, float)] if start is not None else [])
    vals = [f(x) for x in starts]
    x = starts[int(np.argmin(vals))]
    best = min(min(vals), float(np.linalg.norm(m, 2)))
    if x.size == 0:
        return (best, x) if return_scaling else best
    for _ in range(tries):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = minimize(
                f,
                x,
                method="Nelder-Mead",
                options={
                    "xatol": 1e-7,
                    "fatol": 1e-9 * max(best, 1e-12),
                    "maxiter": 400 * x.size,
                    "maxfev": 600 * x.size,
                    "adaptive": True,
                },
            )
        if res.fun < best * (1 - 1e-6):
            best, x = float(res.fun), res.x
        elif res.fun <= best:
            best, x = float(res.fun), res.x
            break
    return (best, x) if return_scaling else best


def scaled_beta(m: np.ndarray, blocks: Blocks, d_blocks: npt.ArrayLike, g_real: npt.ArrayLike) -> float:
    """The (D, G) bound beta of ``m`` for block scalings ``d_blocks`` (> 0) and real-block ``g_real``."""
    d_blocks = np.asarray(d_blocks, float)
    if np.any(d_blocks <= 0):
        return math.inf
    d, g = _expand(blocks, d_blocks, np.asarray(g_real, float))
    return _beta(np.asarray(m, complex), d, g)


_LMI_CACHE: dict[tuple[tuple[str, int], ...], MixedMuLMI] = {}


def mixed_upper_curve(n_omega: np.ndarray, blocks: Blocks, use_g: bool = True, lmi: bool = True) -> np.ndarray:
    """The mixed-mu upper bound at every frequency of ``n_omega`` (shape (n, n, n_omega)).

    The balanced complex bound ||D0^1/2 M D0^-1/2|| (:func:`_balance`) is the top of a bisection
    on the LMI of :class:`~seasim.design.robust.mixed_lmi.MixedMuLMI` (``lmi=True``), whose every
    candidate scaling is re-verified exactly; ``lmi=False`` uses Nelder-Mead (:func:`mixed_upper`).
    """
    from .mixed_lmi import MixedMuLMI

    lmi_blocks = tuple(blocks if use_g else [("complex", n) if k == "real" else (k, n) for k, n in blocks])
    solver = None
    if lmi:
        solver = _LMI_CACHE.get(lmi_blocks)
        if solver is None:
            solver = _LMI_CACHE.setdefault(lmi_blocks, MixedMuLMI(lmi_blocks))
    out = []
    for i in range(n_omega.shape[2]):
        m = _balance(np.asarray(n_omega[:, :, i], complex), blocks)
        v = float(np.linalg.norm(m, 2))  # the balanced complex bound: a valid top
        if solver is None:
            v = mixed_upper(m, blocks, use_g, tries=1)
        else:

            def verify(dv: np.ndarray, gv: np.ndarray, m: np.ndarray = m) -> float:
                return scaled_beta(m, blocks, dv, gv if use_g else np.zeros_like(gv))

            v = min(v, solver.bound(m, v, verify))
        out.append(v)
    return np.array(out)


def _balance(m: np.ndarray, blocks: Blocks, iterations: int = 20) -> np.ndarray:
    """D^1/2 M D^-1/2 with a block-diagonal D balancing the block row and column norms (Osborne).

    mu is invariant under this similarity; it only makes the LMI well scaled.
    """
    sizes = _sizes(blocks)
    idx = np.cumsum([0] + sizes)
    s = np.ones(m.shape[0])
    x = m.copy()
    for _ in range(iterations):
        for i in range(len(sizes)):
            sl = slice(idx[i], idx[i + 1])
            row = np.linalg.norm(np.delete(x[sl, :], np.s_[idx[i] : idx[i + 1]], axis=1))
            col = np.linalg.norm(np.delete(x[:, sl], np.s_[idx[i] : idx[i + 1]], axis=0))
            if row > 0 and col > 0:
                f = math.sqrt(col / row)
                s[sl] *= f
                x[sl, :] *= f
                x[:, sl] /= f
    return x


def complex_upper(n_omega: np.ndarray, blocks: Blocks) -> np.ndarray:
    """dkpy's LMI upper bound with every block complex (real scalars as complex 1x1 full blocks).

    Each frequency is balanced first (:func:`_balance`, mu-invariant) and solved on its own;
    where dkpy's bisection or the CLARABEL solver fails the value is nan.
    """
    import dkpy

    structure = [dkpy.ComplexFullBlock(n, n) for _kind, n in blocks]
    out = np.full(n_omega.shape[2], math.nan)
    for i in range(n_omega.shape[2]):
        m = _balance(np.asarray(n_omega[:, :, i], complex), blocks)
        solver = dkpy.SsvLmiBisection(
            solver_params={"solver": "CLARABEL"},
            n_jobs=1,
            bisection_rtol=1e-3,
            initial_guess=1.001 * float(np.linalg.norm(m, 2)),
        )
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                mu, _dl, _dr, _info = solver.compute_ssv(m[:, :, None], structure)
        except BaseException as exc:  # noqa: BLE001 - CLARABEL raises a pyo3 PanicException (BaseException)
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            continue
        if mu[0] is not None:
            out[i] = float(mu[0])
    return out


def rank_one_real_mu(a: np.ndarray, b: np.ndarray) -> float:
    """Exact real mu of the rank-one matrix M = a b^H for n real scalar blocks.

    mu = min over x in R of sum_i |Re c_i + x Im c_i|, c_i = a_i conj(b_i) (Young, "The rank one mixed
    mu problem and 'Kharitonov-type' analysis", Automatica 30(12), 1994; Chen, Fan and Nett 1994).
    The sum is convex and piecewise linear in x, so its minimum is at a breakpoint (or x = 0).
    """
    c = np.asarray(a, complex) * np.conj(np.asarray(b, complex))
    cand = [0.0] + [-ci.real / ci.imag for ci in c if abs(ci.imag) > 1e-300]
    return float(min(np.sum(np.abs(c.real + x * c.imag)) for x in cand))
