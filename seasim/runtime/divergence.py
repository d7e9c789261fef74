"""Divergence diagnosis: which quantity of which SEA went wrong, and the mechanical energy bound."""

from __future__ import annotations

import mujoco
import numpy as np

from .channels import SEAChannels

__all__ = ["diagnose", "mechanical_energy"]


_DOF_WARNINGS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC")
_ACTUATOR_WARNINGS = ("mjWARN_BADCTRL",)


def _sea_of_joint(m: mujoco.MjModel, channels: SEAChannels | None, joint: int) -> str | None:
    """The SEA whose joint ``joint`` is (by the SEA's name prefix), or None."""
    if channels is None or joint < 0:
        return None
    name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, int(joint)) or ""
    best = None
    for sea, prefix in zip(channels.names, channels.prefixes):
        if prefix and name.startswith(prefix) and (best is None or len(prefix) > len(best[1])):
            best = (sea, prefix)
    if best is not None:
        return best[0]
    if "" in channels.prefixes and not any(p and name.startswith(p) for p in channels.prefixes):
        # the bench: one SEA with unprefixed names owns every joint
        return channels.names[channels.prefixes.index("")] if len(channels.names) == 1 else None
    return None


def _sea_of_actuator(m: mujoco.MjModel, channels: SEAChannels | None, actuator: int) -> str | None:
    if channels is None:
        return None
    for i, sea in enumerate(channels.names):
        if actuator in (int(channels.motor_ids[i]), int(channels.disturbance_ids[i])):
            return sea
    if 0 <= actuator < m.nu:
        return _sea_of_joint(m, channels, int(m.actuator_trnid[actuator, 0]))
    return None


def diagnose(
    m: mujoco.MjModel, d: mujoco.MjData, channels: SEAChannels | None = None
) -> tuple[str, str, str | None] | None:
    """A diagnosis ``(message, quantity, sea)`` if the state is not finite or MuJoCo warned, else None.

    ``sea`` is the SEA the offending dof, joint or actuator belongs to (found through the name
    prefixes of ``channels``), None when it belongs to none (a person's joint) or is unknown.
    """
    # fast path: one array read of the counters; the per-warning objects only when one is set
    warned = d.warning.number.any()
    for i, w in enumerate(d.warning if warned else ()):
        if w.number:
            name = mujoco.mjtWarning(i).name
            sea, where = None, ""
            if name in _DOF_WARNINGS and 0 <= w.lastinfo < m.nv:
                j = int(m.dof_jntid[w.lastinfo])
                sea = _sea_of_joint(m, channels, j)
                where = f", dof {w.lastinfo} = joint {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)!r}"
            elif name in _ACTUATOR_WARNINGS and 0 <= w.lastinfo < m.nu:
                sea = _sea_of_actuator(m, channels, int(w.lastinfo))
                where = f", actuator {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, int(w.lastinfo))!r}"
            return (
                f"MuJoCo warning {name} (count {w.number}, info {w.lastinfo}{where})",
                f"mujoco warning {name}",
                sea,
            )
    for name in ("qpos", "qvel", "qacc"):
        arr = getattr(d, name)
        if not np.isfinite(arr).all():
            j = int(np.flatnonzero(~np.isfinite(arr))[0])
            if name == "qpos":
                joint = next((k for k in range(m.njnt - 1, -1, -1) if m.jnt_qposadr[k] <= j), -1)
            else:
                joint = int(m.dof_jntid[j])
            label = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, joint) if joint >= 0 else None
            return (f"{name}[{j}] (joint {label!r}) is {arr[j]}", f"{name}[{j}]", _sea_of_joint(m, channels, joint))
    return None


def mechanical_energy(m: mujoco.MjModel, d: mujoco.MjData) -> float:
    """Potential (gravity and joint springs) plus kinetic energy of ``d``, J.

    Computed with ``mj_energyPos`` and ``mj_energyVel`` on demand, so the model needs no
    ``energy`` flag and the physics steps pay nothing for it. The kinetic term uses the mass
    matrix of the last ``mj_forward`` (the start of the last step): exact enough for a bound.
    """
    mujoco.mj_energyPos(m, d)
    mujoco.mj_energyVel(m, d)
    return float(d.energy[0] + d.energy[1])
