"""The smallest change that makes an SEA feasible for a gait: a search over real, documented options.

Candidates (each from the current SEA and drive, changing as little as possible):

- ``lead``: the ball-screw lead (0.5 - 10 mm);
- ``supply``: the terminal voltage the EPOS 70/10 can give (0.9 x its 11-70 V supply: 25.85 - 63 V);
- ``motor``: a motor of :data:`seasim.drive.motors.MOTORS`;
- ``spring``: the spring stiffness K_s (the spring's deflection rate adds to the nut speed);
- ``moment_arm``: the mount's moment arm scaled by 1.25 - 2 (an exo geometry change, not an SEA one);

first every single change, then every pair, then ``motor + lead + supply`` with and without the
spring; the first level that has a candidate with every margin >= ``target`` wins (see
:func:`propose` for the ranking when none has). A new motor or lead changes the rotor's reflected
mass ``m_m = (J_rotor + J_screw) (2 pi / lead)**2 + m_nut`` and with it the force the motor must make
(``m_m a_m`` is part of the requirement, :func:`.requirement.sea_requirement`). Every candidate runs
behind the EPOS 70/10 (70 V supply, 10 A continuous, 25 A peak: :data:`seasim.drive.motors.EPOS_70_10`).
The current drive's mode is kept (the margins are the same in both modes; on the exo the H-infinity
force loop of a current-mode SEA, a lightly damped plant, went into a limit cycle at its force
limits, docs/drive.md).
"""

from __future__ import annotations

import dataclasses
import itertools

from ..drive.motors import MOTORS, drive_for
from .margins import assess

__all__ = ["LEADS_M", "SUPPLIES_V", "SPRINGS_N_PER_M", "ARM_SCALES", "candidate", "propose"]

LEADS_M = tuple(x * 1e-3 for x in (0.5, 0.8, 1.0, 1.1, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0))
SUPPLIES_V = (25.85, 36.0, 48.0, 63.0)
SPRINGS_N_PER_M = (78.9e3, 150e3, 200e3, 300e3, 400e3, 600e3, 800e3, 1000e3)
ARM_SCALES = (1.0, 1.25, 1.5, 2.0)


def _motor_key(drive) -> str | None:
    for key, m in MOTORS.items():
        if m.name == drive.motor:
            return key
    return None


def candidate(sea, drive, motor=None, lead=None, supply=None, spring=None):
    """``(sea, drive)`` with the given changes (None: keep)."""
    if motor is not None or lead is not None or supply is not None:
        key = motor or _motor_key(drive)
        spec = MOTORS[key] if key else None
        if spec is None:
            d = drive.replace(lead_m=lead or drive.lead_m, supply_voltage_V=supply or drive.supply_voltage_V)
        else:
            d = drive_for(
                spec,
                lead or drive.lead_m,
                supply or drive.supply_voltage_V,
                screw_inertia_kgm2=drive.screw_inertia_kgm2,
                screw_efficiency=drive.screw_efficiency,
                viscous_friction_Nms_per_rad=drive.viscous_friction_Nms_per_rad,
                mode=drive.mode,
                terminal=drive.terminal,
            )
    else:
        d = drive
    s = sea.replace(k_s=spring) if spring is not None else sea
    if d is not drive:
        s = d.sea_params(s)
    return s, d


def _scaled(demand, beta):
    return demand if beta == 1.0 else dataclasses.replace(demand, r=demand.r * beta)


def propose(demand, sea, drive, target: float = 1.1) -> dict:
    """The smallest change (see the module docstring) as a dict.

    Candidates are ranked by the number of margins below ``target`` (fewest first), then by the
    number of things changed (fewest first), then by the smallest margin among those that reach the
    target (largest first: the most headroom on what passes): when no
    candidate reaches the target everywhere (``found`` False), the proposal is the one that fails
    the fewest checks, and ``still_below_target`` names them.
    """
    opts = {
        "motor": [k for k in MOTORS if MOTORS[k].name != drive.motor],
        "lead": list(LEADS_M),
        "supply": list(SUPPLIES_V),
        "spring": list(SPRINGS_N_PER_M),
        "moment_arm": list(ARM_SCALES[1:]),
    }
    levels = [
        [(k,) for k in opts],
        list(itertools.combinations(opts, 2)),
        [("motor", "lead", "supply"), ("lead", "supply", "spring"), ("motor", "lead", "supply", "spring")],
    ]
    best = None
    for level, combos in enumerate(levels):
        for kinds in combos:
            for values in itertools.product(*(opts[k] for k in kinds)):
                ch = dict(zip(kinds, values))
                beta = ch.pop("moment_arm", 1.0)
                try:
                    s, d = candidate(sea, drive, **ch)
                except Exception:  # an invalid combination (e.g. a lead beyond the range)
                    continue
                a = assess(_scaled(demand, beta), s, d)
                worst = min(a["worst_margin"].values())
                below = sorted(m for m, v in a["worst_margin"].items() if v < target)
                passing = [v for v in a["worst_margin"].values() if v >= target]
                key = (len(below), level + 1, -(min(passing) if passing else worst))
                if best is None or key < best[0]:
                    best = (key, (worst, {**ch, **({"moment_arm_scale": beta} if beta != 1.0 else {})}, s, d, a), below)
        if best is not None and not best[2]:
            break  # a level with a feasible candidate: no need to go on
    out = _report(best[1], not best[2], target)
    out["still_below_target"] = best[2]
    return out


def _report(row, found: bool, target: float) -> dict:
    worst, change, s, d, a = row
    return {
        "found": found,
        "target_margin": target,
        "change": change,
        "worst_margin": worst,
        "margins": a["worst_margin"],
        "sea": s.to_dict(),
        "drive": {k: v for k, v in d.to_dict().items() if k != "thermal"},
        "_objects": (s, d),
    }
