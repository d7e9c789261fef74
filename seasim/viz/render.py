"""Headless video of any scenario, and the options that ask for video and rerun recordings.

Frames are taken at a fixed rate of *simulated* time by a :class:`FrameClock`, an observer of
:func:`seasim.runtime.simulate`. The clock polls 32 times per frame period (a simulate observer
runs every whole number of physics steps, and 1/fps is rarely one), so a frame is rendered at
the first physics step at or after its nominal time: late by less than 1/(32 fps) (about 1 ms at
30 fps). Before a frame it calls ``mj_forward``, which never advances the controllers (see
:class:`seasim.runtime.ControlLoop`) and leaves the state as it was: traces with and without video
are bit-identical. The clock hands each frame to its sinks: :class:`VideoSink` (off-screen
OpenGL, H.264 through imageio-ffmpeg) and :class:`seasim.viz.rerun_log.RerunSink`.

A video of a run of duration T holds ceil(T * fps) frames, frame k showing time k / fps.

Scenarios need nothing special: they pass the ``observers`` they are given to ``simulate``;
only the first simulation the observers see is filmed and recorded in 3D (the traces of all
runs go to rerun). :func:`seasim.scenarios.run_scenario` builds them from the scenario's :class:`VideoOptions`
(every scenario's options include them) with :class:`Visualisation`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from ..atomic import check_target
from ..errors import SeasimError, check
from .annotate import FrameAnnotations
from .clock import FrameClock
from .offscreen import GL_HINT, OffscreenRenderer, camera_names, gl_context, overlay_text
from .options import DEFAULT_FPS, DEFAULT_SIZE, VideoOptions, parse_size
from .video import VideoSink

__all__ = [
    "DEFAULT_FPS",
    "DEFAULT_SIZE",
    "GL_HINT",
    "VideoOptions",
    "parse_size",
    "gl_context",
    "camera_names",
    "OffscreenRenderer",
    "overlay_text",
    "FrameClock",
    "VideoSink",
    "Visualisation",
    "check_output_path",
]


def check_output_path(option: str, path: os.PathLike, suffix: str) -> Path:
    """``path`` if it ends in ``suffix`` and its folder exists or can be made and is writable."""
    path = Path(path)
    allowed = f"a writable file path ending in {suffix}"
    check(path.suffix.lower() == suffix, option, str(path), allowed)
    check_target(path, option)  # no directory, symlink, device, FIFO: never replaced
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SeasimError(option, str(path), f"{allowed} ({exc.strerror})") from None
    check(os.access(path.parent, os.W_OK | os.X_OK), option, str(path), f"{allowed} (folder not writable)")
    return path


class Visualisation:
    """The video and rerun outputs a scenario's options ask for; a context manager.

    Validates the options (one-line :class:`~seasim.errors.SeasimError` for a bad size, fps,
    path or a missing OpenGL platform) before anything runs. :attr:`observers` is empty when
    nothing is asked, so the physics loop is untouched. Call :meth:`finish` with the scenario's
    result to complete the files; leaving the block without it (an error) deletes them.

    Parameters
    ----------
    options : VideoOptions
        What to write (a scenario's options, which include these fields).
    name : str
        Scenario name (rerun application id ``seasim_<name>``).
    duration_s : float, optional
        Simulated time of the filmed run, s: the video must then hold ceil(duration_s * fps) frames.
    """

    def __init__(self, options: VideoOptions, name: str = "seasim", duration_s: float | None = None):
        self.name = name
        self.video = self.rerun = self.clock = None
        self.observers: list = []
        if not options.wants_video_or_rerun:
            return
        options.validate()
        fps = float(options.fps)
        sinks = []
        try:
            if options.video:
                size = parse_size(options.size)
                path = check_output_path("--video", options.video, ".mp4")
                expected = math.ceil(duration_s * fps - 1e-9) if duration_s is not None else None
                self.video = VideoSink(
                    path, fps, size, options.camera, bool(options.overlay), gl_context(*size), expected
                )
                self.video.annotations = FrameAnnotations(options.magnify, options.force_arrows, options.arrow_scale)
                sinks.append(self.video)
            if options.rerun or options.rerun_save:
                from .rerun_log import RerunSink

                save = options.rerun_save
                path = check_output_path("--rerun-save", save, ".rrd") if save else None
                self.rerun = RerunSink(
                    f"seasim_{name}", save_path=path, live=bool(options.rerun), rate_hz=float(options.rerun_rate)
                )
                sinks.append(self.rerun)
        except BaseException:
            for sink in sinks:
                sink.abort()
            raise
        self.clock = FrameClock(fps, sinks)
        self.observers = [self.clock]

    def __enter__(self) -> "Visualisation":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.abort()

    def abort(self) -> None:
        """Delete the unfinished outputs."""
        for sink in (self.video, self.rerun):
            if sink is not None:
                sink.abort()
        self.video = self.rerun = None

    def finish(self, result=None) -> list[Path]:
        """Complete the outputs; ``result`` (a ScenarioResult) gives the traces for rerun.

        Returns the paths written. A video of a scenario that never called its observers is an
        error (nothing to show); a rerun recording then still holds the traces.
        """
        written = []
        clock = self.clock
        try:
            if self.video is not None:
                if clock.frames == 0:
                    raise SeasimError(
                        "--video",
                        str(self.video.path),
                        f"a scenario that passes its observers to simulate() ({self.name} shows no run)",
                    )
                t_end = clock.t_end - clock.t0
                written.append(self.video.finish(t_end, clock.loop.h))
                self.video = None
            if self.rerun is not None:
                traces = dict(getattr(result, "traces", None) or {})
                written.extend(self.rerun.finish(traces))
                self.rerun = None
        except BaseException:
            self.abort()
            raise
        return written
