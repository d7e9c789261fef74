"""Parameters of one series elastic actuator (SEA), with units.

The paper (Amaral, Jardim and Siqueira, "Robust force and impedance control of
series elastic actuators", section 5) gives the lumped model of eq. 1-5:
equivalent motor mass ``m_m = 70 kg``, spring stiffness ``K_s = 78.9 kN/m`` and
damping ``b_m = 13 kN/(m/s)``, the latter being the DC motor's force/velocity line
``b_m = F_max / V_max`` (eq. 3). :class:`SEAParams` holds those numbers together
with the physical design that realises them in the MuJoCo model: a ball screw of
lead ``lead_m`` turns the rotor inertia and rotor damping into the reflected mass
and damping,

    m_m = J / c**2 + m_nut,    b_m = b_rotor / c**2,    c = lead / (2 pi).

See ``models/sea_bench/README.md`` for the numbered derivation of every value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .errors import check

__all__ = ["SEAParams", "SEA_RANGES", "PAPER_SEA", "GAIT_SEA", "SEA_PRESETS", "sea_preset"]


SEA_RANGES: dict[str, tuple[float, float, str]] = {
    # field: (lowest, highest, unit). Physical bounds, checked when an SEA is made or loaded, so that
    # an absurd value is one line (exit 2) instead of a diverged or overflowing run. Each range holds
    # the paper's SEA, the gait SEA and every sweep study's scaling of them (m, b, k times 1e-3..100,
    # seasim.sweep.studies) with room to spare.
    "m_m": (1e-3, 1e5, "kg"),  # reflected rotor mass: a gram (micro drives) to 100 t (gait SEA x 100: 34 t)
    "k_s": (1.0, 1e9, "N/m"),  # spring: a rubber band (~10 N/m) to a short steel rod (EA/L ~ 1e9 N/m)
    "b_m": (1e-3, 1e9, "N s/m"),  # eq. 3: F_max / V_max
    "f_max": (1e-3, 1e7, "N"),  # stall force: 1 mN to the largest ball screws' ~1 MN rating x 10
    "lead_m": (1e-4, 0.1, "m/rev"),  # ball-screw leads: 0.1 mm (precision) to 100 mm (catalogue max ~ 50 mm)
    "nut_mass": (1e-5, 1e4, "kg"),  # part of m_m (checked below)
    "ee_mass": (1e-4, 1e4, "kg"),
    "spring_travel": (1e-5, 10.0, "m"),
    "nut_travel": (1e-4, 100.0, "m"),
    "load_mass": (0.0, 1e5, "kg"),
    "env_stiffness": (0.0, 1e9, "N/m"),  # as k_s
    "env_damping": (0.0, 1e9, "N s/m"),
}
"""Admissible range of every :class:`SEAParams` field (inclusive; see the comments for the sources)."""


def _range_text(low: float, high: float, unit: str) -> str:
    return f"a number in [{low:g}, {high:g}] {unit}"


@dataclass(frozen=True)
class SEAParams:
    """One SEA: DC motor -> ball screw -> nut platform -> springs -> end-effector."""

    m_m: float = 70.0
    """Equivalent (reflected) motor mass at the nut, kg. Paper section 5: 70 kg."""

    k_s: float = 78.9e3
    """Combined stiffness of the spring pair, N/m. Paper section 5: 78.9 kN/m."""

    b_m: float = 13.0e3
    """Equivalent motor damping at the nut, N/(m/s). Paper section 5: 13 kN/m/s; eq. 3: F_max / V_max."""

    f_max: float = 2600.0
    """Peak (stall) linear motor force at the nut, N. Design choice; with b_m it sets V_max (eq. 3)."""

    lead_m: float = 0.003
    """Ball-screw lead (nut travel per screw revolution), m/rev. Design choice: 3 mm."""

    nut_mass: float = 0.5
    """Mass of the nut and its platform, kg (part of m_m). Design choice."""

    ee_mass: float = 0.3
    """Mass of the end-effector (far spring platform and rod), kg. Design choice."""

    spring_travel: float = 0.03
    """Admissible spring deflection either way before the springs bottom out, m."""

    nut_travel: float = 0.1
    """Admissible nut stroke either way from the centre of the screw, m."""

    load_mass: float = 5.0
    """Load mass carried by the end-effector when the load is free, kg. Not in the paper (assumption)."""

    env_stiffness: float = 0.0
    """Stiffness from the free load to ground (environment), N/m. Not in the paper; 0 = free."""

    env_damping: float = 0.0
    """Damping from the free load to ground (environment), N/(m/s). Not in the paper; 0 = none."""

    # ------------------------------------------------------------------ derived
    @property
    def v_max(self) -> float:
        """No-load linear speed of the nut, m/s: V_max = F_max / b_m (eq. 3)."""
        return self.f_max / self.b_m

    @property
    def screw_ratio(self) -> float:
        """Nut travel per rotor radian c = lead / (2 pi), m/rad."""
        return self.lead_m / (2.0 * math.pi)

    @property
    def rotor_inertia(self) -> float:
        """Rotor + screw inertia J = (m_m - m_nut) c**2, kg m**2."""
        return (self.m_m - self.nut_mass) * self.screw_ratio**2

    @property
    def rotor_damping(self) -> float:
        """Rotor viscous damping b_rotor = b_m c**2, N m s/rad (back-EMF line of the motor)."""
        return self.b_m * self.screw_ratio**2

    @property
    def torque_max(self) -> float:
        """Stall torque at the rotor, N m: F_max * c."""
        return self.f_max * self.screw_ratio

    @property
    def speed_max(self) -> float:
        """No-load rotor speed, rad/s: V_max / c."""
        return self.v_max / self.screw_ratio

    @property
    def natural_frequency(self) -> float:
        """Undamped natural frequency of eq. 5, sqrt(K_s / m_m), rad/s."""
        return math.sqrt(self.k_s / self.m_m)

    # --------------------------------------------------------------- behaviour
    def validate(self) -> "SEAParams":
        """Check every field; raise :class:`~seasim.errors.SeasimError` naming the first bad one.

        Returns ``self`` so that ``SEAParams(...).validate()`` can be chained.
        """
        for name in dataclasses.fields(self):
            value = getattr(self, name.name)
            check(
                isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value),
                f"SEAParams.{name.name}",
                value,
                "a finite number",
            )
        for name, (low, high, unit) in SEA_RANGES.items():
            value = getattr(self, name)
            check(low <= value <= high, f"SEAParams.{name}", value, _range_text(low, high, unit))
        check(
            self.nut_mass < self.m_m,
            "SEAParams.nut_mass",
            self.nut_mass,
            f"a number below m_m = {self.m_m} kg (the rotor must carry the rest of the reflected mass)",
        )
        check(self.lead_m < 0.1, "SEAParams.lead_m", self.lead_m, "a ball-screw lead below 0.1 m/rev")
        return self

    def replace(self, **changes) -> "SEAParams":
        """A validated copy with ``changes`` applied."""
        return dataclasses.replace(self, **changes).validate()

    def scaled(self, m: float = 1.0, b: float = 1.0, k: float = 1.0) -> "SEAParams":
        """A copy with m_m, b_m and K_s multiplied by ``m``, ``b`` and ``k`` (uncertainty studies).

        The nut mass keeps its share of m_m so that the rotor inertia stays positive.
        """
        return self.replace(m_m=self.m_m * m, b_m=self.b_m * b, k_s=self.k_s * k, nut_mass=self.nut_mass * m)

    def to_dict(self) -> dict:
        """Plain dict of the fields (for JSON files and reports)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "SEAParams":
        """Inverse of :meth:`to_dict`; unknown keys raise our error naming them."""
        known = {f.name for f in dataclasses.fields(cls)}
        for key in data:
            check(key in known, f"SEAParams.{key}", data[key], "one of " + ", ".join(sorted(known)))
        return cls(**data).validate()


