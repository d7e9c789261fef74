"""What the control callback advances besides the exo's controller: the person's muscles, an external push.

Each object's ``update(k)`` runs at every control sample before the controller (the ``world`` of
:class:`~seasim.exo.control.cascade.ExoController`): it simulates the environment at the control
rate, it is not part of the exo's controller.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...errors import check
from ...model import names as N
from ...runtime import element_ids, sensor_addresses
from ..model.options import ExoModel

__all__ = ["HumanDriver", "JointDisturbance", "actuator_ids", "sample_table"]


def actuator_ids(model: mujoco.MjModel, names) -> np.ndarray:
    """Ids of the actuators ``names``."""
    return element_ids(model, mujoco.mjtObj.mjOBJ_ACTUATOR, names, "an actuator of the exo model")


def sample_table(value, n: int, name: str) -> np.ndarray:
    """``value`` as a contiguous (n_samples, n) table of finite numbers (one row: held); one-line error."""
    a = np.asarray(value, float)
    a = np.repeat(a[None], 1, 0) if a.ndim == 1 else a
    check(
        a.ndim == 2 and a.shape[1] == n and len(a) >= 1 and bool(np.all(np.isfinite(a))),
        name,
        a.shape,
        f"finite values of shape (n_samples, {n}) or ({n},)",
    )
    return np.ascontiguousarray(a)


class HumanDriver:
    """The person's "muscles": the human joint servos track a joint-angle reference.

    Writes ``q_ref[k]`` into the ``human_<joint>`` position actuators at sample ``k`` (the
    builder's servo: a joint torque kp (q_ref - q) - kv qd, i.e. human joint torques drive the
    motion). With ``relaxed=True`` the servos are switched off in the model (gain and bias 0)
    and the person is passive (only the joints' own damping).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, joints, q_ref=None, relaxed: bool = False) -> None:
        self.ids = actuator_ids(model, ["human_" + j for j in joints])
        self.data = data
        if relaxed:
            model.actuator_gainprm[self.ids, 0] = 0.0
            model.actuator_biasprm[self.ids, 1:3] = 0.0
            self.q_ref = None
        else:
            self.q_ref = sample_table(q_ref, len(joints), "human q_ref")
        self._ctrl = data.ctrl

    def update(self, k: int) -> None:
        if self.q_ref is not None:
            self._ctrl[self.ids] = self.q_ref[k if k < len(self.q_ref) else len(self.q_ref) - 1]


class JointDisturbance:
    """An external force ``w(t)`` along SEA rods, applied as the joint torque r(q) w (``qfrc_applied``).

    It acts between the SEA's spring and the joint (at the SEA output), so the force loop does not
    see it directly: the joint impedance has to hold it. ``w`` is (n_samples, n_joints) [N].
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, exo: ExoModel, joints, w) -> None:
        self.data, self.exo = data, exo
        self.sea = np.array([exo.names.index(j) for j in joints], dtype=np.intp)
        self.dofs = np.array([model.jnt_dofadr[model.joint(j).id] for j in joints], dtype=np.intp)
        self.q_adr = sensor_addresses(model, [p + N.JOINT_POS for p in exo.prefixes])
        self.w = sample_table(w, len(joints), "disturbance")
        n = len(exo.mounts)
        self.q, self.r, self.w1, self.w2 = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
        self.tau = np.zeros(len(joints))

    def update(self, k: int) -> None:
        np.take(self.data.sensordata, self.q_adr, out=self.q, mode="clip")
        self.exo.arms.r_into(self.q, self.r, self.w1, self.w2)
        np.take(self.r, self.sea, out=self.tau)
        self.tau *= self.w[k if k < len(self.w) else len(self.w) - 1]
        self.data.qfrc_applied[self.dofs] = self.tau
