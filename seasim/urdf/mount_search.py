"""``--mount auto``: SEA pins placed on the links so that the moment arm r(q) works over the whole joint range.

For a hinge with origin O and axis n, the housing pin A (proximal link) and the rod pin B
(distal link) lie in one plane normal to n, at a common offset h along it:
A - O = h n + a1 e1 + a2 e2 and B(q = 0) - O = h n + b1 e1 + b2 e2 (e1, e2: a basis of the plane).
The five numbers are searched with :func:`scipy.optimize.differential_evolution` (seeded: the
same URDF gives the same pins) to maximise the smallest |r(q)| over the joint range, and the
largest second (a small weight), under these constraints:

- r(q) of one sign with |r| >= 5 mm (:data:`MIN_ARM`) over the range;
- the nut travel covers the stroke: max |L(q) - L(q_mid)| <= 90 % of ``nut_travel``;
- the actuator is at least :data:`MIN_LENGTH` long (the bench's chain fits);
- each pin lies within its link's geometry (:func:`~seasim.urdf.link_boxes.link_boxes`) seen along
  the joint axis: its position in the plane is on the link, and the offset h lies within the two
  links' extent along the axis (links side by side on a hinge: the clevis brackets span the gap).

A linear actuator's r(q) vanishes where A, O and B line up, twice per turn, 180 deg apart: no
placement turns a joint through 180 deg or more. When no placement exists the error names a
``--range`` (centred on the start pose) for which the search succeeds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import differential_evolution

from ..errors import SeasimError
from ..params import SEAParams
from .kinematics import Kinematics
from .link_boxes import distance_outside, link_boxes

__all__ = ["MIN_ARM", "MIN_LENGTH", "Placement", "search_mount", "why_not", "place_all"]

MIN_ARM = 0.005
"""Smallest |r| accepted over the joint range, m (the importer's check)."""
MIN_LENGTH = 0.08
"""Shortest actuator (pin to pin) over the range, m: the bench's chain (motor, nut, rod) needs it."""
_STROKE_SHARE = 0.9
"""Share of the nut travel the stroke may use (x_m stays inside the travel with a margin)."""
_ARM_MARGIN = 0.0005
"""The search must clear MIN_ARM by this much (m), so that the importer's own check passes."""
_SECOND = 0.01
"""Weight of the largest |r| against the smallest in the objective."""
_AXIAL_SAMPLES = 9
"""Points along the joint axis at which a pin is tested against its link (the pin is on the link seen along n)."""
_SPANS_DEG = (150.0, 120.0, 90.0, 60.0, 30.0)
"""Ranges tried, widest first, when suggesting a ``--range``."""


@dataclass(frozen=True)
class Placement:
    """The pins found for one joint."""

    proximal: tuple
    """Housing pin A, parent link frame, m."""
    distal: tuple
    """Rod pin B, child link frame, m."""
    r_min: float
    """Smallest |r| over the range, m."""
    r_max: float
    """Largest |r| over the range, m."""
    stroke: float
    """max |L(q) - L(q_mid)|, m."""
    sources: tuple
    """(parent, child): what each link's geometry came from (collision, visual, inertia, none)."""


def _basis(n: np.ndarray) -> tuple:
    trial = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = trial - np.dot(trial, n) * n
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


class _Problem:
    """The objective of one joint over a range [lo, hi] (vectorised over candidates)."""

    def __init__(self, kin: Kinematics, joint: str, lo: float, hi: float, params: SEAParams, plan) -> None:
        j = kin.joints[joint]
        self.j, self.n = j, j.axis_parent / np.linalg.norm(j.axis_parent)
        self.e1, self.e2 = _basis(self.n)
        self.parent, src_p = link_boxes(kin, j.parent, plan)
        child, src_c = link_boxes(kin, j.child, plan)
        self.child = tuple(b.moved(np.asarray(j.pos, float), j.rot) for b in child)  # parent frame, q = 0
        self.sources = (src_p, src_c)
        self.q = np.linspace(lo, hi, 61)
        self.q_mid = 0.5 * (lo + hi)
        self.travel = _STROKE_SHARE * params.nut_travel
        O = np.asarray(j.pos, float)
        self.O = O
        bounds = []
        cp = np.vstack([b.corners() for b in self.parent]) - O
        cc = np.vstack([b.corners() for b in self.child]) - O
        self.axial = [(float((c @ self.n).min()), float((c @ self.n).max())) for c in (cp, cc)]
        h_lo = min(lo_ for lo_, _ in self.axial)
        h_hi = max(hi_ for _, hi_ in self.axial)
        bounds.append((h_lo - 1e-6, h_hi + 1e-6))
        for corners in (cp, cc):
            ext = float(np.abs(corners @ np.column_stack([self.e1, self.e2])).max()) + 1e-3
            bounds += [(-ext, ext), (-ext, ext)]
        self.bounds = bounds

    def pins(self, x: np.ndarray) -> tuple:
        """(A - O, B(0) - O), each (k, 3), parent frame, for candidates x (5, k)."""
        h, a1, a2, b1, b2 = (np.atleast_1d(v)[:, None] for v in x)
        a = h * self.n + a1 * self.e1 + a2 * self.e2
        b = h * self.n + b1 * self.e1 + b2 * self.e2
        return a, b

    def _outside(self, boxes, p: np.ndarray, axial: tuple) -> np.ndarray:
        """Distance of pins ``p`` (k, 3) from ``boxes`` seen along the axis (the clevis spans the axial gap)."""
        t = np.linspace(0.0, 1.0, _AXIAL_SAMPLES)
        h = p @ self.n
        shift = (axial[0] - h)[:, None] + t[None, :] * (axial[1] - axial[0])  # (k, T): along n, over the link
        pts = self.O + p[:, None, :] + shift[..., None] * self.n
        return distance_outside(boxes, pts.reshape(-1, 3)).reshape(len(p), -1).min(axis=1)

    def measures(self, x: np.ndarray) -> tuple:
        """(signed smallest arm, largest |r|, stroke, shortest length, pin distance outside) per candidate."""
        a, b = self.pins(x)
        c1 = np.einsum("ij,ij->i", a, b)[:, None]
        c2 = np.einsum("ij,ij->i", a, np.cross(self.n, b))[:, None]
        c3 = (a @ self.n * (b @ self.n))[:, None]
        s = (np.einsum("ij,ij->i", a, a) + np.einsum("ij,ij->i", b, b))[:, None]
        q = np.append(self.q, self.q_mid)[None, :]
        L2 = s - 2.0 * (c1 * np.cos(q) + c2 * np.sin(q) + c3 * (1.0 - np.cos(q)))
        L = np.sqrt(np.clip(L2, 1e-12, None))
        r = ((c1 - c3) * np.sin(q) - c2 * np.cos(q)) / L
        r, L, L_mid = r[:, :-1], L[:, :-1], L[:, -1:]
        arm = np.maximum(r.min(axis=1), (-r).min(axis=1))
        outside = self._outside(self.parent, a, self.axial[0]) + self._outside(self.child, b, self.axial[1])
        stroke = np.abs(L - L_mid).max(axis=1)
        return arm, np.abs(r).max(axis=1), stroke, L.min(axis=1), outside

    def cost(self, x: np.ndarray) -> np.ndarray:
        arm, r_max, stroke, L_min, outside = self.measures(x)
        penalty = (
            np.clip(stroke - self.travel, 0.0, None)
            + np.clip(MIN_LENGTH - L_min, 0.0, None)
            + outside
            + np.clip(MIN_ARM + _ARM_MARGIN - arm, 0.0, None)
        )
        return -(arm + _SECOND * r_max) + 10.0 * penalty

    def solve(self) -> Placement | None:
        res = differential_evolution(
            self.cost,
            self.bounds,
            seed=0,
            popsize=20,
            maxiter=250,
            tol=1e-9,
            polish=False,
            vectorized=True,
            updating="deferred",
        )
        x = np.asarray(res.x, float)[:, None]
        arm, r_max, stroke, L_min, outside = (float(v[0]) for v in self.measures(x))
        ok = (
            arm >= MIN_ARM + 0.5 * _ARM_MARGIN
            and stroke <= self.travel + 1e-9
            and L_min >= MIN_LENGTH - 1e-9
            and outside <= 1e-9
        )
        if not ok:
            return None
        a, b = (v[0] for v in self.pins(x))
        A = self.O + a
        B = self.j.rot.T @ b
        return Placement(tuple(float(v) for v in A), tuple(float(v) for v in B), arm, r_max, stroke, self.sources)


def _limits(kin: Kinematics, joint: str) -> tuple:
    j = kin.joints[joint]
    return (j.lower, j.upper) if j.lower is not None else (-math.pi, math.pi)


def search_mount(kin: Kinematics, joint: str, params: SEAParams, plan=None, rng: tuple | None = None):
    """The best :class:`Placement` of an SEA across ``joint`` over ``rng`` (rad; default its range), or None."""
    lo, hi = rng if rng is not None else _limits(kin, joint)
    if hi - lo >= math.pi - 1e-9:
        return None
    return _Problem(kin, joint, lo, hi, params, plan).solve()


def _suggest(kin: Kinematics, joint: str, params: SEAParams, plan) -> tuple | None:
    """(lo, hi) deg: the widest range of :data:`_SPANS_DEG` around the start angle that a placement covers."""
    lo, hi = _limits(kin, joint)
    start = 0.0 if lo <= 0.0 <= hi else float(np.clip(0.0, lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo)))
    tried = {(round(lo, 9), round(hi, 9))}  # the full range failed already
    for span in _SPANS_DEG:
        half = math.radians(span) / 2
        a, b = max(lo, start - half), min(hi, start + half)
        if b - a < math.radians(span) - 1e-9:  # against a limit: slide inside it
            a, b = (lo, min(hi, lo + 2 * half)) if a == lo else (max(lo, hi - 2 * half), hi)
        if b - a >= math.pi - 1e-9 or b - a < math.radians(10) or (round(a, 9), round(b, 9)) in tried:
            continue
        tried.add((round(a, 9), round(b, 9)))
        if search_mount(kin, joint, params, plan, (a, b)) is not None:
            return math.ceil(math.degrees(a) - 1e-9), math.floor(math.degrees(b) + 1e-9)
    return None


