"""The MuJoCo warnings a run raised."""

from __future__ import annotations

import mujoco

__all__ = ["mujoco_warnings"]


def mujoco_warnings(data: mujoco.MjData) -> list[str]:
    """Names of the MuJoCo warnings raised in ``data`` so far."""
    return [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
