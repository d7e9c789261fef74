"""What an environment does with a bad action (the Gymnasium contract, one rule for both environments).

- an action of the wrong shape, or one with a NaN or an infinity: :class:`~seasim.errors.SeasimError`
  (a ``ValueError``), one line naming the action; the simulation is not stepped;
- a finite action outside the :class:`gymnasium.spaces.Box`: clipped to the box (as Gymnasium's
  ``ClipAction`` wrapper does), ``info["action_clipped"]`` says so.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from ..errors import SeasimError

__all__ = ["checked_action"]


def checked_action(action: object, space: spaces.Space) -> tuple[np.ndarray, bool]:
    """``(action as float64 within the box, whether it was clipped)``; raises :class:`SeasimError` on a bad one."""
    assert isinstance(space, spaces.Box)
    try:
        a = np.asarray(action, dtype=float).reshape(space.shape)
    except (TypeError, ValueError):
        raise SeasimError("action", action, f"an array of shape {space.shape} of finite numbers") from None
    if not np.all(np.isfinite(a)):
        raise SeasimError("action", action, f"finite numbers (no NaN or inf), shape {space.shape}")
    lo, hi = space.low.astype(float), space.high.astype(float)
    clipped = bool(np.any(a < lo) or np.any(a > hi))
    return (np.clip(a, lo, hi) if clipped else a), clipped