PAPER_SEA = SEAParams().validate()
"""The paper's SEA (section 5) with seasim's physical design."""


GAIT_SEA = SEAParams(m_m=336.41, k_s=800.0e3, b_m=92211.9, f_max=30013.4, lead_m=0.004).validate()
"""A gait SEA (docs/drive.md), produced by ``seasim size --sea paper`` (the smallest change that makes
the paper's SEA feasible for the default gait, every margin >= 1.1): a maxon RE 65 48 V (353297) on a
4 mm ball screw, the EPOS 70/10 at its 70 V supply (63 V at the terminals,
``seasim.drive.presets.GAIT_DRIVE``) and an 800 kN/m spring (natural frequency 48.8 rad/s, above the
gait's 39.3 rad/s force bandwidth). Voltage mode: F_max = F_stall = 30.0 kN at 63 V (the drive's 25 A
limit caps the force at 4347 N), b_m = b_el + b_v / c^2 = 92.0 + 0.17 kN s/m, V_max = 0.33 m/s,
m_m = 1361.4 gcm^2 x (2 pi / 4 mm)^2 + 0.5 kg nut = 336.4 kg."""

SEA_PRESETS = {"paper": PAPER_SEA, "gait": GAIT_SEA}
"""The shipped SEA presets (``--sea paper|gait``)."""


def sea_preset(name: str) -> SEAParams:
    """The preset ``name`` of :data:`SEA_PRESETS`."""
    check(name in SEA_PRESETS, "--sea", name, "one of " + ", ".join(SEA_PRESETS))
    return SEA_PRESETS[name]
