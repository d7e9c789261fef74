"""Human segment parameters from Winter's anthropometric table, scalable by mass and height.

Source (the only one used): D. A. Winter, *Biomechanics and Motor Control of Human Movement*,
4th ed., Wiley, 2009, table 4.1 (segment mass / total body mass, centre of mass / segment
length from the proximal end, radius of gyration about the centre of mass / segment length,
after Dempster 1955) and figure 4.1 (segment lengths as fractions of body height H).

=========  ===========  ===========  =============  ======================
segment    mass / M     length / H   COM / length   radius of gyration / L
=========  ===========  ===========  =============  ======================
thigh      0.100        0.245        0.433          0.323
leg        0.0465       0.246        0.433          0.302
foot       0.0145       0.152 (*)    0.50           0.475
pelvis     0.142        --           --             --
=========  ===========  ===========  =============  ======================

(*) foot length; the ankle height is 0.039 H and the foot width 0.055 H (figure 4.1).
The moments about the two axes that the sagittal-plane model never turns about are a
seasim assumption (longitudinal radius of gyration 0.1 L); see models/exo/README.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...errors import check

__all__ = ["WINTER_2009", "Segment", "Anthropometry", "DEFAULT_PERSON"]

WINTER_2009 = {
    # name: (mass fraction, length / H, COM / L from proximal, radius of gyration / L about COM)
    "thigh": (0.100, 0.245, 0.433, 0.323),
    "leg": (0.0465, 0.246, 0.433, 0.302),
    "foot": (0.0145, 0.152, 0.50, 0.475),
    "pelvis": (0.142, None, None, None),
}
"""Winter (2009), table 4.1 and figure 4.1, as quoted in the module docstring."""

ANKLE_HEIGHT = 0.039
FOOT_WIDTH = 0.055


@dataclass(frozen=True)
class Segment:
    """One human segment (derived, not a user input)."""

    name: str
    """Winter's segment name."""
    mass: float
    """Mass, kg."""
    length: float
    """Segment length, m."""
    com: float
    """Distance of the COM from the proximal joint along the segment, m."""
    inertia: tuple
    """Principal moments about the COM (transverse, sagittal axis, longitudinal), kg m^2."""


@dataclass(frozen=True)
class Anthropometry:
    """A person, scaled from Winter (2009) by total mass and height."""

    mass: float = 75.0
    """Total body mass M, kg (default adult: 75 kg)."""
    height: float = 1.75
    """Body height H, m (default adult: 1.75 m)."""

    def validate(self) -> "Anthropometry":
        check(
            isinstance(self.mass, (int, float)) and 30.0 <= self.mass <= 200.0,
            "Anthropometry.mass",
            self.mass,
            "a body mass in [30, 200] kg",
        )
        check(
            isinstance(self.height, (int, float)) and 1.2 <= self.height <= 2.2,
            "Anthropometry.height",
            self.height,
            "a body height in [1.2, 2.2] m",
        )
        return self

    def segment(self, name: str) -> Segment:
        """Mass, length, COM and inertia of ``thigh``, ``leg`` or ``foot``."""
        check(name in ("thigh", "leg", "foot"), "segment", name, "thigh, leg or foot")
        self.validate()
        mf, lf, cf, rg = WINTER_2009[name]
        m, L = mf * self.mass, lf * self.height
        i_sag = m * (rg * L) ** 2
        i_long = m * (0.1 * L) ** 2
        return Segment(name, m, L, cf * L, (i_sag, i_sag, i_long))

    @property
    def pelvis_mass(self) -> float:
        """Pelvis mass (0.142 M), kg."""
        return WINTER_2009["pelvis"][0] * self.mass

    @property
    def ankle_height(self) -> float:
        """Ankle joint height above the sole, m (0.039 H)."""
        return ANKLE_HEIGHT * self.height

    @property
    def foot_width(self) -> float:
        """Foot width, m (0.055 H)."""
        return FOOT_WIDTH * self.height

    @property
    def leg_length(self) -> float:
        """Hip joint to sole with straight legs, m."""
        return self.segment("thigh").length + self.segment("leg").length + self.ankle_height


DEFAULT_PERSON = Anthropometry()
"""The default adult: 75 kg, 1.75 m."""

assert math.isclose(DEFAULT_PERSON.segment("thigh").length, 0.42875)
