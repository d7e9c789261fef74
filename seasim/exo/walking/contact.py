"""Ground reaction forces, centre of pressure, foot positions and falls, recorded during a walk.

:class:`GroundRecorder` is an observer of :func:`seasim.runtime.simulate` (called between
``mj_step`` calls every ``1 / record_hz`` of simulated time; it only reads the state). It must not
run inside the control callback: there the contacts are already those of the new state while
``efc_force`` still holds the previous step's solution, which gives nonsense forces whenever a
contact appears or goes. Each call sums MuJoCo's contact forces (:func:`mujoco.mj_contactForce`,
turned into the world frame) per sole: the vertical and forward ground reaction force and the centre
of pressure x (the vertical-force-weighted mean of the contact points), plus both together. It
logs the soles' centres and pitch, the pelvis coordinates and the BWS force, and flags a fall:
a contact of the floor with any geom that is not part of a foot, or the pelvis below
``fall_height``.
"""

from __future__ import annotations

import numpy as np

from ..checks.floor import floor_contacts

__all__ = ["GroundRecorder", "FALL_HEIGHT"]

FALL_HEIGHT = 0.65
"""Hip joint centre height below which the walker has fallen, m (about 3/4 of the standing height 0.93 m)."""


class GroundRecorder:
    """Per-foot GRF, centre of pressure, foot pose and fall flags at the control samples (see module docstring).

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    walk : seasim.exo.walking.model.WalkModel
    duration_s : float
        Simulated time of the run, s.
    record_hz : float
        Recording rate, Hz (the observer's period is its inverse).
    fall_height : float
        See :data:`FALL_HEIGHT`.
    """

    def __init__(self, model, data, walk, duration_s: float, record_hz: float, fall_height: float = FALL_HEIGHT):
        self.model, self.data, self.walk = model, data, walk
        self.period_s = 1.0 / float(record_hz)
        n = int(duration_s * record_hz + 0.5) + 2
        self.n = 0
        self.t = np.zeros(n)
        self.fz = np.zeros((n, 2))
        self.fx = np.zeros((n, 2))
        self.cop = np.full((n, 2), np.nan)
        self.sole = np.zeros((n, 2, 2))
        self.foot_pitch = np.zeros((n, 2))
        self.pelvis = np.zeros((n, 3))
        self.bws = np.zeros(n)
        self.nonfoot = np.zeros(n, bool)
        self.fall_time = None
        self.fall_reason = None
        self.fall_height = float(fall_height)
        self._f6 = np.zeros(6)
        self._sole_of = {walk.soles[0]: 0, walk.soles[1]: 1}
        self._foot = walk.foot_geoms

    def __call__(self, model, data, loop=None) -> None:
        """Record the state of ``data`` now (``loop``: the control loop, for the run's start time)."""
        i = self.n
        if i >= len(self.t) or data is not self.data:
            return
        m, d, w = self.model, self.data, self.walk
        self.t[i] = d.time - (loop.t0 if loop is not None else 0.0)
        fz, fx, mx = np.zeros(2), np.zeros(2), np.zeros(2)
        nonfoot = False
        for other, f, con in floor_contacts(m, d, w.floor, self._f6):
            leg = self._sole_of.get(other)
            if leg is None:
                if other not in self._foot:
                    nonfoot = True
                continue
            fz[leg] += f[2]
            fx[leg] += f[0]
            mx[leg] += f[2] * con.pos[0]
        self.fz[i], self.fx[i] = fz, fx
        with np.errstate(invalid="ignore", divide="ignore"):
            self.cop[i] = np.where(fz > 1e-6, mx / fz, np.nan)
        for leg, g in enumerate(w.soles):
            self.sole[i, leg] = d.geom_xpos[g][[0, 2]]
            R = d.geom_xmat[g].reshape(3, 3)
            self.foot_pitch[i, leg] = np.arctan2(-R[2, 0], R[0, 0])
        self.pelvis[i] = d.qpos[w.pelvis_qadr]
        self.bws[i] = d.actuator_force[w.bws_actuator]
        self.nonfoot[i] = nonfoot
        if self.fall_time is None:
            if nonfoot:
                self.fall_time, self.fall_reason = self.t[i], "a non-foot geom touched the floor"
            elif w.base_height + self.pelvis[i, 1] < self.fall_height:
                self.fall_time, self.fall_reason = self.t[i], f"pelvis below {self.fall_height} m"
        self.n = i + 1

    @property
    def cop_total(self) -> np.ndarray:
        """Centre of pressure x of both feet together, m (NaN without contact)."""
        n = self.n
        fz = self.fz[:n]
        tot = fz.sum(axis=1)
        num = np.nansum(np.where(fz > 1e-6, self.cop[:n] * fz, 0.0), axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(tot > 1e-6, num / tot, np.nan)

    def columns(self) -> dict:
        """Trace columns (at the recording rate; time column ``ground/t_s``)."""
        n = self.n
        cols = {
            "ground/t_s": self.t[:n].copy(),
            "ground/bws_force_N": self.bws[:n].copy(),
            "ground/cop_x_m": self.cop_total,
        }
        for leg, s in enumerate("lr"):
            cols[f"ground/fz_{s}_N"] = self.fz[:n, leg].copy()
            cols[f"ground/fx_{s}_N"] = self.fx[:n, leg].copy()
            cols[f"ground/cop_{s}_x_m"] = self.cop[:n, leg].copy()
            cols[f"ground/sole_{s}_x_m"] = self.sole[:n, leg, 0].copy()
            cols[f"ground/sole_{s}_z_m"] = self.sole[:n, leg, 1].copy()
            cols[f"ground/foot_{s}_pitch_rad"] = self.foot_pitch[:n, leg].copy()
        for j, name in enumerate(("x_m", "z_m", "pitch_rad")):
            cols[f"ground/pelvis_{name}"] = self.pelvis[:n, j].copy()
        return cols
