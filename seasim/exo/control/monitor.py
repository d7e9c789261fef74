"""The exoskeleton's extra safety checks (joint range, cuff forces) for :class:`~seasim.controllers.safety.SafeController`."""

from __future__ import annotations

import numpy as np

from ...controllers.safety import SafetyLimits
from ...model import names as N
from ...runtime import sensor_addresses
from ..model.person import CUFFS

__all__ = ["ExoMonitor"]


class ExoMonitor:
    """The exo's extra checks: joint range and cuff interaction forces, from the model's sensors.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    exo : seasim.exo.model.options.ExoModel
        For the SEA joints (``exo.names``, sensors ``<prefix>joint_pos``) and the cuff compliance.
    limits : SafetyLimits
    """

    def __init__(self, model, data, exo, limits: SafetyLimits):
        self.data, self.limits = data, limits.validate()
        self.names = tuple(exo.names)
        self.q_adr = sensor_addresses(model, [p + N.JOINT_POS for p in exo.prefixes])
        rng = np.array([model.jnt_range[model.joint(n).id] for n in exo.names], float)
        limited = np.array([bool(model.jnt_limited[model.joint(n).id]) for n in exo.names])
        self.lo = np.where(limited, rng[:, 0] - limits.joint_margin_rad, -np.inf)
        self.hi = np.where(limited, rng[:, 1] + limits.joint_margin_rad, np.inf)
        self.cuffs = tuple(f"{c}_{s}" for s in "lr" for c in CUFFS)
        names = [f"cuff_{c}_{s}_{ax}_{kind}" for s in "lr" for c in CUFFS for ax in "xz" for kind in ("pos", "vel")]
        self.cuff_adr = sensor_addresses(model, names).reshape(len(self.cuffs), 2, 2)
        cp = exo.options.cuff
        self.k, self.b = float(cp.stiffness), float(cp.damping)
        self.q = np.zeros(len(self.names))
        self.c = np.zeros(self.cuff_adr.shape)

    def check(self):
        """``(reason, who, values)`` of the first violation, or None."""
        sd = self.data.sensordata
        np.take(sd, self.q_adr, out=self.q)
        bad = (self.q < self.lo) | (self.q > self.hi)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return (
                "joint range",
                self.names[i],
                {"q_rad": float(self.q[i]), "allowed_rad": [float(self.lo[i]), float(self.hi[i])]},
            )
        np.take(sd, self.cuff_adr, out=self.c)
        f = np.hypot(
            self.k * self.c[:, 0, 0] + self.b * self.c[:, 0, 1], self.k * self.c[:, 1, 0] + self.b * self.c[:, 1, 1]
        )
        if f.max() > self.limits.cuff_force_N:
            i = int(np.argmax(f))
            return "cuff interaction force", "cuff " + self.cuffs[i], {"cuff_force_N": float(f[i])}
        return None
