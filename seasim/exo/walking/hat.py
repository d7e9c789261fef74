"""The head-arms-trunk (HAT) of the person, from the same source as the legs (Winter 2009).

D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Wiley, 2009,
table 4.1, row "HAT" (head, arms and trunk; segment from the greater trochanter to the
glenohumeral joint): mass 0.678 M, centre of mass 0.626 L from the proximal (greater
trochanter) end, radius of gyration about the centre of mass 0.496 L. Figure 4.1 gives the
segment ends as heights: greater trochanter 0.530 H, glenohumeral joint 0.818 H, so
L = 0.288 H (0.504 m for the default adult).

Winter's HAT includes the pelvis (0.142 M), which the exo model already carries
(``human_pelvis``, :mod:`seasim.exo.model.anthropometry`); :func:`hat_remainder` is the rest,
0.536 M (40.2 kg for 75 kg), placed so that pelvis + remainder have the HAT's mass, centre of
mass and sagittal moment of inertia. It rides rigidly on the pelvis (no spine joint: a
seasim simplification), so the trunk leans only with the pelvis pitch.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.anthropometry import Anthropometry

__all__ = ["HAT_WINTER_2009", "HATRemainder", "hat_remainder"]

HAT_WINTER_2009 = {"mass": 0.678, "com": 0.626, "gyration": 0.496, "top": 0.818, "bottom": 0.530}
"""Winter (2009) table 4.1 (HAT row) and figure 4.1 (heights / H), as quoted in the module docstring."""


@dataclass(frozen=True)
class HATRemainder:
    """Head, arms and trunk less the pelvis: one rigid body on the pelvis (derived, not an input)."""

    mass: float
    """Mass, kg."""
    com_height: float
    """Height of its centre of mass above the hip joint centres, m."""
    inertia: tuple
    """Principal moments about its centre of mass (sagittal-plane transverse, other transverse, longitudinal), kg m^2."""
    length: float
    """HAT segment length L (greater trochanter to glenohumeral joint), m."""


def hat_remainder(person: Anthropometry, pelvis_com_height: float = 0.05) -> HATRemainder:
    """The HAT of ``person`` less the pelvis already modelled with its COM ``pelvis_com_height`` [m] above the hips.

    The whole HAT has its COM 0.626 L above the greater trochanter (taken at the hip joint
    centre height) and the moment of inertia m_HAT (0.496 L)^2 about it; the remainder's COM
    and inertia follow from the parallel-axis theorem so that the pelvis (mass m_p at
    ``pelvis_com_height``, its own small inertia neglected) plus the remainder reproduce both.
    The longitudinal moment is a seasim assumption (radius of gyration 0.1 L, never exercised in
    the sagittal plane), as for the legs.
    """
    person.validate()
    w = HAT_WINTER_2009
    L = (w["top"] - w["bottom"]) * person.height
    m_hat = w["mass"] * person.mass
    m_p = person.pelvis_mass
    m_r = m_hat - m_p
    c_hat = w["com"] * L
    c_r = (m_hat * c_hat - m_p * pelvis_com_height) / m_r
    i_hat = m_hat * (w["gyration"] * L) ** 2
    i_r = i_hat - m_r * (c_r - c_hat) ** 2 - m_p * (pelvis_com_height - c_hat) ** 2
    return HATRemainder(m_r, c_r, (i_r, i_r, m_r * (0.1 * L) ** 2), L)
