"""Domain randomisation of a compiled model's SEAs in place: m_m, b_m and K_s scaled (the paper's uncertainty box).

:func:`seasim.design.analysis.corner_scales` gives the box's corners; :class:`SEAScaling` puts any point
of it into a model without recompiling: the rotor's inertia about the screw axis and the nut's mass
(together the reflected mass m_m) by ``m``, the motor hinge's damping (b_m c^2) by ``b``, the spring
joint's stiffness K_s by ``k``, for every SEA of ``prefixes``. The nominal values are kept, so each
call scales from them.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from ..model import names as N

__all__ = ["SEAScaling"]


class SEAScaling:
    """Scale the SEAs ``prefixes`` of ``model`` by ``(m, b, k)`` from their nominal values.

    Parameters
    ----------
    model : mujoco.MjModel
    prefixes : sequence of str
        The SEAs' name prefixes (``""`` on the rig, ``"<sea>_"`` on the exo).
    """

    def __init__(self, model: mujoco.MjModel, prefixes: Sequence[str]) -> None:
        self.model = model
        self.rotor = np.array([model.body(p + N.ROTOR).id for p in prefixes])
        self.nut = np.array([model.body(p + N.NUT).id for p in prefixes])
        self.motor_dof = np.array([model.jnt_dofadr[model.joint(p + N.MOTOR_JOINT).id] for p in prefixes])
        self.spring = np.array([model.joint(p + N.SPRING_JOINT).id for p in prefixes])
        self.inertia0 = model.body_inertia[self.rotor].copy()
        self.mass0 = model.body_mass[self.nut].copy()
        self.damping0 = model.dof_damping[self.motor_dof].copy()
        self.stiffness0 = model.jnt_stiffness[self.spring].copy()

    def apply(self, m: float, b: float, k: float) -> None:
        """The model's SEAs with m_m, b_m, K_s scaled by ``m``, ``b``, ``k`` (1, 1, 1: nominal)."""
        md = self.model
        md.body_inertia[self.rotor] = self.inertia0 * m
        md.body_mass[self.nut] = self.mass0 * m
        md.dof_damping[self.motor_dof] = self.damping0 * b
        md.jnt_stiffness[self.spring] = self.stiffness0 * k
        mujoco.mj_setConst(md, mujoco.MjData(md))
