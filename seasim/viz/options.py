"""The video and rerun options of a run (:class:`VideoOptions`), shared by every scenario.

Plain data: :class:`seasim.viz.render.Visualisation` turns them into observers, and
:mod:`seasim.scenarios.cli_options` into the ``--video``, ``--fps``, ... command-line options
(the field metadata holds their help text).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import SeasimError, check

__all__ = ["DEFAULT_FPS", "DEFAULT_SIZE", "DEFAULT_RERUN_RATE_HZ", "VideoOptions", "parse_size"]

DEFAULT_FPS = 30.0
"""Video frames per second of simulated time."""

DEFAULT_RERUN_RATE_HZ = 250.0
"""Signal samples per second sent to rerun: keeps a default 16 s exo_gait recording far under 50 MB."""

DEFAULT_SIZE = (1280, 720)
"""Video width and height, pixels."""

_GROUP = "video and rerun"


def _field(default, help: str, metavar: str | None = None):
    return field(default=default, metadata={"help": help, "metavar": metavar, "choices": None, "group": _GROUP})


@dataclass(frozen=True, kw_only=True)
class VideoOptions:
    """The video and rerun outputs a run asks for (all off by default); the ``--video`` ... options.

    Attributes
    ----------
    video : Path or None
        H.264 video to render the run into off-screen, a path ending in ``.mp4``.
    fps : float
        Frames per second of simulated time, in (0, 1000].
    size : str
        Video size ``WIDTHxHEIGHT`` in pixels, even integers in [16, 8192].
    camera : str or None
        Camera of the model, or ``"free"``; None: the first camera that follows a body.
    overlay : bool
        A signal panel below the 3D view (:mod:`seasim.viz.panel`).
    rerun : bool
        Stream the run to a live rerun viewer.
    rerun_save : Path or None
        rerun recording of the 3D scene and the signals, a path ending in ``.rrd``.
    rerun_rate : float
        Signal samples per second sent to rerun recordings, Hz.
    viewer : bool
        Show the run live in the passive MuJoCo viewer (:mod:`seasim.viz.viewer`).
    speed : float
        Viewer pacing, simulated seconds per wall-clock second, in (0, 100].
    """

    video: Path | None = _field(None, "render the run off-screen into an H.264 video", "PATH.mp4")
    fps: float = _field(DEFAULT_FPS, "frames per second of simulated time, in (0, 1000]")
    size: str = _field(
        f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}", "video size in pixels, even integers in [16, 8192]", "WxH"
    )
    camera: str | None = _field(
        None,
        "camera of the model to film from, or 'free' (default: the first camera "
        "that follows a body, else the model's first camera); the video keeps its "
        "direction and frames the whole subject",
    )
    overlay: bool = _field(False, "a panel below the 3D view: time and per SEA q vs q_ref (exo), F_l vs F_ref, F_m")
    magnify: float = _field(
        1.0,
        "video: draw every hinge and slide displacement this many times larger (the "
        "bench's 0.13 mm spring deflection under 10 N becomes visible at 200), >= 1",
    )
    force_arrows: bool = _field(False, "video: an arrow of the spring force F_l at each SEA")
    arrow_scale: float = _field(5e-3, "video: force arrow length per newton, m/N, > 0")
    rerun: bool = _field(False, "stream the run to a live rerun viewer")
    rerun_save: Path | None = _field(None, "record the 3D scene and the signals into a rerun file", "PATH.rrd")
    rerun_rate: float = _field(
        DEFAULT_RERUN_RATE_HZ,
        "signal samples per second in rerun recordings, Hz, in (0, 100000] (the trace keeps every sample)",
    )
    viewer: bool = _field(
        False,
        "show the run live in the MuJoCo viewer with the controllers in the loop "
        "(space: pause, right arrow: step; needs a display, e.g. xvfb-run -a)",
    )
    speed: float = _field(1.0, "viewer pacing: simulated seconds per wall-clock second, in (0, 100]")

    @property
    def wants_video_or_rerun(self) -> bool:
        """Whether any video or rerun output is asked."""
        return bool(self.video or self.rerun or self.rerun_save)

    def validate(self) -> "VideoOptions":
        """Check fps and size (paths and the OpenGL platform are checked by :class:`Visualisation`)."""
        fps = self.fps
        check(
            isinstance(fps, (int, float)) and not isinstance(fps, bool) and math.isfinite(fps) and 0 < fps <= 1000,
            "--fps",
            fps,
            "frames per second in (0, 1000]",
        )
        parse_size(self.size)
        rate = self.rerun_rate
        check(
            isinstance(rate, (int, float)) and not isinstance(rate, bool) and math.isfinite(rate) and 0 < rate <= 1e5,
            "--rerun-rate",
            rate,
            "samples per second in (0, 100000]",
        )
        check(
            isinstance(self.magnify, (int, float))
            and not isinstance(self.magnify, bool)
            and math.isfinite(self.magnify)
            and 1 <= self.magnify <= 1e5,
            "--magnify",
            self.magnify,
            "a factor in [1, 100000]",
        )
        check(
            isinstance(self.arrow_scale, (int, float)) and math.isfinite(self.arrow_scale) and self.arrow_scale > 0,
            "--arrow-scale",
            self.arrow_scale,
            "metres per newton > 0",
        )
        check(isinstance(self.viewer, bool), "--viewer", self.viewer, "True or False")
        speed = self.speed
        check(
            isinstance(speed, (int, float))
            and not isinstance(speed, bool)
            and math.isfinite(speed)
            and 0 < speed <= 100,
            "--speed",
            speed,
            "simulated seconds per wall second in (0, 100]",
        )
        check(
            self.camera is None or isinstance(self.camera, str),
            "--camera",
            self.camera,
            "a camera name of the model or 'free'",
        )
        for flag, value, suffix in (("--video", self.video, ".mp4"), ("--rerun-save", self.rerun_save, ".rrd")):
            check(
                value is None or (isinstance(value, (str, os.PathLike)) and Path(value).suffix.lower() == suffix),
                flag,
                value,
                f"a file path ending in {suffix}",
            )
        return self


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> ``(1280, 720)``; even sizes in [16, 8192] (H.264 needs even sizes)."""
    allowed = "WIDTHxHEIGHT in pixels, even integers in [16, 8192], e.g. 1280x720 or 640x480"
    try:
        w, h = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise SeasimError("--size", text, allowed) from None
    check(all(16 <= v <= 8192 and v % 2 == 0 for v in (w, h)), "--size", text, allowed)
    return w, h
