"""Off-screen OpenGL frames of a MuJoCo model: the GL context, the camera, the renderer, the overlay text.

:func:`gl_context` makes a context for the platform in ``MUJOCO_GL`` (a one-line error with
:data:`GL_HINT` when none works); :class:`OffscreenRenderer` renders RGB frames into numpy
arrays: the named camera's view refitted so the whole subject is in the picture
(:func:`seasim.viz.framing.fit_camera`), a sky where nothing was drawn, and optionally the signal
panel below the 3D view (:mod:`seasim.viz.panel`) or MuJoCo's text overlay (:func:`overlay_text`).
"""

from __future__ import annotations

import os
import sys
import warnings

import mujoco
import numpy as np

from ..errors import SeasimError
from .framing import fit_camera, subject_geoms
from .panel import draw_panel, paint_sky, panel_height, signal_table

__all__ = ["GL_HINT", "gl_context", "camera_names", "OffscreenRenderer", "overlay_text"]

GL_HINT = (
    "MUJOCO_GL=egl (Debian/Ubuntu: apt install libegl1 libgl1-mesa-dri) or MUJOCO_GL=osmesa (apt install libosmesa6)"
)
"""What to install when no OpenGL platform works."""


def _glfw_by_import_order() -> bool:
    """MuJoCo renders with GLFW because mujoco was imported before seasim (not because MUJOCO_GL=glfw)."""
    from .. import _MUJOCO_FIRST

    used = getattr(getattr(mujoco, "GLContext", None), "__module__", "").rsplit(".", 1)[-1]
    return _MUJOCO_FIRST is not None and used == "glfw" and os.environ.get("MUJOCO_GL", "").lower() != "glfw"


def _gl_failure(reason: str) -> SeasimError:
    from .. import _MUJOCO_FIRST

    reason = " ".join(str(reason).split())
    platform = os.environ.get("MUJOCO_GL", "")
    if _glfw_by_import_order():
        was = f"MUJOCO_GL={_MUJOCO_FIRST[0]}" if _MUJOCO_FIRST[0] else "MUJOCO_GL unset"
        return SeasimError(
            "import order",
            "mujoco before seasim",
            f"seasim first, or MUJOCO_GL=egl set before mujoco is imported (mujoco was imported with {was}, "
            f"so MuJoCo renders with GLFW, which needs a display: {reason})",
        )
    unset = "" if platform else " (set MUJOCO_GL, or import seasim before mujoco: it picks one)"
    return SeasimError("MUJOCO_GL", platform, f"{GL_HINT}{unset}; MuJoCo could not render with it: {reason}")


def gl_context(width: int, height: int):
    """A current off-screen OpenGL context (``mujoco.GLContext``) for the platform in MUJOCO_GL.

    Raises
    ------
    SeasimError
        One line naming MUJOCO_GL, the failure and :data:`GL_HINT`.
    """
    from .. import _GL_ERROR

    fail = _gl_failure
    if _GL_ERROR is not None:
        raise fail(_GL_ERROR)
    no_display = sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    )
    if no_display and _glfw_by_import_order():  # before GLFW is tried: it fails with warnings, not a reason
        raise fail("no display")
    if getattr(mujoco, "GLContext", None) is None:
        raise fail("OpenGL is disabled in this process")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # GLFW reports a missing display as warnings
            ctx = mujoco.GLContext(width, height)
            ctx.make_current()
    except Exception as exc:  # EGL without a device, GLFW without a display, ...
        raise fail(f"{type(exc).__name__}: {exc}") from None
    return ctx


def camera_names(model: mujoco.MjModel) -> list[str]:
    """Names of the model's cameras, in id order (unnamed ones as ``camera<id>``)."""
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or f"camera{i}" for i in range(model.ncam)]


def _camera(model: mujoco.MjModel, name: str | None) -> mujoco.MjvCamera:
    names = camera_names(model)
    cam = mujoco.MjvCamera()
    if name is None:  # a camera that follows the robot, else the first one
        moving = [i for i in range(model.ncam) if model.cam_mode[i] != mujoco.mjtCamLight.mjCAMLIGHT_FIXED]
        name = names[moving[0]] if moving else (names[0] if names else "free")
    if name == "free":
        mujoco.mjv_defaultFreeCamera(model, cam)
    elif name in names:
        cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        cam.fixedcamid = names.index(name)
    else:
        raise SeasimError("--camera", name, "one of this model's cameras: " + ", ".join(names + ["free"]))
    return cam


