"""End stops of a run: how hard and how long each limited joint sat on its stop.

:class:`LimitRecorder` is a :func:`seasim.runtime.simulate` observer (it reads the state only: a
run is bit-identical with and without it). At each call it reads MuJoCo's joint-limit constraint
rows (``efc_type == mjCNSTR_LIMIT_JOINT``): their force is the stop's contact force on the joint,
a torque (N m) for a hinge, a force (N) for a slide. MuJoCo writes these rows only while a joint
is at or past a limit, with a force >= 0 pushing it back into its range.

:meth:`LimitRecorder.metrics` gives, per limited joint: the peak stop torque or force, the share of
the recorded samples at the stop (force > 0), and which end was reached. Hinges (the exo's and
the person's joints) and slides (the SEA springs' end stops, the nuts' travel) are reported apart
because their units differ.

Called after each ``mj_step``, the recorder sees the constraint forces of the step just taken.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["LimitRecorder", "limit_metrics"]

_LIMIT = int(mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT)
_HINGE, _SLIDE = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)


class LimitRecorder:
    """Observer: peak joint-limit force and time at the stop of every limited hinge and slide.

    Parameters
    ----------
    model : mujoco.MjModel, optional
        The model; None: the model of the first call (for a run whose model is built inside it).
    period_s : float, optional
        Sampling period, s. Default 1 ms: on a 1-cycle ``exo_gait`` the knee stops' peak torque and time
        at the stop equal those sampled at every 0.1 ms physics step to 3 digits (23.789 against 23.796
        N m, 2.561 against 2.556 %), at a tenth of the cost.
    """

    def __init__(self, model: mujoco.MjModel | None = None, period_s: float = 1e-3):
        self.period_s = float(period_s)
        self.samples, self.loop, self._slot = 0, None, None
        if model is not None:
            self._bind(model)

    def _bind(self, model) -> None:
        types = np.asarray(model.jnt_type)
        self.joints = np.flatnonzero(np.asarray(model.jnt_limited, bool) & ((types == _HINGE) | (types == _SLIDE)))
        self.names = [model.joint(int(j)).name for j in self.joints]
        self.kind = {n: ("hinge" if types[j] == _HINGE else "slide") for n, j in zip(self.names, self.joints)}
        self._slot = np.full(model.njnt, -1)
        self._slot[self.joints] = np.arange(len(self.joints))
        self._qadr = np.asarray(model.jnt_qposadr)[self.joints]
        self._mid = np.asarray(model.jnt_range)[self.joints].mean(axis=1)
        k = len(self.joints)
        self.peak = np.zeros(k)
        self.at_stop = np.zeros(k, dtype=np.int64)
        self.lower = np.zeros(k, dtype=bool)
        self.upper = np.zeros(k, dtype=bool)

    def __call__(self, model, data, loop) -> None:
        if self.loop is None:
            self.loop = loop
            if self._slot is None:
                self._bind(model)
        elif loop is not self.loop:
            return  # only the first simulation
        self._record(data)

    def _record(self, data) -> None:
        self.samples += 1
        rows = np.flatnonzero(data.efc_type[: data.nefc] == _LIMIT)
        if rows.size == 0:
            return
        slot = self._slot[data.efc_id[rows]]
        keep = slot >= 0
        slot, force = slot[keep], data.efc_force[rows[keep]]
        np.maximum.at(self.peak, slot, np.abs(force))
        hit = np.unique(slot[force > 0])
        self.at_stop[hit] += 1
        below = data.qpos[self._qadr[hit]] < self._mid[hit]
        self.lower[hit[below]] = True
        self.upper[hit[~below]] = True

    def metrics(self) -> dict:
        """The end-stop metrics (see :func:`limit_metrics`); empty per-joint tables if it never ran."""
        return limit_metrics(self)


def _ends(lo: bool, hi: bool) -> str:
    return "both" if lo and hi else "lower" if lo else "upper" if hi else "none"


def limit_metrics(rec: LimitRecorder) -> dict:
    """Metrics of a :class:`LimitRecorder`.

    Returns
    -------
    dict
        ``joint_limit_peak_torque_Nm`` and ``joint_limit_time_pct`` (share of samples at the stop, %)
        and ``joint_limit_end`` (``lower``, ``upper``, ``both``, ``none``) per limited hinge;
        ``slide_limit_peak_force_N``, ``slide_limit_time_pct``, ``slide_limit_end`` per limited slide
        (SEA springs and nuts); ``limit_samples``, the number of samples they come from.
    """
    out = {
        "joint_limit_peak_torque_Nm": {},
        "joint_limit_time_pct": {},
        "joint_limit_end": {},
        "slide_limit_peak_force_N": {},
        "slide_limit_time_pct": {},
        "slide_limit_end": {},
        "limit_samples": int(rec.samples),
    }
    for i, name in enumerate(rec.names if rec._slot is not None else ()):
        pre = "joint_limit_" if rec.kind[name] == "hinge" else "slide_limit_"
        unit = "peak_torque_Nm" if rec.kind[name] == "hinge" else "peak_force_N"
        out[pre + unit][name] = float(rec.peak[i])
        out[pre + "time_pct"][name] = 100.0 * float(rec.at_stop[i]) / max(rec.samples, 1)
        out[pre + "end"][name] = _ends(bool(rec.lower[i]), bool(rec.upper[i]))
    return out
