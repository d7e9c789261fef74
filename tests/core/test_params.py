"""SEAParams: validation, and the compiled model holds exactly the dataclass's numbers."""

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from seasim import PAPER_SEA, SEAParams, SeasimError
from seasim.rig.model import RigOptions, load_rig


def test_paper_values():
    # Paper section 5: m_m = 70 kg, K_s = 78.9 kN/m, b_m = 13 kN/m/s; eq. 3: b_m = F_max / V_max.
    p = PAPER_SEA
    assert (p.m_m, p.k_s, p.b_m) == (70.0, 78.9e3, 13.0e3)
    assert p.f_max / p.v_max == pytest.approx(p.b_m, rel=1e-12)


@pytest.mark.parametrize(
    "field, value",
    [
        ("k_s", -1.0),
        ("m_m", 0.0),
        ("lead_m", 0.0),
        ("f_max", 0.0),
        ("f_max", -5.0),
        ("b_m", float("nan")),
        ("nut_mass", 80.0),
        ("load_mass", -1.0),
        ("spring_travel", 0.0),
    ],
)
def test_bad_parameters_name_the_field(field, value):
    with pytest.raises(SeasimError) as info:
        dataclasses.replace(PAPER_SEA, **{field: value}).validate()
    assert f"SEAParams.{field}" in str(info.value)
    assert "allowed" in str(info.value)


def test_from_dict_rejects_unknown_keys():
    with pytest.raises(SeasimError, match="SEAParams.spring_k"):
        SEAParams.from_dict({"spring_k": 1.0})
    assert SEAParams.from_dict(PAPER_SEA.to_dict()) == PAPER_SEA


@pytest.mark.parametrize("p", [PAPER_SEA, PAPER_SEA.scaled(1.5, 0.5, 1.5), PAPER_SEA.scaled(0.5, 1.5, 0.5)])
def test_compiled_model_holds_the_parameters(p):
    m = load_rig(p, RigOptions())
    c = p.screw_ratio
    motor = m.joint("motor")
    nut = m.joint("nut")
    spring = m.joint("spring")
    # reflected mass = rotor inertia about the screw axis / c^2 + nut mass
    rotor_I = m.body("rotor").inertia[0] + m.dof_armature[motor.dofadr[0]]
    assert rotor_I / c**2 + m.body("nut").mass[0] == pytest.approx(p.m_m, rel=1e-12)
    assert m.dof_damping[motor.dofadr[0]] / c**2 == pytest.approx(p.b_m, rel=1e-12)
    assert m.dof_damping[nut.dofadr[0]] == 0.0
    assert m.jnt_stiffness[spring.id] == p.k_s
    assert m.eq("screw").data[1] == c  # polycoef: x_m = c theta
    assert m.actuator("motor").gear[0] == c
    assert tuple(m.actuator("motor").ctrlrange) == (-p.f_max, p.f_max)
    assert tuple(m.jnt_range[spring.id]) == (-p.spring_travel, p.spring_travel)
    assert m.body("end_effector").mass[0] == p.ee_mass
    assert m.body("load").mass[0] == p.load_mass
    assert m.tendon_stiffness[m.tendon("ee").id] == p.env_stiffness
    assert m.opt.enableflags & mujoco.mjtEnableBit.mjENBL_DIAGEXACT


def test_derived_motor_limits():
    p = PAPER_SEA
    assert p.torque_max == pytest.approx(p.f_max * p.lead_m / (2 * math.pi))
    assert p.speed_max * p.screw_ratio == pytest.approx(p.v_max)
    assert p.natural_frequency == pytest.approx(np.sqrt(78.9e3 / 70))
