"""The real-parametric lower bound: the smallest multiple of the box that destabilises the loop.

dkpy has no real-mu lower bound (its ``StructuredSingularValue`` gives upper bounds only), so it is
written here as a search over the parameter box on the *exact* sampled-data loop
(:func:`~seasim.design.robust.loop.sampled_stability`):

1. rays through every vertex of the box, the 2n axis directions and ``n_random`` seeded random
   directions on the box surface: along each ray alpha is stepped on a grid up to the physical
   limit (:meth:`UncertainPlant.max_scale`, every parameter > 0) or ``alpha_cap`` and the first
   unstable step is bisected to 1e-4 relative;
2. coordinate refinement of the best ray (each delta_i moved over [-1, 1] in turn, twice).

The result ``alpha*`` is an upper bound of the true stability margin k_m (a real parameter set
at alpha* times the box *is* unstable): ``km_upper = alpha*``, ``mu_rs_lower = 1 / alpha*``; with
the destabilising parameters and the frequency of the pole that leaves the unit disc there.
No unstable point found means mu_lower = 0 on the searched range (reported as such).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import numpy.typing as npt

from .loop import sampled_stability
from .uncertainty import UncertainPlant

__all__ = ["ALPHA_CAP", "first_instability", "lower_bound_search"]

ALPHA_CAP = 4.0
"""Largest multiple of the uncertainty box the search tries (where the parameters allow), dimensionless."""

_MARGIN = 1e-9


def _unstable(up: UncertainPlant, parts: dict, delta: npt.ArrayLike, delay: int) -> bool:
    rad, _w = sampled_stability(up, parts, delta, delay)
    return rad >= 1.0 - _MARGIN


def first_instability(
    up: UncertainPlant,
    parts: dict,
    direction: npt.ArrayLike,
    delay_samples: int = 1,
    alpha_cap: float = ALPHA_CAP,
    steps: int = 40,
) -> float:
    """Smallest alpha on the ray alpha * ``direction`` with an unstable sampled loop (inf if none)."""
    ray = np.asarray(direction, float)
    top = min(alpha_cap, 0.999 * up.max_scale(ray))
    grid = np.linspace(0.0, top, steps + 1)[1:]
    prev = 0.0
    for a in grid:
        if _unstable(up, parts, a * ray, delay_samples):
            lo, hi = prev, a
            while hi - lo > 1e-4 * hi:
                mid = 0.5 * (lo + hi)
                if _unstable(up, parts, mid * ray, delay_samples):
                    hi = mid
                else:
                    lo = mid
            return float(hi)
        prev = a
    return math.inf


def lower_bound_search(
    up: UncertainPlant,
    parts: dict,
    delay_samples: int = 1,
    n_random: int = 48,
    seed: int = 0,
    alpha_cap: float = ALPHA_CAP,
) -> dict:
    """Search the box for the smallest destabilising multiple (see the module doc).

    Returns ``alpha`` (inf if none found), ``delta`` (the destabilising point, alpha times the
    direction), ``frequency_rad_s`` (angle of the unstable pole / dt at that point), ``radius``,
    ``rays`` (number tried) and ``nominal_stable``.
    """
    n = up.n_delta
    nominal, _ = sampled_stability(up, parts, np.zeros(n), delay_samples)
    if nominal >= 1.0 - _MARGIN:
        return {
            "alpha": 0.0,
            "delta": [0.0] * n,
            "frequency_rad_s": None,
            "radius": nominal,
            "rays": 0,
            "nominal_stable": False,
        }
    rays = [np.array(v, float) for v in itertools.product((-1.0, 1.0), repeat=n)]
    for i in range(n):
        for s in (-1.0, 1.0):
            e = np.zeros(n)
            e[i] = s
            rays.append(e)
    rng = np.random.default_rng(seed)
    for _ in range(n_random):
        v = rng.uniform(-1.0, 1.0, n)
        v[rng.integers(n)] = rng.choice((-1.0, 1.0))
        rays.append(v)
    best = math.inf
    best_dir: np.ndarray | None = None
    for v in rays:
        a = first_instability(up, parts, v, delay_samples, min(alpha_cap, best))
        if a < best:
            best, best_dir = a, v
    count = len(rays)
    if best_dir is not None:
        for _sweep in range(2):
            for i in range(n):
                for x in np.linspace(-1.0, 1.0, 9):
                    v = best_dir.copy()
                    v[i] = x
                    if np.max(np.abs(v)) < 1.0:
                        continue
                    a = first_instability(up, parts, v, delay_samples, min(alpha_cap, best * 1.0001))
                    count += 1
                    if a < best:
                        best, best_dir = a, v
    if best_dir is None:
        return {
            "alpha": math.inf,
            "delta": None,
            "frequency_rad_s": None,
            "radius": None,
            "rays": count,
            "nominal_stable": True,
        }
    delta = best * best_dir
    rad, w = sampled_stability(up, parts, delta, delay_samples)
    return {
        "alpha": float(best),
        "delta": [float(x) for x in delta],
        "frequency_rad_s": w,
        "radius": rad,
        "rays": count,
        "nominal_stable": True,
    }
