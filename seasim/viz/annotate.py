"""What a frame adds to the plain scene so the SEA visibly works: magnified deflection, force arrows.

A 10 N step deflects the bench's spring by 0.13 mm: invisible at any camera distance.
:class:`FrameAnnotations` (``--magnify X``, ``--force-arrows``) renders from a scratch copy of the
state whose hinge and slide joints sit at ``qpos0 + X (qpos - qpos0)`` (positions only:
``mj_fwdPosition``, which never runs the control callback; the simulation's own data is not
touched), and adds one arrow per SEA at its end-effector along the spring axis, of length
``F_l * arrow_scale`` (F_l read as the hardware would, from the spring sensor).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..errors import check
from ..model import names as N

__all__ = ["FrameAnnotations", "ARROW_RGBA"]

ARROW_RGBA = np.array([0.95, 0.35, 0.1, 1.0], np.float32)
"""Colour of the force arrows (orange)."""

_SCALABLE = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


class FrameAnnotations:
    """Magnified deflection and force arrows for one model's frames.

    Parameters
    ----------
    magnify : float
        Factor on every hinge and slide displacement from ``qpos0`` in the drawn pose, >= 1.
    force_arrows : bool
        Draw an arrow of F_l per SEA at its spring.
    arrow_scale : float
        Arrow length per newton, m/N, > 0.
    """

    def __init__(self, magnify: float = 1.0, force_arrows: bool = False, arrow_scale: float = 5e-3):
        check(np.isfinite(magnify) and 1.0 <= magnify <= 1e5, "--magnify", magnify, "a factor in [1, 100000]")
        check(np.isfinite(arrow_scale) and arrow_scale > 0, "--arrow-scale", arrow_scale, "metres per newton > 0")
        self.magnify, self.force_arrows, self.arrow_scale = float(magnify), bool(force_arrows), float(arrow_scale)
        self.scratch = None
        self._model = None

    @property
    def active(self) -> bool:
        return self.magnify != 1.0 or self.force_arrows

    def pose(self, model, data):
        """The MjData to draw: ``data`` itself, or the scratch copy with magnified displacements."""
        if self.magnify == 1.0:
            return data
        if self._model is not model:
            self._model, self.scratch = model, mujoco.MjData(model)
            adr = [int(model.jnt_qposadr[j]) for j in range(model.njnt) if int(model.jnt_type[j]) in _SCALABLE]
            self._adr = np.array(adr, int)
        s = self.scratch
        s.qpos[:] = data.qpos
        q0 = model.qpos0[self._adr]
        s.qpos[self._adr] = q0 + self.magnify * (data.qpos[self._adr] - q0)
        s.time = data.time
        mujoco.mj_fwdPosition(model, s)
        return s

    def add_arrows(self, model, data, drawn, loop, scene) -> None:
        """Append the force arrows to ``scene`` (after ``mjv_updateScene``); F_l from ``data``, pose ``drawn``."""
        if not self.force_arrows:
            return
        ch = loop.ch
        F_l = -ch.spring_stiffness * data.sensordata[ch.sensor_adr(model, N.SPRING_POS)]
        for prefix, F in zip(ch.prefixes, F_l):
            if scene.ngeom >= scene.maxgeom:
                return
            j = model.joint(prefix + "spring").id
            start = drawn.xanchor[j].astype(float)
            end = start + drawn.xaxis[j] * F * self.arrow_scale
            if np.linalg.norm(end - start) < 1e-6:
                continue
            g = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(), ARROW_RGBA)
            mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.006, start, end)
            scene.ngeom += 1
