"""``seasim/ExoAssist-v0``: assistance torques on the six-SEA exoskeleton worn by the rigid person.

The set-up is ``exo_transparency``'s (the simplest faithful one that exists; the MyoLeg person does not
yet): the pelvis is held above the floor (the legs step in the air, :func:`seasim.exo.model.shipped.build_exo`),
the person's joint servos (:class:`~seasim.exo.control.world.HumanDriver`, the builder's 300 N m/rad,
15 N m s/rad) walk the CPG gait reference (:func:`seasim.exo.control.gait.gait_reference`), and the exo's
controller (:func:`seasim.exo.control.stack.make_controller`: joint impedance, stiffness and damping 0
by default, over the H-infinity force loops behind the drives) runs at ``rate_hz`` (2 kHz). Once per
policy period (100 Hz) the agent's action a in [-1, 1]^6 sets the assistance torque
tau_a = a * ``torque_scale`` N m per joint (hip, knee, ankle, left leg first), held over the period and added
to the joint impedance's torque: F_ref = (K (q_ref - q) + B (qd_ref - qd) + tau_a) / r(q) for every SEA.

Observation (float32, 38): the six joint angles [rad] and velocities [rad/s] (the exo's encoders), the
gait phase of the left leg as (sin, cos), the six cuff interaction forces [N] (thigh, shank, foot,
left then right: strap stiffness and damping times the strap's deflection and rate), and per SEA F_l
[N] and the motor speed [rad/s], and the joint reference q_ref [rad] the person's servos track.

Reward, per period, minus the sum of three normalised costs:
``w_human * mean((tau_h / 50 N m)^2)`` (the person's joint servo torques), ``w_cuff * mean((F_cuff / 100 N)^2)``
(the interaction) and ``w_power * P_el / 100 W`` (the drives' electrical input power, positive part,
summed over the SEAs); all at the end of the period. The episode is truncated after ``cycles`` gait
cycles and terminates early if the simulation diverges or a joint leaves its reference by more than
``max_error_deg`` (``info["diverged"]``, ``info["reason"]``).

``timestep`` defaults to 5e-4 s (the scenarios use 1e-4 s; 5e-4 s is five times faster and stays
within 0.085 deg of the 1e-4 s joint angles over two cycles, docs/rl.md). ``randomize`` scales
m_m, b_m, K_s of all six SEAs by one draw from the +-``uncertainty`` box at every reset
(:class:`~.sea_scaling.SEAScaling`, the controller stays nominal).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from ..errors import SeasimError, check
from ..exo.control.gait import CPG, gait_reference
from ..exo.control.stack import ExoControl, make_controller
from ..exo.control.world import HumanDriver
from ..exo.model.person import CUFFS
from ..exo.model.poses import pose_qpos
from ..exo.model.shipped import EXO_SEA_NAMES, build_exo
from ..model import names as N
from ..runtime import SEAChannels
from .actions import checked_action
from .frames import RenderedEnv
from .sea_scaling import SEAScaling
from .stepper import PolicyStepper

__all__ = ["ExoAssistEnv", "OBS_SIZE"]

OBS_SIZE = 38
"""q (6), qd (6), phase (2), cuff forces (6), F_l (6), motor speed (6), and the reference q_ref (6)."""


class ExoAssistEnv(RenderedEnv, gym.Env):
    """The exo with the person walking, the agent adding an assistance torque per joint.

    Parameters
    ----------
    cycles : float
        Episode length in gait cycles.
    period : float
        Gait cycle period, s.
    policy_hz, rate_hz : float
        Policy and control rates, Hz.
    timestep : float
        Physics timestep, s.
    inner : str
        The SEA force loop: ``"hinf"`` or ``"pid"``.
    weights : str
        H-infinity weight set.
    torque_scale : float
        Assistance torque per unit action, N m.
    stiffness, damping : tuple of float
        The joint impedance of hip, knee, ankle under the assistance (N m/rad, N m s/rad).
    w_human, w_cuff, w_power : float
        Weights of the reward's costs.
    max_error_deg : float
        Joint tracking error that ends the episode, deg.
    randomize : bool
        Scale the SEAs in the uncertainty box at every reset.
    uncertainty : float
        Half-width of the box (0.5: +-50 %).
    native : str
        ``"auto"``, ``"on"`` or ``"off"``.
    render_mode : str, optional
        ``"rgb_array"`` or None.
    width, height : int
        Frame size, pixels.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(
        self,
        cycles: float = 2.0,
        period: float = 1.6,
        policy_hz: float = 100.0,
        rate_hz: float = 2000.0,
        timestep: float = 5e-4,
        inner: str = "hinf",
        weights: str = "tuned",
        torque_scale: float = 20.0,
        stiffness: tuple = (0.0, 0.0, 0.0),
        damping: tuple = (0.0, 0.0, 0.0),
        w_human: float = 1.0,
        w_cuff: float = 1.0,
        w_power: float = 0.1,
        max_error_deg: float = 45.0,
        randomize: bool = False,
        uncertainty: float = 0.5,
        native: str = "auto",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
    ) -> None:
        check(0 < cycles <= 100, "cycles", cycles, "a number of gait cycles in (0, 100]")
        check(1e-5 <= timestep <= 1e-3, "timestep", timestep, "a physics timestep in [1e-5, 1e-3] s")
        check(torque_scale > 0, "torque_scale", torque_scale, "a torque > 0 N m")
        check(0 <= uncertainty < 1, "uncertainty", uncertainty, "a fraction in [0, 1)")
        check(native in ("auto", "on", "off"), "native", native, "one of auto, on, off")
        check(render_mode in (None, "rgb_array"), "render_mode", render_mode, "None or rgb_array")
        self.policy_hz, self.rate_hz, self.torque_scale = float(policy_hz), float(rate_hz), float(torque_scale)
        self.n_steps = max(1, int(round(cycles * period * policy_hz)))
        self.w = (float(w_human), float(w_cuff), float(w_power))
        self.max_error = math.radians(max_error_deg)
        self.randomize, self.uncertainty, self.native = bool(randomize), float(uncertainty), native
        self.render_mode, self._size = render_mode, (int(width), int(height))
        names = self.names = EXO_SEA_NAMES
        cpg = CPG(period).validate()
        n_ctrl = round(rate_hz / policy_hz)
        n = self.n_steps * n_ctrl + 1
        self.q_ref, qd_ref = gait_reference(n, rate_hz, cpg, names)
        self.phase = cpg.phases(n, 1.0 / rate_hz)[0][:, 0]
        self.n_ctrl = n_ctrl
        model, exo = build_exo(self.q_ref[:: max(1, int(rate_hz * period / 200))], 0.02)
        model.opt.timestep = float(timestep)
        self.model, self.exo = model, exo
        self.scaling = SEAScaling(model, exo.prefixes)
        self.control = ExoControl(
            rate_hz=self.rate_hz, inner=inner, weights=weights, stiffness=stiffness, damping=damping
        )
        self.tau = np.zeros((n, 6))  # the assistance table the controller reads (written ahead per period)
        cuff = exo.options.cuff
        sens = [f"cuff_{c}_{s}_{ax}_{kind}" for s in "lr" for c in CUFFS for ax in "xz" for kind in ("pos", "vel")]
        adr = [model.sensor_adr[model.sensor(nm).id] for nm in sens]
        self._cuff_adr = np.array(adr).reshape(6, 2, 2)  # cuff, axis, pos/vel
        self._cuff_gain = np.array([cuff.stiffness, cuff.damping])
        self.action_space = spaces.Box(-1.0, 1.0, (6,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)
        self.scale = (1.0, 1.0, 1.0)
        self._frames = None
        self._build()
        self._t, self._done = 0, True

    def _build(self) -> None:
        """Channels (calibrated to the springs as they are), the controller, the loop."""
        m, exo = self.model, self.exo
        ch = self.channels = SEAChannels.from_model(m, self.names, exo.prefixes)
        self._stepper_data = mujoco.MjData(m)
        self.human = HumanDriver(m, self._stepper_data, self.names, self.q_ref)
        qd = np.gradient(self.q_ref, 1.0 / self.rate_hz, axis=0)
        self.ctrl, self.law = make_controller(
            self.control,
            m,
            self._stepper_data,
            exo,
            ch,
            self.q_ref,
            qd,
            self.tau,
            world=self.human,
            n_log=len(self.tau),
        )
        self.stepper = PolicyStepper(
            m, self.ctrl, ch, self.rate_hz, self.policy_hz, self.n_steps, self.native, data=self._stepper_data
        )
        self.drive = self.ctrl
        self._q_adr = [m.sensor_adr[m.sensor(p + N.JOINT_POS).id] for p in exo.prefixes]
        self._qd_adr = [m.sensor_adr[m.sensor(p + N.JOINT_VEL).id] for p in exo.prefixes]
        self._fl_adr = np.array([ch.sensor_adr(m, N.SPRING_POS)]).ravel()
        self._w_adr = np.array([ch.sensor_adr(m, N.MOTOR_VEL)]).ravel()
        self._vm_adr = np.array([ch.sensor_adr(m, N.NUT_VEL)]).ravel()

    @property
    def native_note(self) -> str:
        """Which control callback runs, and why."""
        return self.stepper.native_note

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """A new episode from the gait's first posture (and, with ``randomize``, newly scaled SEAs)."""
        super().reset(seed=seed)
        if self.randomize:
            u = self.uncertainty
            self.scale = tuple(float(s) for s in 1.0 + self.np_random.uniform(-u, u, 3))  # type: ignore[assignment]
            self.scaling.apply(*self.scale)
            self._build()
        self.tau[:] = 0.0
        self.stepper.reset()
        d = self.stepper.data
        pose_qpos(self.model, self.exo, dict(zip(self.names, self.q_ref[0])), d)
        mujoco.mj_forward(self.model, d)
        self._t, self._done = 0, False
        return self._obs(), {"scale": self.scale, "native": self.native_note}

    def step(self, action: object) -> tuple[np.ndarray, float, bool, bool, dict]:
        """One policy period with the assistance torque ``action * torque_scale``."""
        if self._done:
            raise SeasimError("step()", "after the episode ended", "reset() first")
        a, clipped = checked_action(action, self.action_space)
        k0 = self.stepper.k
        self.tau[k0 : k0 + self.n_ctrl + 1] = a * self.torque_scale
        why = self.stepper.step(np.zeros(0))
        self._t += 1
        d = self.stepper.data
        if why is None:
            err = np.abs(d.sensordata[self._q_adr] - self.q_ref[min(self.stepper.k, len(self.q_ref) - 1)])
            if err.max() > self.max_error:
                why = f"joint {self.names[int(err.argmax())]} left its reference by {math.degrees(err.max()):.1f} deg"
        obs = self._obs()
        info: dict[str, Any] = {"action_clipped": clipped, "diverged": why is not None}
        if why is not None:
            info["reason"] = why
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            reward = -10.0 * float(self.n_steps - self._t + 1)
        else:
            tau_h = d.actuator_force[self.human.ids] / 50.0
            cuff = self._cuffs() / 100.0
            dr = self.drive
            k = min(dr.k, dr.n_log) - 1
            i = dr.log_i[k] if k >= 0 else np.zeros(6)
            p_el = float(np.maximum((dr.R * i + dr.ke_c * d.sensordata[self._vm_adr]) * i, 0.0).sum())
            wh, wc, wp = self.w
            reward = -float(wh * np.mean(tau_h**2) + wc * np.mean(cuff**2) + wp * p_el / 100.0)
            info.update(human_torque_rms_Nm=50.0 * float(np.sqrt(np.mean(tau_h**2))), power_W=p_el)
        terminated = why is not None
        truncated = not terminated and self._t >= self.n_steps
        self._done = terminated or truncated
        return obs, reward, terminated, truncated, info

    def _cuffs(self) -> np.ndarray:
        s = self.stepper.data.sensordata[self._cuff_adr]  # (6, 2 axes, pos/vel)
        f = s @ self._cuff_gain
        return np.hypot(f[:, 0], f[:, 1])

    def _obs(self) -> np.ndarray:
        s = self.stepper.data.sensordata
        k = min(self.stepper.k, len(self.phase) - 1)
        ph = self.phase[k]
        fl = -self.channels.spring_stiffness * s[self._fl_adr]
        parts = (s[self._q_adr], s[self._qd_adr], [math.sin(ph), math.cos(ph)], self._cuffs(), fl, s[self._w_adr])
        return np.concatenate([np.asarray(p, float) for p in parts] + [self.q_ref[k]]).astype(np.float32)
