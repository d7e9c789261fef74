"""Cuff forces and ground reaction forces of the exo as arrows in a run's rerun recording.

:class:`CuffRecorder` is a simulate observer (it reads the state only: traces are bit-identical
with and without it). At each call it keeps, per cuff, the strap's anchor (the cuff body's slide
anchor, world frame, m) and the force the strap spring-damper applies to the person through the
cuff, ``-(k q + b qdot)`` along each strap slide's world axis (N). :meth:`CuffRecorder.arrows` gives
them to :func:`seasim.viz.force_arrows.log_force_arrows` (entity ``/world/cuff_force/<cuff>``).
:class:`GroundArrowRecorder` does the same for the ground reaction force on each foot (entity
``/world/grf/<foot>``): the sum of MuJoCo's floor contact forces on the geoms under that foot body
(:func:`seasim.exo.checks.floor.floor_contacts`: the force on the foot, world frame), at their force-weighted
mean contact point (no contact: a zero arrow at the foot body). It runs between steps, never inside
the control callback (where ``efc_force`` is one step behind the contacts).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..exo.checks.floor import floor_contacts

__all__ = ["CuffRecorder", "GroundArrowRecorder", "ARROW_SCALE_M_PER_N", "GRF_SCALE_M_PER_N"]

ARROW_SCALE_M_PER_N = 2e-3
"""Arrow length per newton of cuff force, m/N (50 N: a 10 cm arrow)."""

GRF_SCALE_M_PER_N = 5e-4
"""Arrow length per newton of ground reaction force, m/N (800 N: a 40 cm arrow)."""


class CuffRecorder:
    """Observer recording cuff anchors and strap forces every ``period_s`` of simulated time."""

    def __init__(self, model, exo, period_s: float = 1.0 / 30.0):
        cp = exo.options.cuff
        self.k, self.b, self.period_s = float(cp.stiffness), float(cp.damping), float(period_s)
        self.cuffs = {}
        for j in range(model.njnt):
            name = model.joint(j).name
            if name.startswith("cuff_") and name[-2:] in ("_x", "_z"):
                self.cuffs.setdefault(name[5:-2], []).append(j)
        self.qadr = {c: [int(model.jnt_qposadr[j]) for j in js] for c, js in self.cuffs.items()}
        self.vadr = {c: [int(model.jnt_dofadr[j]) for j in js] for c, js in self.cuffs.items()}
        self.t, self.origins, self.forces = [], {c: [] for c in self.cuffs}, {c: [] for c in self.cuffs}
        self.loop = None

    def __call__(self, model, data, loop) -> None:
        if self.loop is None:
            self.loop = loop
        elif loop is not self.loop:
            return  # only the first simulation
        self.t.append(float(data.time))
        for c, joints in self.cuffs.items():
            f = np.zeros(3)
            for j, qa, va in zip(joints, self.qadr[c], self.vadr[c]):
                f -= (self.k * data.qpos[qa] + self.b * data.qvel[va]) * data.xaxis[j]
            self.origins[c].append(data.xanchor[joints[0]].copy())
            self.forces[c].append(f)

    def arrows(self) -> dict:
        """Entity path -> (origins (n, 3) m, forces (n, 3) N) of every cuff."""
        return {f"/world/cuff_force/{c}": (np.array(self.origins[c]), np.array(self.forces[c])) for c in self.cuffs}


class GroundArrowRecorder:
    """Observer recording the ground reaction force on each foot every ``period_s`` of simulated time.

    Feet are the outermost bodies whose name contains ``foot`` (the exo's and the person's feet are
    kept apart); a contact of the ``floor`` geom with any other body counts under that body's name.
    """

    def __init__(self, model, period_s: float = 1.0 / 30.0, floor: str = "floor"):
        self.period_s = float(period_s)
        self.floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, floor)
        self.key = {}
        for b in range(1, model.nbody):
            key, a = model.body(b).name, b
            while a > 0:
                if "foot" in model.body(a).name:
                    key = model.body(a).name
                a = int(model.body_parentid[a])
            self.key[b] = key
        self.feet = sorted({k for b, k in self.key.items() if "foot" in k})
        self.body_of = {k: model.body(k).id for k in self.feet}
        self.t, self.origins, self.forces = [], {k: [] for k in self.feet}, {k: [] for k in self.feet}
        self._f6 = np.zeros(6)
        self.loop = None

    def __call__(self, model, data, loop) -> None:
        if self.loop is None:
            self.loop = loop
        elif loop is not self.loop:
            return  # only the first simulation
        force = {}
        for other, f, con in floor_contacts(model, data, self.floor, self._f6):
            key = self.key.get(int(model.geom_bodyid[other]))
            F, M = force.get(key, (np.zeros(3), np.zeros(3)))
            force[key] = (F + f, M + abs(f[2]) * con.pos)
        self.t.append(float(data.time))
        for k in self.feet:
            F, M = force.get(k, (np.zeros(3), np.zeros(3)))
            at = M / abs(F[2]) if abs(F[2]) > 1e-9 else data.xpos[self.body_of[k]].copy()
            self.origins[k].append(at)
            self.forces[k].append(F)

    def arrows(self) -> dict:
        """Entity path -> (origins (n, 3) m, forces (n, 3) N) of every foot."""
        return {f"/world/grf/{k}": (np.array(self.origins[k]), np.array(self.forces[k])) for k in self.feet}

    def peak_N(self) -> float:
        """Largest total ground reaction force over the recording, N (0: the feet never touched the floor)."""
        tot = sum((np.array(self.forces[k]) for k in self.feet), np.zeros((len(self.t), 3)))
        return float(np.linalg.norm(tot, axis=1).max()) if len(self.t) else 0.0
