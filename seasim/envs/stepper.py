"""A :class:`~seasim.runtime.ControlLoop` advanced one policy step at a time, its reference written ahead.

The environments run the control loop of the scenarios unchanged (2 kHz, the one-sample computation
delay, the native C callback when available) and only decide, once per policy step, what the loop's
reference input holds for the coming control samples. The loop is made once per model with a
reference table as long as the episode and no trace (``n_log=0``); :meth:`PolicyStepper.step` writes
the policy's reference into the rows of the next policy period (zero-order hold at the policy rate),
installs the callback for that period's physics steps and checks the state with
:func:`seasim.runtime.diagnose` (a MuJoCo warning, a non-finite state), so that a divergence ends the
episode instead of raising. The callback is installed only inside :meth:`step`, so several
environments may live in one process (a synchronous vector environment).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..errors import check
from ..runtime import Controller, ControlLoop, SEAChannels, diagnose

__all__ = ["PolicyStepper", "periods"]


def periods(model: mujoco.MjModel, rate_hz: float, policy_hz: float) -> tuple[int, int]:
    """``(control samples, physics steps)`` per policy period; both must be whole numbers."""
    h = model.opt.timestep
    n_ctrl = round(rate_hz / policy_hz)
    check(
        policy_hz > 0 and n_ctrl >= 1 and abs(n_ctrl * policy_hz - rate_hz) < 1e-6 * rate_hz,
        "policy_hz",
        policy_hz,
        f"a policy rate that divides the {rate_hz:g} Hz control rate (e.g. 50, 100, 200, 500 Hz)",
    )
    n_phys = round(n_ctrl / (rate_hz * h))
    return int(n_ctrl), int(n_phys)


class PolicyStepper:
    """Run ``controller`` on ``model`` one policy period per :meth:`step`.

    Parameters
    ----------
    model : mujoco.MjModel
    controller : Controller
        The runtime controller of all SEAs; its inputs may name the reference ``ref_name``.
    channels : SEAChannels
    rate_hz : float
        Control rate, Hz.
    policy_hz : float
        Policy rate, Hz (divides ``rate_hz``).
    n_policy_steps : int
        Longest episode, in policy steps (the length of the reference table).
    native : str
        ``"auto"``, ``"on"`` or ``"off"`` (:class:`~seasim.runtime.ControlLoop`).
    ref_name : str
        The loop's reference the policy writes (``"F_ref"``).
    keyframe : str, optional
        Keyframe the state is reset to (the model's default state otherwise).
    data : mujoco.MjData, optional
        The state to step (a controller that reads ``data`` itself, as the exo's, needs the same one).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        controller: Controller,
        channels: SEAChannels,
        rate_hz: float,
        policy_hz: float,
        n_policy_steps: int,
        native: str = "auto",
        ref_name: str = "F_ref",
        keyframe: str | None = None,
        data: mujoco.MjData | None = None,
    ) -> None:
        self.model, self.controller, self.channels = model, controller, channels
        self.n_ctrl, self.n_phys = periods(model, rate_hz, policy_hz)
        self.data = data if data is not None else mujoco.MjData(model)
        self.key = None if keyframe is None else mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, keyframe)
        n = channels.n
        j0 = ref_name in controller.inputs  # the exo's controller takes its reference from its own tables
        rows = int(n_policy_steps) * self.n_ctrl + 1
        self.loop = ControlLoop(
            model,
            self.data,
            controller,
            channels,
            rate_hz,
            {ref_name: np.zeros((rows, n))} if j0 else {},
            n_log=0,
            native=native,
        )
        ni = len(controller.inputs)
        j = controller.inputs.index(ref_name) if ref_name in controller.inputs else None
        self._cols = (
            np.arange(n) * ni + j if j is not None else np.zeros(0, int)
        )  # the reference's columns of the loop's input table (SEA-major)
        self.native_note = self.loop.native_note
        self.reset()

    def reset(self) -> None:
        """The model's initial state (or the keyframe), the loop and controller reset; sample 0 next."""
        if self.key is None:
            mujoco.mj_resetData(self.model, self.data)
        else:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.key)
        mujoco.mj_forward(self.model, self.data)  # sensors of the start state (no callback installed)
        self.loop.reset()

    @property
    def k(self) -> int:
        """The next control sample."""
        return self.loop.k_next

    def step(self, reference: np.ndarray) -> str | None:
        """One policy period with ``reference`` (n,) held; None, or why the state diverged (one line)."""
        loop = self.loop
        k0 = loop.k_next
        rows = loop.ref_part
        k1 = min(k0 + self.n_ctrl + 1, len(rows))
        if k0 < len(rows) and len(self._cols):
            rows[k0:k1, self._cols] = reference  # +1 row: the value held if the episode runs past the table
        with loop:
            loop.step(self.n_phys)
        why = diagnose(self.model, self.data, self.channels)
        return None if why is None else why[0]
