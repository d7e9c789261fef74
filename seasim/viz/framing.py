"""A camera that keeps the whole subject (exo, person, bench) in the picture, for any named camera.

MuJoCo's cameras are fixed where the scene put them: a tracking camera 2.6 m from the exo's centre
of mass, or a fixed front camera, can cut off the top of a person who is taller than the view.
:func:`fit_camera` keeps the camera's viewing direction (azimuth and elevation of the named
camera, as it stands in this frame: a tracking camera moves with its body) and places a free
:class:`mujoco.MjvCamera` so that every visible geom of every body but the world lies inside the
view with a margin: the aim point is the middle of the subject as the camera sees it, and the
distance the one at which the subject just fits (MARGIN free around it). The scene's cameras are
not changed; only the rendered view is.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

__all__ = ["subject_geoms", "fit_camera", "MARGIN"]

MARGIN = 0.08
"""Fraction of the view's half-size kept free around the subject."""


def subject_geoms(model: mujoco.MjModel) -> np.ndarray:
    """Ids of the geoms the picture must hold: those of every body but the world, in the visible groups
    (0-2), not fully transparent, and with a bounding radius (not planes)."""
    keep = [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] != 0
        and model.geom_group[g] <= 2
        and model.geom_rgba[g, 3] > 0
        and model.geom_rbound[g] > 0
    ]
    return np.array(keep, int)


def _angles(model, data, cam: mujoco.MjvCamera) -> tuple[float, float, float, np.ndarray]:
    """``(azimuth, elevation, distance to the aim point or 0, position)`` of the view ``cam`` stands for, deg.

    A camera looking (nearly) straight down or up gets the azimuth that keeps its up direction (no roll)."""
    if cam.type != mujoco.mjtCamera.mjCAMERA_FIXED:
        az, el = math.radians(cam.azimuth), math.radians(cam.elevation)
        f = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        return (
            float(cam.azimuth),
            float(cam.elevation),
            float(cam.distance),
            np.asarray(cam.lookat, float) - cam.distance * f,
        )
    i = cam.fixedcamid
    xmat = data.cam_xmat[i].reshape(3, 3)
    f, up = -xmat[:, 2], xmat[:, 1]
    el = math.degrees(math.asin(max(-1.0, min(1.0, f[2]))))
    el = max(-89.9, min(89.9, el))
    if math.hypot(f[0], f[1]) > 1e-3:
        az = math.degrees(math.atan2(f[1], f[0]))
    else:  # straight down: up = (cos az, sin az); up: the opposite
        s = 1.0 if f[2] < 0 else -1.0
        az = math.degrees(math.atan2(s * up[1], s * up[0]))
    return az, el, 0.0, data.cam_xpos[i].copy()


def _axes(az: float, el: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Forward, right and up axes of MuJoCo's free camera at azimuth ``az`` and elevation ``el``, deg."""
    a, e = math.radians(az), math.radians(el)
    f = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    up = np.array([-math.sin(e) * math.cos(a), -math.sin(e) * math.sin(a), math.cos(e)])
    return f, np.cross(f, up), up


def fit_camera(
    model, data, cam: mujoco.MjvCamera, aspect: float, geoms: np.ndarray, out: mujoco.MjvCamera | None = None
) -> mujoco.MjvCamera:
    """A free camera along ``cam``'s direction that holds every geom in ``geoms`` (see the module docstring).

    Parameters
    ----------
    model, data
        The model and its state after ``mj_forward`` (camera and geom poses of this frame).
    cam : mujoco.MjvCamera
        The named (fixed or tracking) or free camera to look along.
    aspect : float
        Width / height of the view, > 0.
    geoms : array of int
        Geom ids (:func:`subject_geoms`); none: ``cam`` itself is returned.
    out : mujoco.MjvCamera, optional
        Camera to fill (made if not given).
    """
    if len(geoms) == 0:
        return cam
    az, el, d_own, pos = _angles(model, data, cam)
    f, right, up = _axes(az, el)
    centres = data.geom_xpos[geoms]
    radius = model.geom_rbound[geoms]
    a_r, a_u, a_f = centres @ right, centres @ up, centres @ f
    mid_r = 0.5 * ((a_r - radius).min() + (a_r + radius).max())
    mid_u = 0.5 * ((a_u - radius).min() + (a_u + radius).max())
    mid_f = float(np.median(a_f))
    lookat = mid_r * right + mid_u * up + mid_f * f
    if d_own == 0.0:  # a camera in the scene: its distance to the aim point
        d_own = float(max((lookat - pos) @ f, 0.1))
    t_v = math.tan(math.radians(model.vis.global_.fovy) / 2) * (1.0 - MARGIN)
    t_h = t_v * aspect
    depth = a_f - mid_f  # along the view, from the aim point
    need = max(
        float(((np.abs(a_r - mid_r) + radius) / t_h - depth + radius).max()),
        float(((np.abs(a_u - mid_u) + radius) / t_v - depth + radius).max()),
    )
    cam_out = out if out is not None else mujoco.MjvCamera()
    cam_out.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam_out.lookat[:] = lookat
    cam_out.distance = need if need > 0.05 else d_own
    cam_out.azimuth, cam_out.elevation = az, el
    return cam_out
