"""The random force-reference family of ``seasim/SEAForce-v0``: steps, ramps and sines, from the seeded RNG.

An episode's target is a chain of segments, each 0.2 to 0.8 s long (uniform), of one of three
kinds drawn with equal probability:

- ``step``: a constant level, uniform in [-A, A];
- ``ramp``: linear from the previous segment's last value to a new level, uniform in [-A, A];
- ``sine``: ``c + a sin(2 pi f t)`` with the centre c uniform in [-A/2, A/2], the amplitude a in
  [0, A/2] and the frequency f in [0.5, 4] Hz.

The target is sampled at the policy instants (the value held over each policy period) and stays
within [-A, A]. The same generator state gives the same reference, bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["random_reference", "SEGMENT_S", "SINE_HZ"]

SEGMENT_S = (0.2, 0.8)
"""Shortest and longest segment, s."""

SINE_HZ = (0.5, 4.0)
"""Lowest and highest sine frequency, Hz."""


def random_reference(rng: np.random.Generator, n_steps: int, dt: float, amplitude: float) -> np.ndarray:
    """``n_steps`` targets, N, one per policy period ``dt`` s, of amplitude at most ``amplitude`` N."""
    out = np.zeros(n_steps)
    k, last = 0, 0.0
    while k < n_steps:
        m = max(1, int(round(rng.uniform(*SEGMENT_S) / dt)))
        t = np.arange(m) * dt
        kind = int(rng.integers(3))
        if kind == 0:
            seg = np.full(m, rng.uniform(-amplitude, amplitude))
        elif kind == 1:
            seg = np.linspace(last, rng.uniform(-amplitude, amplitude), m)
        else:
            c = rng.uniform(-amplitude / 2, amplitude / 2)
            a = rng.uniform(0.0, amplitude / 2)
            seg = c + a * np.sin(2 * np.pi * rng.uniform(*SINE_HZ) * t)
        seg = seg[: n_steps - k]
        out[k : k + len(seg)] = seg
        k += len(seg)
        last = float(seg[-1])
    return np.clip(out, -amplitude, amplitude)
