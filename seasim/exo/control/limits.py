"""The exo's safety limits: the bench's safety layer (:mod:`seasim.controllers.safety`) with the exo's margins."""

from __future__ import annotations

from ...controllers.drive import DriveController
from ...controllers.safety import SafeController, SafetyLimits
from ..model.options import ExoModel

__all__ = ["EXO_SATURATION", "EXO_SPRING_MARGIN", "EXO_NUT_SPEED", "exo_safety_limits", "safety_annotate"]

EXO_SATURATION = {"saturation_s": 0.2, "saturation_duty": 0.9}
"""The exo's saturation trip: 90 % of the time saturated, averaged over 0.2 s. A gait's swing phase
saturates the knee and hip motors in bursts (up to about half the time over 50 ms at the start):
the bench's 50 % over 50 ms would stop a healthy gait."""
EXO_SPRING_MARGIN = 0.97
"""The exo's spring trip as a fraction of the spring travel: the default gait (gravity feed-forward on)
takes the right hip's spring to about 91 % of its travel, which the bench's 90 % would stop."""
EXO_NUT_SPEED = 2.0
"""The exo's nut-speed trip in units of V_max: the wearer back-drives the screws past the motor's
no-load speed in a healthy swing (about 1.3 V_max), which the bench's 1.25 V_max would stop."""


def exo_safety_limits(exo: ExoModel) -> SafetyLimits:
    """The exo's safety limits: the tightest of its SEAs sets each scalar limit (margins above)."""
    ps = [m.params for m in exo.mounts]
    return SafetyLimits(
        spring_deflection_m=EXO_SPRING_MARGIN * min(p.spring_travel for p in ps),
        nut_travel_m=0.9 * min(p.nut_travel for p in ps),
        nut_speed_m_s=EXO_NUT_SPEED * min(p.v_max for p in ps),
        f_max_N=min(p.f_max for p in ps),
        **EXO_SATURATION,
    ).validate()


def safety_annotate(ctrl, trace):
    """Log a :class:`~seasim.controllers.safety.SafeController`'s trip in ``trace``; returns the trip (None: none
    or no safety layer)."""
    while isinstance(ctrl, DriveController):
        ctrl = ctrl.inner
    if isinstance(ctrl, SafeController):
        ctrl.annotate(trace)
    return trace.meta.get("safety_trip")
