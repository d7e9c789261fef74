"""The live MuJoCo viewer with the controllers in the loop (``seasim run NAME --viewer``).

:class:`LiveViewer` is an observer of :func:`seasim.runtime.simulate`: at the first call it opens
``mujoco.viewer.launch_passive`` on the simulation's own model and data, then every
``period_s`` of simulated time it shows the state (``viewer.sync``) with the overlay text of the
videos (:func:`seasim.viz.render.overlay_text`) and sleeps so that simulated time runs at
``speed`` times the wall clock (a run slower than that is shown as fast as it goes). The
control callback stays the one :func:`~seasim.runtime.simulate` installed, so what is shown is
exactly the run whose trace is saved.

Keys (besides the viewer's own): ``space`` pauses and resumes, ``right arrow`` or ``N`` advances
one display period while paused. Closing the window lets the run finish at full speed. Only the
first simulation of a scenario is shown (a scenario that runs several controllers shows the
first); the window closes when the run ends.

A perturbation made with the mouse (double-click, ctrl + drag) is applied to the simulation
through ``xfrc_applied``: it then changes the run, as a push on the hardware would.
"""

from __future__ import annotations

import os
import sys
import time

import mujoco

from ..errors import SeasimError, check

__all__ = ["LiveViewer", "DISPLAY_HINT", "KEY_PAUSE", "KEY_STEP"]

DISPLAY_HINT = "a display (DISPLAY set); without one: xvfb-run -a seasim run NAME --viewer"
"""What the viewer needs."""

KEY_PAUSE = (32,)
"""GLFW key codes that pause and resume (space)."""

KEY_STEP = (262, 78)
"""GLFW key codes that advance one display period while paused (right arrow, N)."""

DISPLAY_HZ = 60.0
"""Viewer updates per wall-clock second at most (fewer when drawing a frame takes longer)."""

MAX_GAP_S = 0.5
"""Longest wall-clock gap between two updates: a run slower than ``speed`` is still shown this often."""

CLOSE_WAIT_S = 5.0
"""How long :meth:`LiveViewer.close` waits for the viewer's thread to let its window go."""


def _has_display() -> bool:
    return not sys.platform.startswith("linux") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _probe_display() -> None:
    """Open and close GLFW once; a display that cannot be reached is our one-line error naming ``--viewer``.

    ``mujoco.viewer.launch_passive`` prints ``ERROR: could not initialize GLFW`` and ends the whole
    process with exit code 1 when GLFW cannot start (``DISPLAY`` names a display that is not there);
    asking GLFW first turns that into exit 2 before anything runs.
    """
    try:
        import glfw
    except Exception:  # noqa: BLE001 - no GLFW binding: the viewer reports it itself
        return
    previous = getattr(glfw, "ERROR_REPORTING", None)
    try:
        glfw.ERROR_REPORTING = "ignore"  # its own warnings would be extra lines
        ok = bool(glfw.init())
        if ok:
            glfw.terminate()
    except Exception:  # noqa: BLE001 - a broken binding counts as no display
        ok = False
    finally:
        if previous is not None:
            glfw.ERROR_REPORTING = previous
    where = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or "no display"
    check(ok, "--viewer", f"display {where} cannot be opened", DISPLAY_HINT)


