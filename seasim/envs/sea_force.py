"""``seasim/SEAForce-v0``: force tracking on the paper's SEA test rig (fixed load), as a Gymnasium environment.

The rig (:func:`seasim.rig.model.load_rig`) runs the scenarios' control loop at ``rate_hz`` (2 kHz,
physics 10 kHz, the one-sample computation delay) behind the paper's drive
(:class:`~seasim.controllers.drive.DriveController`, :data:`seasim.drive.motors.PAPER_DRIVE`: the
current and voltage limits, the force-speed line). Once per policy period (``policy_hz``, 100 Hz) the
agent acts:

- ``action_mode="force_ref"`` (default): the action a in [-1, 1] is the force reference
  F_ref = a * ``force_scale`` N of the force law (:func:`seasim.design.laws.force_law`: ``controller``
  ``"hinf"`` with ``weights``, or the paper's ``"pid"``), held over the period;
- ``action_mode="motor"``: no force law; a is the motor command F_m = a * F_max (in the paper's
  voltage mode the terminal voltage a * U as a force), which the drive limits.

Observation (float32, 8): F_l [N] (spring deflection times the calibrated K_s), the motor encoder
theta [rad] and tachometer omega [rad/s], the nut position x_m [m] and velocity v_m [m/s], the drive
current [A] (last control sample) and the winding temperature [deg C] (:class:`~.thermal.WindingThermal`),
and the target r_k [N] the period that starts now should reach.

Reward: ``-((F_l(t_k+1) - r_k) / force_scale)**2``, the squared tracking error at the end of the period,
normalised; the target follows :func:`~.references.random_reference` (amplitude ``amplitude_N``),
drawn at every reset from the environment's seeded RNG. An episode lasts ``episode_s`` (truncated);
it terminates early only if the simulation diverges (``info["diverged"]`` holds the reason).

``randomize=True`` draws m_m, b_m and K_s scale factors uniform in [1 - u, 1 + u] (``uncertainty``
u = 0.5: the paper's +-50 % box, :func:`seasim.design.analysis.corner_scales`) at every reset and
rebuilds the rig with them; the controller stays the nominal design. Bad actions:
:mod:`seasim.envs.actions`.
"""

from __future__ import annotations

from typing import Any

import control
import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..controllers.drive import DriveController
from ..design.laws import force_law
from ..drive.motors import PAPER_DRIVE
from ..errors import SeasimError, check
from ..model import names as N
from ..params import PAPER_SEA
from ..rig.model import load_rig
from ..runtime import LinearController, SEAChannels
from .actions import checked_action
from .frames import RenderedEnv
from .references import random_reference
from .stepper import PolicyStepper
from .thermal import WindingThermal

__all__ = ["SEAForceEnv", "OBSERVATION"]

OBSERVATION = ("F_l_N", "theta_rad", "omega_rad_per_s", "x_m_m", "v_m_m_per_s", "current_A", "winding_C", "target_N")
"""The observation's entries, in order."""


