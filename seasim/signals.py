"""Reference and disturbance signals of the paper's section 5, sampled at given times.

- :func:`gaussian_sine`: w(t) = A exp(-(t - t_f)^2 / (2 sigma^2)) sin(omega t), the
  "exponentially attenuated sinusoidal external disturbance" (paper: A = 50 N,
  omega = 2 rad/s, t_f = 5 s, sigma = 1 s).
- :func:`trapezoid`: piecewise-linear profile through (time, value) corners. The paper's
  force reference "starting from zero and reaching 10 N after 1 second, and maintaining this
  value for 3 seconds. Negative force reference is also taken into account" is
  :data:`PAPER_FORCE_TRAPEZOID`; the paper does not give the negative part, seasim's choice is
  the mirror image: down to -10 N at the same 10 N/s, held 3 s, back to 0 at 10 N/s.
- :func:`multisine`: Schroeder-phased sum of sines for frequency-response measurements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import check

__all__ = [
    "GaussianSine",
    "PAPER_DISTURBANCE",
    "gaussian_sine",
    "trapezoid",
    "PAPER_FORCE_TRAPEZOID",
    "multisine",
    "harmonic_grid",
]


@dataclass(frozen=True)
class GaussianSine:
    """The paper's disturbance w(t) = A exp(-(t - t_f)^2 / (2 sigma^2)) sin(omega t)."""

    amplitude: float = 50.0
    """A, N. Paper section 5: 50 N."""

    omega: float = 2.0
    """omega, rad/s. Paper: 2 rad/s."""

    t_f: float = 5.0
    """Centre of the Gaussian window, s. Paper: 5 s."""

    sigma: float = 1.0
    """Width of the window, s. Paper: 1 s."""

    def validate(self) -> "GaussianSine":
        check(np.isfinite(self.amplitude), "disturbance.amplitude", self.amplitude, "a finite force in N")
        check(self.omega >= 0, "disturbance.omega", self.omega, "a frequency >= 0 rad/s")
        check(self.sigma > 0, "disturbance.sigma", self.sigma, "a width > 0 s")
        check(np.isfinite(self.t_f), "disturbance.t_f", self.t_f, "a finite time in s")
        return self

    def __call__(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, float)
        return self.amplitude * np.exp(-((t - self.t_f) ** 2) / (2 * self.sigma**2)) * np.sin(self.omega * t)

    @property
    def window(self) -> tuple[float, float]:
        """t_f +- 3 sigma, where the metrics of disturbance rejection are taken."""
        return self.t_f - 3 * self.sigma, self.t_f + 3 * self.sigma


PAPER_DISTURBANCE = GaussianSine().validate()


def gaussian_sine(t, amplitude=50.0, omega=2.0, t_f=5.0, sigma=1.0) -> np.ndarray:
    """w(t) of the paper, see :class:`GaussianSine`."""
    return GaussianSine(amplitude, omega, t_f, sigma).validate()(t)


def trapezoid(t: np.ndarray, corners) -> np.ndarray:
    """Piecewise-linear profile through ``corners`` = [(t0, v0), (t1, v1), ...]; held outside."""
    ct, cv = np.asarray(corners, float).T
    check(np.all(np.diff(ct) >= 0), "trapezoid corners", corners, "times in increasing order")
    return np.interp(np.asarray(t, float), ct, cv)


PAPER_FORCE_TRAPEZOID = ((0.0, 0.0), (1.0, 10.0), (4.0, 10.0), (6.0, -10.0), (9.0, -10.0), (10.0, 0.0), (12.0, 0.0))
"""Force reference, (s, N): 0 -> 10 N in 1 s, 3 s at 10 N, -> -10 N in 2 s, 3 s at -10 N, -> 0 in 1 s."""


def harmonic_grid(n: int, w0: float, w_min: float, w_max: float) -> np.ndarray:
    """``n`` distinct, roughly log-spaced integer multiples of ``w0`` in [w_min, w_max], rad/s."""
    check(
        n >= 2 and 0 < w_min < w_max and w0 > 0, "frequency grid", (n, w0, w_min, w_max), "n >= 2 and 0 < w_min < w_max"
    )
    extra = 0
    while True:
        k = np.unique(np.round(np.geomspace(w_min, w_max, n + extra) / w0).astype(int))
        k = k[k > 0]
        if len(k) >= n or extra > 10 * n:
            return k * w0
        extra += 1


def multisine(t: np.ndarray, w: np.ndarray, amplitude: float) -> np.ndarray:
    """Schroeder-phased sum of ``amplitude * sin(w_i t + phi_i)`` (low crest factor)."""
    w = np.asarray(w, float)
    i = np.arange(len(w))
    phases = -np.pi * i * (i + 1) / len(w)
    return amplitude * np.sin(np.outer(np.asarray(t, float), w) + phases).sum(axis=1)
