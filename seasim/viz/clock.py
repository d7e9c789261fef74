"""The frame clock: an observer of :func:`seasim.runtime.simulate` taking frames at a fixed rate of simulated time.

It polls :data:`POLLS_PER_FRAME` times per frame period (a simulate observer runs every whole
number of physics steps, and 1/fps is rarely one), so a frame is rendered at the first physics
step at or after its nominal time: late by less than 1/(32 fps) (about 1 ms at 30 fps). Before a
frame it calls ``mj_forward``, which never advances the controllers and leaves the state as it
was: traces with and without video are bit-identical.
"""

from __future__ import annotations

import math

import mujoco

from ..errors import check

__all__ = ["FrameClock", "POLLS_PER_FRAME"]

POLLS_PER_FRAME = 32
"""How often per frame period the clock looks at the simulation time."""


class FrameClock:
    """Observer of :func:`~seasim.runtime.simulate` that takes frames at ``fps`` of simulated time.

    Frame k (k = 0, 1, ...) is taken at the first observer call whose time is at least
    t0 + k / fps - timestep / 2; before it the clock calls ``mj_forward`` so that the derived
    quantities (body poses, sensors) describe the current state. Sinks get
    ``start(model, data)`` before their first frame and ``frame(model, data, loop)`` per frame.
    Only the first simulation the clock sees is filmed: a scenario that runs several (one per
    controller, say) shows the first; later calls return at once.
    """

    def __init__(self, fps: float, sinks):
        check(math.isfinite(fps) and 0 < fps <= 1000, "--fps", fps, "frames per second in (0, 1000]")
        self.fps = float(fps)
        self.period_s = 1.0 / (self.fps * POLLS_PER_FRAME)
        self.sinks = list(sinks)
        self.frames = 0
        self.loop = self.data = None
        self.t0 = 0.0
        self._k = 0

    def __call__(self, model, data, loop) -> None:
        h = model.opt.timestep
        if loop is not self.loop:
            if self.loop is not None:
                return  # a later simulation: only the first is shown
            check(
                self.fps * h <= 1.0 + 1e-9, "--fps", self.fps, f"at most one frame per physics step: fps <= {1 / h:g}"
            )
            for sink in self.sinks:
                sink.start(model, data)
            self.loop, self.data, self.t0, self._k = loop, data, data.time, 0
        if data.time - self.t0 < self._k / self.fps - 0.5 * h:
            return
        mujoco.mj_forward(model, data)
        for sink in self.sinks:
            sink.frame(model, data, loop)
        self._k += 1
        self.frames += 1

    @property
    def t_end(self) -> float | None:
        """Simulated time the observed run ended at (the data's time now)."""
        return None if self.data is None else float(self.data.time)
