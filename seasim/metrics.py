"""Step-response and tracking metrics of sampled traces."""

from __future__ import annotations

import numpy as np

__all__ = ["step_metrics", "rms", "peak"]


def step_metrics(t: np.ndarray, y: np.ndarray, target: float, settle_band: float = 0.02) -> dict:
    """Rise time (10-90 %), overshoot (%), 2 % settling time and final value of a step response.

    ``t`` starts at the step. Times that are never reached are ``nan`` (the response did not
    rise or settle within the trace); ``stable`` is False if the response grows or is not finite.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float) / target
    finite = bool(np.all(np.isfinite(y)))
    if not finite:
        return {
            "rise_time_s": float("nan"),
            "overshoot_pct": float("nan"),
            "settling_time_s": float("nan"),
            "final_value": float("nan"),
            "stable": False,
        }

    def first(cond):
        idx = np.flatnonzero(cond)
        return float(t[idx[0]] - t[0]) if idx.size else float("nan")

    rise = first(y >= 0.9) - first(y >= 0.1)
    overshoot = max(0.0, float(y.max() - 1.0) * 100)
    outside = np.flatnonzero(np.abs(y - 1.0) > settle_band)
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == len(y) - 1:
        settling = float("nan")
    else:
        settling = float(t[outside[-1] + 1] - t[0])
    tail = y[len(y) * 3 // 4 :]
    stable = bool(np.abs(tail).max() < 10 and np.ptp(tail) < 1.0)
    return {
        "rise_time_s": rise,
        "overshoot_pct": overshoot,
        "settling_time_s": settling,
        "final_value": float(y[-1] * target),
        "stable": stable,
    }


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def peak(x: np.ndarray) -> float:
    return float(np.max(np.abs(x)))
