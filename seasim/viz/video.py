"""The video sink: frames into an H.264 mp4 through imageio-ffmpeg, written atomically and verified.

Every write to ffmpeg is checked (a full disk or a crashed encoder is our one-line error naming
``--video``), and the temporary file is read back with imageio-ffmpeg's bundled ffmpeg before it
gets its final name: it must hold exactly the frames written. Nothing incomplete is ever called
``PATH.mp4``.
"""

from __future__ import annotations

import logging
import sys
import time
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from ..errors import SeasimError
from .offscreen import OffscreenRenderer
from .panel import signal_table

__all__ = ["VideoSink", "count_frames"]


def count_frames(path, name=None) -> int:
    """Frames of the mp4 ``path`` as ffmpeg reads them back; our error naming ``name`` (default ``path``)
    if it cannot be read (a file cut short by a full disk, a failed encoder)."""
    import imageio_ffmpeg

    try:
        frames, _ = imageio_ffmpeg.count_frames_and_secs(str(path))
    except (RuntimeError, OSError, ValueError):
        raise SeasimError(
            "--video",
            str(name or path),
            "a path on a disk with room for the video (the encoded "
            "file cannot be read back: disk full or ffmpeg failed)",
        ) from None
    return int(frames)


class VideoSink:
    """Write frames into an H.264 mp4 through imageio-ffmpeg, atomically.

    Frames are written one behind: at :meth:`finish` the last one is dropped if it shows the
    run's final instant, so that a run of T s gives ceil(T * fps) frames.

    Parameters
    ----------
    path : path
        ``.mp4`` output; written under a temporary name and renamed when complete.
    fps : float
    size : (int, int)
        Width, height.
    camera : str, optional
    overlay : bool
        Print time and the per-SEA signals in a panel below the 3D view (:mod:`seasim.viz.panel`).
    gl : mujoco.GLContext
        From :func:`gl_context`.
    expected_frames : int, optional
        For the progress bar.
    """

    def __init__(
        self,
        path,
        fps: float,
        size: tuple[int, int],
        camera=None,
        overlay: bool = False,
        gl=None,
        expected_frames: int | None = None,
    ):
        self.path, self.fps, self.size, self.camera, self.overlay = Path(path), fps, size, camera, overlay
        self.gl = gl
        self.expected = expected_frames
        self.renderer = None
        self.written = 0
        self.render_s = 0.0
        self._stack = ExitStack()
        self._buf = [np.empty((size[1], size[0], 3), np.uint8) for _ in range(2)]
        self._pending = None  # index of the buffer waiting to be written, its time
        self._writer = self._bar = None
        self.annotations = None  # a seasim.viz.annotate.FrameAnnotations (magnified deflection, arrows)

    def start(self, model, data) -> None:
        import imageio_ffmpeg
        from tqdm import tqdm

        w, h = self.size
        self.renderer = OffscreenRenderer(model, w, h, self.camera, self.gl)
        self.gl = None  # owned by the renderer now
        tmp = self._stack.enter_context(atomic_path(self.path, suffix=".mp4", verify=self._verify, field="--video"))
        # ffmpeg's own messages would add lines to ours: a failure shows up in the checks below
        self._writer = imageio_ffmpeg.write_frames(
            str(tmp),
            (w, h),
            fps=self.fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            quality=7,
            macro_block_size=2,
            ffmpeg_log_level="quiet",
            output_params=["-movflags", "+faststart"],
        )
        self._writer.send(None)
        self._bar = tqdm(
            total=self.expected, unit="frame", desc=f"video {self.path.name}", disable=None, file=sys.stderr
        )

    def frame(self, model, data, loop) -> None:
        t = time.perf_counter()
        i = 0 if self._pending is None else 1 - self._pending[0]
        panel = signal_table(data, loop) if self.overlay else None
        ann = self.annotations
        if ann is not None and ann.active:
            drawn = ann.pose(model, data)
            self.renderer.render(
                drawn,
                out=self._buf[i],
                panel=panel,
                annotate=lambda scene: ann.add_arrows(model, data, drawn, loop, scene),
            )
        else:
            self.renderer.render(data, out=self._buf[i], panel=panel)
        self.render_s += time.perf_counter() - t
        if self._pending is not None:
            self._write(self._pending[0])
        self._pending = (i, float(data.time) - loop.t0)

    def _write(self, i: int) -> None:
        try:
            self._writer.send(self._buf[i])
        except (OSError, StopIteration, ValueError) as exc:  # ffmpeg died: full disk, file too large
            raise SeasimError(
                "--video",
                str(self.path),
                "a path on a disk with room for the video (ffmpeg "
                f"stopped after {self.written} frames: {str(exc).splitlines()[0][:120]})",
            ) from None
        self.written += 1
        self._bar.update(1)

    def finish(self, t_end_rel: float, timestep: float) -> Path:
        """Write the last frame unless it shows time ``t_end_rel`` (from the run's start)."""
        if self._pending is not None and self._pending[1] < t_end_rel - 0.5 * timestep:
            self._write(self._pending[0])
        self._pending = None
        self._writer.close()  # waits for ffmpeg to finish the file
        self._writer = None
        self._close_view()
        self._stack.close()  # rename the finished file into place
        return self.path

    def _verify(self, tmp: Path) -> None:
        """The encoded file must read back with every frame written (else our error, no file)."""
        found = 0 if tmp.stat().st_size == 0 else count_frames(tmp, self.path)
        if found != self.written:
            raise SeasimError(
                "--video",
                str(self.path),
                f"a path on a disk with room for the video ({self.written} frames written, {found} read back)",
            )

    def abort(self) -> None:
        """Stop without a file: close ffmpeg and delete the temporary one."""
        if self._writer is not None:
            log = logging.getLogger("imageio_ffmpeg")
            level = log.level
            log.setLevel(logging.ERROR)  # "no frames written": we delete it anyway
            try:
                self._writer.close()
            except Exception:  # noqa: BLE001 - ffmpeg may already be gone
                pass
            finally:
                log.setLevel(level)
            self._writer = None
        self._close_view()
        self._stack.__exit__(RuntimeError, RuntimeError("aborted"), None)

    def _close_view(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None
        elif self.gl is not None:
            self.gl.free()
            self.gl = None

    @property
    def render_fps(self) -> float:
        """Frames rendered per wall-clock second (rendering and readback only, not encoding)."""
        return (self.written + (self._pending is not None)) / self.render_s if self.render_s else float("nan")