class LiveViewer:
    """Observer that shows a run in the passive MuJoCo viewer, paced to ``speed`` x real time.

    Parameters
    ----------
    speed : float
        Simulated seconds per wall-clock second, in (0, 100]; 1 is real time.
    overlay : bool
        Show time, references, F_l and F_m per SEA (the video overlay) in the top-left corner.
    launch : callable, optional
        ``launch(model, data, key_callback=...)`` returning a viewer handle (default
        ``mujoco.viewer.launch_passive`` without its side panels); for embedding.

    Raises
    ------
    SeasimError
        ``--viewer`` without a display, ``--speed`` out of range (one line).
    """

    def __init__(self, speed: float = 1.0, overlay: bool = True, launch=None):
        check(
            isinstance(speed, (int, float)) and not isinstance(speed, bool) and 0 < speed <= 100,
            "--speed",
            speed,
            "simulated seconds per wall second in (0, 100]",
        )
        check(launch is not None or _has_display(), "--viewer", "no display", DISPLAY_HINT)
        if launch is None:
            _probe_display()  # before any work: MuJoCo's viewer exits the process (code 1) on a bad one
        self.speed = float(speed)
        self.overlay = overlay
        self.period_s = self.speed / DISPLAY_HZ
        self._launch = launch
        self.handle = self.loop = None
        self.paused = False
        self._steps = 0
        self.updates = 0
        self.closed_by_user = False
        self._wall0 = self._t0 = self._last_show = 0.0

    def _keys(self, key: int) -> None:
        if key in KEY_PAUSE:
            self.paused = not self.paused
        elif key in KEY_STEP and self.paused:
            self._steps += 1

    def _open(self, model, data):
        if self._launch is not None:
            return self._launch(model, data, key_callback=self._keys)
        import mujoco.viewer

        try:
            return mujoco.viewer.launch_passive(
                model, data, key_callback=self._keys, show_left_ui=False, show_right_ui=False
            )
        except Exception as exc:  # GLFW without a usable display
            raise SeasimError("--viewer", f"{type(exc).__name__}: {exc}", DISPLAY_HINT) from None

    def __call__(self, model, data, loop) -> None:
        if loop is not self.loop:
            if self.loop is not None:
                return  # a later simulation: only the first is shown
            self.loop = loop
            self.handle = self._open(model, data)
            self._wall0, self._t0 = time.perf_counter(), float(data.time)
        if self.handle is None:
            return
        if not self.handle.is_running():
            self.closed_by_user = True
            self.close()
            return
        now = time.perf_counter()
        ahead = self._t0 + (now - self._wall0) * self.speed  # where real-time pacing wants the run
        if data.time < ahead and now - self._last_show < MAX_GAP_S and not self.paused:
            return  # behind (the display is slower than the run): catch up first
        self._show(model, data, loop)
        self._last_show = time.perf_counter()
        while self.paused and self._steps == 0 and self.handle.is_running():
            time.sleep(1.0 / DISPLAY_HZ)
            self.handle.sync()
            self._wall0, self._t0 = time.perf_counter(), float(data.time)  # resume from here
        if self._steps:
            self._steps -= 1
            self._wall0, self._t0 = time.perf_counter(), float(data.time)
            return
        ahead = self._t0 + (time.perf_counter() - self._wall0) * self.speed
        if data.time > ahead:
            time.sleep((data.time - ahead) / self.speed)

    def _show(self, model, data, loop) -> None:
        if self.overlay:
            from .render import overlay_text

            mujoco.mj_forward(model, data)  # sensors of the current state (never advances the controller)
            left, right = overlay_text(data, loop)
            self.handle.set_texts(
                (
                    mujoco.mjtFontScale.mjFONTSCALE_150,
                    mujoco.mjtGridPos.mjGRID_TOPLEFT,
                    left + "\nspeed" + ("\n" if self.paused else ""),
                    right + f"\n{self.speed:g} x real time" + ("\npaused" if self.paused else ""),
                )
            )
        self.handle.sync()
        self.updates += 1

    def close(self) -> None:
        """Close the window (idempotent)."""
        if self.handle is not None:
            handle, self.handle = self.handle, None
            handle.close()
            deadline = time.perf_counter() + CLOSE_WAIT_S
            # the window belongs to the viewer's thread: wait until it has let it go (the Simulate
            # object is gone), else an interpreter exit can meet a half-closed X drawable
            while getattr(handle, "_sim", lambda: None)() is not None and time.perf_counter() < deadline:
                time.sleep(0.02)

    def __enter__(self) -> "LiveViewer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