class SEAForceEnv(RenderedEnv, gym.Env):
    """The SEA rig with the agent commanding the force reference (or the motor).

    Parameters
    ----------
    action_mode : str
        ``"force_ref"`` (the force law's reference) or ``"motor"`` (the motor command, no law).
    controller : str
        ``"hinf"`` or ``"pid"`` (``action_mode="force_ref"`` only).
    weights : str
        The H-infinity weight set (``"paper"``, ``"tuned"``, ``"robust"``).
    policy_hz : float
        Policy rate, Hz (divides ``rate_hz``).
    rate_hz : float
        Control rate, Hz.
    episode_s : float
        Episode length, s.
    amplitude_N : float
        Largest target, N.
    force_scale : float
        F_ref per unit action (force_ref mode) and the reward's normalisation, N.
    randomize : bool
        Draw the SEA's m_m, b_m, K_s in the uncertainty box at every reset.
    uncertainty : float
        Half-width of the box, as a fraction (0.5: +-50 %).
    native : str
        ``"auto"``, ``"on"`` or ``"off"``: the control loop's C callback.
    render_mode : str, optional
        ``"rgb_array"`` or None.
    width, height : int
        Frame size, pixels.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(
        self,
        action_mode: str = "force_ref",
        controller: str = "hinf",
        weights: str = "paper",
        policy_hz: float = 100.0,
        rate_hz: float = 2000.0,
        episode_s: float = 2.0,
        amplitude_N: float = 50.0,
        force_scale: float = 100.0,
        randomize: bool = False,
        uncertainty: float = 0.5,
        native: str = "auto",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
    ) -> None:
        check(action_mode in ("force_ref", "motor"), "action_mode", action_mode, "force_ref or motor")
        check(episode_s > 0, "episode_s", episode_s, "a positive number of seconds")
        check(amplitude_N > 0, "amplitude_N", amplitude_N, "a force > 0 N")
        check(force_scale > 0, "force_scale", force_scale, "a force > 0 N")
        check(0 <= uncertainty < 1, "uncertainty", uncertainty, "a fraction in [0, 1)")
        check(native in ("auto", "on", "off"), "native", native, "one of auto, on, off")
        check(render_mode in (None, "rgb_array"), "render_mode", render_mode, "None or rgb_array")
        self.action_mode, self.policy_hz, self.rate_hz = action_mode, float(policy_hz), float(rate_hz)
        self.n_steps = max(1, int(round(episode_s * policy_hz)))
        self.amplitude, self.force_scale = float(amplitude_N), float(force_scale)
        self.randomize, self.uncertainty, self.native = bool(randomize), float(uncertainty), native
        self.render_mode, self._size = render_mode, (int(width), int(height))
        self.nominal = PAPER_SEA
        self.law = force_law(controller, weights, self.rate_hz, PAPER_SEA) if action_mode == "force_ref" else None
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (len(OBSERVATION),), np.float32)
        self.scale = (1.0, 1.0, 1.0)
        self._build(self.scale)
        self._target = np.zeros(self.n_steps)
        self._t, self._done = 0, True

    # ------------------------------------------------------------------ set-up
    def _build(self, scale: tuple[float, float, float]) -> None:
        """The rig with m_m, b_m, K_s scaled by ``scale``, its controller, drive and loop."""
        p = self.nominal.scaled(*scale)
        self.params = p
        self.model = load_rig(p)
        ch = self.channels = SEAChannels.from_model(self.model)
        dt = 1.0 / self.rate_hz
        if self.law is not None:
            inner = self.law.runtime(1, ch.f_max)
            self.gain = self.force_scale
        else:  # the reference is the motor command itself
            inner = LinearController(
                control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 1.0, dt), ("F_ref",)
            )
            self.gain = float(p.f_max)
        n_samples = self.n_steps * round(self.rate_hz / self.policy_hz) + 1
        self.drive = DriveController(inner, [PAPER_DRIVE], [p], dt, ch.names, n_log=n_samples)
        self.stepper = PolicyStepper(
            self.model, self.drive, ch, self.rate_hz, self.policy_hz, self.n_steps, self.native
        )
        self.thermal = WindingThermal(self.drive)
        m = self.model
        self._adr = np.array(
            [ch.sensor_adr(m, s)[0] for s in (N.SPRING_POS, N.MOTOR_POS, N.MOTOR_VEL, N.NUT_POS, N.NUT_VEL)]
        )
        self._gain = np.array([-ch.spring_stiffness[0], 1.0, 1.0, 1.0, 1.0])
        self._frames = None

    @property
    def native_note(self) -> str:
        """Which control callback runs, and why (:attr:`seasim.runtime.ControlLoop.native_note`)."""
        return self.stepper.native_note

    # ------------------------------------------------------------------ the API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """A new episode: the rig at rest, a new target (and SEA, with ``randomize``) from the seeded RNG."""
        super().reset(seed=seed)
        rng = self.np_random
        if self.randomize:
            u = self.uncertainty
            scale = tuple(float(s) for s in 1.0 + rng.uniform(-u, u, 3))
            if self._frames is not None:
                self._frames.close()
            self._build(scale)  # type: ignore[arg-type]
            self.scale = scale  # type: ignore[assignment]
        self.stepper.reset()
        self.thermal.reset()
        self._target = random_reference(rng, self.n_steps + 1, 1.0 / self.policy_hz, self.amplitude)
        self._t, self._done = 0, False
        self._current = 0.0
        return self._obs(), {"scale": self.scale, "native": self.native_note}

    def step(self, action: object) -> tuple[np.ndarray, float, bool, bool, dict]:
        """One policy period; see the module docstring for the observation and the reward."""
        if self._done:
            raise SeasimError("step()", "after the episode ended", "reset() first")
        a, clipped = checked_action(action, self.action_space)
        target = self._target[self._t]
        k0 = self.stepper.k
        why = self.stepper.step(a * self.gain)
        k1 = self.stepper.k
        self._current = float(self.thermal.step(k0, k1, 1.0 / self.policy_hz)[0])
        self._t += 1
        obs = self._obs()
        info: dict[str, Any] = {"action_clipped": clipped, "diverged": why is not None}
        if why is not None:
            info["reason"] = why
            obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
            reward = -float(self.n_steps - self._t + 1)  # the worst error for the rest of the episode
        else:
            err = (float(obs[0]) - target) / self.force_scale
            reward = -min(err * err, 1e6)
        terminated = why is not None
        truncated = not terminated and self._t >= self.n_steps
        self._done = terminated or truncated
        return obs, reward, terminated, truncated, info

    def _obs(self) -> np.ndarray:
        s = self.stepper.data.sensordata[self._adr] * self._gain
        t = self._target[min(self._t, len(self._target) - 1)]
        return np.array([*s, self._current, self.thermal.winding_C[0], t], dtype=np.float32)
