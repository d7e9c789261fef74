"""The moment arm r(q) of a linear actuator mounted across a hinge, vectorised over SEAs.

The housing is pinned to the proximal link at A, the end-effector rod to the distal link at
B. With a = A - O (O: joint origin), b = B(q=0) - O, both in the proximal link frame, and n
the unit joint axis, the rotation R_n(q) of b gives (Rodrigues)

    a . R_n(q) b = C1 cos q + C2 sin q + C3 (1 - cos q),
    C1 = a . b,   C2 = a . (n x b),   C3 = (a . n)(n . b),

so that the actuator length and the moment arm are

    L(q)^2 = |a|^2 + |b|^2 - 2 (C1 cos q + C2 sin q + C3 (1 - cos q)),
    r(q) = dL/dq = (C1 sin q - C2 cos q - C3 sin q) / L(q).

A pushing SEA force F_l (positive when the springs are compressed, the bench's sign) makes
the joint torque tau = r(q) F_l (virtual work: tau dq = F_l dL).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["MomentArm"]


@dataclass(frozen=True)
class MomentArm:
    """Geometry of ``n`` actuators across ``n`` hinges (arrays of length n)."""

    c1: np.ndarray
    """a . b, m^2."""
    c2: np.ndarray
    """a . (n x b), m^2."""
    c3: np.ndarray
    """(a . n)(n . b), m^2."""
    s: np.ndarray
    """|a|^2 + |b|^2, m^2."""
    c13: np.ndarray = field(init=False, repr=False, compare=False)
    """c1 - c3, m^2 (precomputed for the allocation-free :meth:`r_into`)."""

    def __post_init__(self):
        object.__setattr__(self, "c13", self.c1 - self.c3)

    @classmethod
    def from_vectors(cls, a, b, n) -> "MomentArm":
        """From (k, 3) arrays ``a``, ``b`` (m) and unit axes ``n`` in the proximal frame."""
        a, b, n = (np.atleast_2d(np.asarray(x, float)) for x in (a, b, n))
        n = n / np.linalg.norm(n, axis=1, keepdims=True)
        return cls(
            np.einsum("ij,ij->i", a, b),
            np.einsum("ij,ij->i", a, np.cross(n, b)),
            np.einsum("ij,ij->i", a, n) * np.einsum("ij,ij->i", n, b),
            np.einsum("ij,ij->i", a, a) + np.einsum("ij,ij->i", b, b),
        )

    def length(self, q) -> np.ndarray:
        """Actuator length L(q) from pin A to pin B, m."""
        q = np.asarray(q, float)
        cq = np.cos(q)
        return np.sqrt(self.s - 2.0 * (self.c1 * cq + self.c2 * np.sin(q) + self.c3 * (1.0 - cq)))

    def r(self, q) -> np.ndarray:
        """Moment arm r(q) = dL/dq, m/rad (joint torque per newton of pushing SEA force)."""
        q = np.asarray(q, float)
        sq = np.sin(q)
        return ((self.c1 - self.c3) * sq - self.c2 * np.cos(q)) / self.length(q)

    def r_into(self, q: np.ndarray, out: np.ndarray, w1: np.ndarray, w2: np.ndarray) -> np.ndarray:
        """:meth:`r` into ``out`` without allocation (``w1``, ``w2``: (n,) scratch arrays)."""
        np.cos(q, out=w1)
        np.sin(q, out=w2)
        np.multiply(self.c13, w1, out=out)  # (c1 - c3) cos q
        out += self.c3
        np.multiply(self.c2, w2, out=w1)  # w1 = c2 sin q (cos q no longer needed)
        out += w1
        out *= -2.0
        out += self.s
        np.sqrt(out, out=out)  # out = L(q)
        np.multiply(self.c13, w2, out=w2)  # (c1 - c3) sin q
        np.cos(q, out=w1)
        w1 *= self.c2
        w2 -= w1  # numerator
        np.divide(w2, out, out=out)
        return out