def why_not(kin: Kinematics, joint: str, params: SEAParams, plan=None) -> tuple:
    """(range searched, why no placement exists, the flag that fixes it) for a joint :func:`search_mount` failed."""
    lo, hi = _limits(kin, joint)
    j = kin.joints[joint]
    why = (
        "a linear SEA cannot turn a joint through 180 deg or more"
        if math.degrees(hi - lo) >= 180 - 1e-6
        else f"no pins on links {j.parent!r} and {j.child!r} give a moment arm of one sign >= {MIN_ARM * 1e3:.0f} mm "
        f"within the nut travel +-{params.nut_travel} m"
    )
    what = f"{joint} [{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg" + (
        " (continuous, no limit)" if j.lower is None else ""
    )
    sug = _suggest(kin, joint, params, plan)
    fix = f"--range {joint}={sug[0]}:{sug[1]}" if sug is not None else f"--mount {joint}=RHO,HOUSING,LATERAL"
    return what, why, fix


def place_all(kin: Kinematics, mounts, plan=None) -> list:
    """The :class:`Placement` of each of ``mounts`` (:class:`~seasim.urdf.mount.SEAMount`), or one
    :class:`SeasimError` line naming every joint without one and the ``--range`` flags that work."""
    found = [search_mount(kin, m.joint, m.params, plan) for m in mounts]
    bad = [why_not(kin, m.joint, m.params, plan) for m, p in zip(mounts, found) if p is None]
    if bad:
        reasons = sorted({b[1] for b in bad})
        raise SeasimError(
            "--mount auto",
            "; ".join(b[0] for b in bad),
            f"joint ranges an SEA can cover ({'; '.join(reasons)}); give " + " ".join(b[2] for b in bad),
        )
    return found
