"""Where a model's SEAs are, and what a controller may read of them (as hardware would).

:class:`SEAChannels` finds each SEA's motor and disturbance actuators, spring stiffness and force
limit by name; :data:`MEASUREMENTS` lists the hardware-visible signals and the sensor each one is
computed from.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import SeasimError, check
from ..model import names as N

__all__ = ["MEASUREMENTS", "REF_UNITS", "SEAChannels", "element_id", "element_ids", "sensor_addresses"]

MEASUREMENTS = {
    # name: (sensor suffix, gain from sensor to signal, unit)
    "F_l": (N.SPRING_POS, None, "N"),  # gain -K_s, filled per model from the calibrated spring
    "x_l": (N.EE_POS, 1.0, "m"),
    "v_l": (N.EE_VEL, 1.0, "m_per_s"),
    "x_m": (N.NUT_POS, 1.0, "m"),
    "v_m": (N.NUT_VEL, 1.0, "m_per_s"),
    "omega": (N.MOTOR_VEL, 1.0, "rad_per_s"),
}
"""Signals a controller may read, all computed from named sensors as hardware would."""

REF_UNITS = {"F_ref": "N", "x_ref": "m"}


@dataclass(frozen=True)
class SEAChannels:
    """Where one model's SEAs are: names, sensor addresses, actuators, calibration.

    Sensors and actuators of SEA ``name`` are called ``<prefix><suffix>`` with ``prefix`` =
    ``""`` for the bench and ``"<name>_"`` on the exoskeleton.
    """

    names: tuple[str, ...]
    prefixes: tuple[str, ...]
    motor_ids: np.ndarray
    disturbance_ids: np.ndarray
    spring_stiffness: np.ndarray
    f_max: np.ndarray

    @classmethod
    def from_model(
        cls,
        model: mujoco.MjModel,
        names: Sequence[str] = ("sea",),
        prefixes: Sequence[str] = ("",),
        disturbance: str = N.DISTURBANCE,
    ) -> "SEAChannels":
        """Find the SEAs; ``disturbance`` names the actuator the disturbance w drives: ``"disturbance"``
        (a force at the plant input, on the nut) or, on the bench, ``"load_force"`` (on the load)."""
        check(
            disturbance in (N.DISTURBANCE, N.LOAD_FORCE),
            "disturbance",
            disturbance,
            "'disturbance' (at the plant input) or 'load_force' (on the load)",
        )
        motors, dists, ks, fmax = [], [], [], []
        for prefix in prefixes:
            motor = element_id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + N.MOTOR)
            motors.append(motor)
            dists.append(element_id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + disturbance))
            spring = element_id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + N.SPRING_JOINT)
            ks.append(model.jnt_stiffness[spring])
            fmax.append(model.actuator_ctrlrange[motor, 1])
        return cls(tuple(names), tuple(prefixes), np.array(motors), np.array(dists), np.array(ks), np.array(fmax))

    @property
    def n(self) -> int:
        return len(self.names)

    def sensor_adr(self, model: mujoco.MjModel, suffix: str) -> np.ndarray:
        """``sensordata`` address of sensor ``<prefix><suffix>`` of each SEA."""
        return sensor_addresses(model, [p + suffix for p in self.prefixes])


def element_id(
    model: mujoco.MjModel,
    kind: mujoco.mjtObj | int,
    name: str,
    allowed: str = "an element the SEA model defines (is this an SEA model?)",
) -> int:
    """Id of the element ``name`` of type ``kind``; our error naming it when the model has none."""
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise SeasimError(mujoco.mjtObj(kind).name.removeprefix("mjOBJ_").lower(), name, allowed)
    return i


def element_ids(model: mujoco.MjModel, kind: mujoco.mjtObj | int, names: Iterable[str], allowed: str) -> np.ndarray:
    """Ids of the elements ``names`` of type ``kind`` (see :func:`element_id`)."""
    return np.array([element_id(model, kind, name, allowed) for name in names], dtype=np.intp)


def sensor_addresses(
    model: mujoco.MjModel, names: Iterable[str], allowed: str = "a sensor the model defines"
) -> np.ndarray:
    """``sensordata`` address of each (scalar) sensor in ``names`` (see :func:`element_id`)."""
    return model.sensor_adr[element_ids(model, mujoco.mjtObj.mjOBJ_SENSOR, names, allowed)].astype(np.intp)
