"""``render_mode="rgb_array"``: frames of an environment's model through seasim's off-screen renderer.

:class:`FrameRenderer` draws a copy of the simulation state (its own :class:`mujoco.MjData`, brought
up to date with ``mj_forward``), so rendering never changes the state the environment steps: an
episode is the same, bit for bit, with or without frames. The GL context (EGL headless, see
:mod:`seasim.viz.offscreen`) is made at the first frame.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..viz.offscreen import OffscreenRenderer

__all__ = ["FrameRenderer", "RenderedEnv"]


class FrameRenderer:
    """RGB frames ``(height, width, 3)`` uint8 of ``model``'s state.

    Parameters
    ----------
    model : mujoco.MjModel
    width, height : int
        Frame size, pixels.
    camera : str, optional
        Camera name (default: the scene's tracking camera, see :class:`~seasim.viz.offscreen.OffscreenRenderer`).
    """

    def __init__(self, model: mujoco.MjModel, width: int = 480, height: int = 360, camera: str | None = None) -> None:
        self.model, self.width, self.height, self.camera = model, int(width), int(height), camera
        self._data = mujoco.MjData(model)
        self._renderer: OffscreenRenderer | None = None

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """The frame of ``data``'s state."""
        if self._renderer is None:
            self._renderer = OffscreenRenderer(self.model, self.width, self.height, self.camera)
        d = self._data
        d.time = data.time
        d.qpos[:], d.qvel[:] = data.qpos, data.qvel
        if self.model.na:
            d.act[:] = data.act
        d.ctrl[:] = data.ctrl
        mujoco.mj_forward(self.model, d)
        return self._renderer.render(d)

    def close(self) -> None:
        """Free the GL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class RenderedEnv:
    """``render()`` and ``close()`` of an environment that has ``model``, ``stepper.data``, ``render_mode``
    and ``_size`` (width, height): its frames through a :class:`FrameRenderer` made at the first one."""

    model: mujoco.MjModel
    render_mode: str | None
    _size: tuple[int, int]
    _frames: FrameRenderer | None = None

    def render(self) -> np.ndarray | None:
        """The frame of the current state (``render_mode="rgb_array"``), else None."""
        if self.render_mode != "rgb_array":
            return None
        if self._frames is None:
            self._frames = FrameRenderer(self.model, *self._size)
        return self._frames.render(self.stepper.data)  # type: ignore[attr-defined]

    def close(self) -> None:
        """Free the renderer."""
        if self._frames is not None:
            self._frames.close()
            self._frames = None