class OffscreenRenderer:
    """Render RGB frames of a model into numpy arrays, optionally with a text overlay.

    Like :class:`mujoco.Renderer`, but it can draw MuJoCo's text overlay and it sizes the
    model's off-screen buffer itself (``model.vis.global_.offwidth/offheight`` is raised to the
    frame size while the render context is made, then restored).

    Parameters
    ----------
    model : mujoco.MjModel
    width, height : int
        Frame size, pixels.
    camera : str, optional
        Camera name or ``"free"``; default the first camera that tracks a body, else the
        model's first camera.
    gl : mujoco.GLContext, optional
        A context from :func:`gl_context` (made here if not given); freed by :meth:`close`.
    fit : bool
        Keep the camera's direction but aim and distance it so every body but the world is in the
        picture (:func:`seasim.viz.framing.fit_camera`; off: the camera exactly as the scene has it).
        Over a video the aim follows the subject and the distance is the largest fitted so far.
    sky : bool
        Paint a sky gradient where nothing was drawn (off: MuJoCo's black background).
    """

    def __init__(
        self, model, width: int, height: int, camera: str | None = None, gl=None, fit: bool = True, sky: bool = True
    ):
        self.model, self.width, self.height = model, width, height
        self.cam = _camera(model, camera)
        self.geoms = subject_geoms(model) if fit else np.zeros(0, int)
        self.sky = bool(sky)
        self._fitted = mujoco.MjvCamera()
        self._distance = 0.0
        self.gl = gl if gl is not None else gl_context(width, height)
        self.gl.make_current()
        vis = model.vis.global_
        saved = vis.offwidth, vis.offheight
        vis.offwidth, vis.offheight = max(saved[0], width), max(saved[1], height)
        scale = (
            mujoco.mjtFontScale.mjFONTSCALE_100
            if height <= 480
            else (mujoco.mjtFontScale.mjFONTSCALE_150 if height <= 900 else mujoco.mjtFontScale.mjFONTSCALE_200)
        )
        try:
            self.con = mujoco.MjrContext(model, scale.value)
        except Exception as exc:  # e.g. GLFW without a display: the context is not usable
            self.con = None
            self.gl.free()
            raise _gl_failure(f"{type(exc).__name__}: {exc}") from None
        finally:
            vis.offwidth, vis.offheight = saved
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.con)
        self.scene = mujoco.MjvScene(model, maxgeom=10_000)
        self.option = mujoco.MjvOption()
        self.rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), np.uint8)
        self._depth = np.empty((height, width), np.float32)

    def render(
        self,
        data,
        out: np.ndarray | None = None,
        overlay: tuple[str, str] | None = None,
        annotate=None,
        panel: tuple[str, list] | None = None,
    ) -> np.ndarray:
        """The frame of ``data`` as it is (call ``mj_forward`` first), top row first; ``annotate(scene)``
        may add geoms (force arrows) to the scene before it is drawn. ``panel`` (``(title, rows)`` of
        :func:`seasim.viz.panel.signal_table`) is printed in a strip below the 3D view; ``overlay``
        (two text columns) over the view's top-left corner."""
        self.gl.make_current()
        w, h = self.width, self.height
        ph = min(panel_height(self.con, panel[1], w), h // 2) if panel is not None else 0
        view = mujoco.MjrRect(0, ph, w, h - ph)
        cam = fit_camera(self.model, data, self.cam, w / max(h - ph, 1), self.geoms, self._fitted)
        if cam is self._fitted:  # the aim follows the subject; the distance only grows (no zoom jitter)
            cam.distance = self._distance = max(self._distance, cam.distance)
        mujoco.mjv_updateScene(self.model, data, self.option, None, cam, mujoco.mjtCatBit.mjCAT_ALL, self.scene)
        if annotate is not None:
            annotate(self.scene)
        mujoco.mjr_render(view, self.scene, self.con)
        if panel is not None:
            draw_panel(self.con, mujoco.MjrRect(0, 0, w, ph), panel[0], panel[1])
        if overlay is not None:
            mujoco.mjr_overlay(
                mujoco.mjtFont.mjFONT_NORMAL, mujoco.mjtGridPos.mjGRID_TOPLEFT, view, overlay[0], overlay[1], self.con
            )
        mujoco.mjr_readPixels(self._rgb, self._depth if self.sky else None, self.rect, self.con)
        out = out if out is not None else np.empty_like(self._rgb)
        np.copyto(out, self._rgb[::-1])  # OpenGL's first row is the bottom one
        if self.sky:
            paint_sky(out, self._depth[::-1], slice(0, h - ph))
        return out

    def close(self) -> None:
        if self.con is not None:
            self.gl.make_current()
            self.con.free()
            self.con = None
            self.gl.free()


def overlay_text(data, loop) -> tuple[str, str]:
    """Time, then per SEA the signals of :func:`seasim.viz.panel.signal_table` (joint angle and its
    reference on the exo, F_l and F_ref, F_m, w) as two MuJoCo overlay columns (the live viewer's)."""
    title, rows = signal_table(data, loop)
    header = rows[0]
    labels, values = ["t"], [title.removeprefix("t = ")]
    for row in rows[1:]:
        labels.append(row[0])
        values.append(
            "   ".join(
                f"{name.split(' [')[0]} {v} {name.split('[')[-1].rstrip(']')}" for name, v in zip(header[1:], row[1:])
            )
        )
    return "\n".join(labels), "\n".join(values)
