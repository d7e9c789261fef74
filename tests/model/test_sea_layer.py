"""The model layer on tiny inline specs: an SEA on a bare body compiles, steps, is named as declared."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.model import (
    BENCH_SCENE,
    Part,
    SEAGeometry,
    add_disturbance,
    add_ee_tendon,
    add_fixture,
    add_motor,
    add_scene,
    add_screw,
    add_sea,
    add_sea_classes,
    add_sea_sensors,
    compile_spec,
    new_spec,
    scene_spec,
    spec_text,
)
from seasim.model import names as N
from seasim.params import PAPER_SEA
from seasim.runtime.channels import MEASUREMENTS

TS = 1e-4
BARE = SEAGeometry(ee_pos=(0.05, 0.0, 0.0), ee_sites=(Part(N.EE_SITE, "sea", ()),))


def _sea_spec(prefix="", fixed=True, on_body=False):
    spec = new_spec("tiny", TS, "implicitfast")
    add_sea_classes(spec, TS, hard_spring_stop=False)
    parent = spec.worldbody.add_body(name="base") if on_body else spec.worldbody
    add_sea(spec, parent, PAPER_SEA, BARE, prefix)
    add_screw(spec, PAPER_SEA, prefix)
    add_fixture(spec, fixed, prefix)
    add_ee_tendon(spec, prefix)
    add_motor(spec, PAPER_SEA, prefix)
    add_disturbance(spec, prefix)
    add_sea_sensors(spec, prefix)
    return spec


def _step(m, seconds, ctrl):
    d = mujoco.MjData(m)
    d.ctrl[:] = ctrl
    mujoco.mj_step(m, d, int(round(seconds / m.opt.timestep)))
    assert [w.number for w in d.warning] == [0] * len(d.warning)
    assert np.all(np.isfinite(d.qpos))
    return d


@pytest.mark.parametrize("on_body", [False, True])
def test_sea_on_a_bare_body_compiles_and_steps_without_warnings(on_body):
    m = compile_spec(_sea_spec(on_body=on_body), "tiny")
    assert m.njnt == 3 and m.nu == 2
    _step(m, 0.2, [50.0, 0.0])


@pytest.mark.parametrize("prefix", ["", "knee_l_"])
def test_names_resolve_through_the_declared_names(prefix):
    m = compile_spec(_sea_spec(prefix), "tiny")
    for name in (N.MOTOR_JOINT, N.NUT_JOINT, N.SPRING_JOINT):
        assert m.joint(prefix + name).id >= 0
    assert m.equality(prefix + N.SCREW).id >= 0 and m.tendon(prefix + N.EE_TENDON).id >= 0
    assert m.actuator(prefix + N.MOTOR).id >= 0 and m.actuator(prefix + N.DISTURBANCE).id >= 0
    sensors = {m.sensor(i).name for i in range(m.nsensor)}
    assert sensors == {prefix + s for s in N.SENSOR_SUFFIXES if s not in (N.JOINT_POS, N.JOINT_VEL)}
    assert {suffix for suffix, _, _ in MEASUREMENTS.values()} <= set(N.SENSOR_SUFFIXES)


def test_fixed_load_static_stiffness_is_k_s():
    # x_l = 0 (fixture on): a constant F_m settles with the spring carrying it, q_s = -F_m / K_s
    m = compile_spec(_sea_spec(), "tiny")
    f = 200.0
    d = _step(m, 1.0, [f, 0.0])
    q_s = d.sensor(N.SPRING_POS).data[0]
    np.testing.assert_allclose(-PAPER_SEA.k_s * q_s, f, rtol=2e-3)
    assert abs(d.sensor(N.EE_POS).data[0]) < 1e-6


def test_screw_couples_nut_and_rotor():
    m = compile_spec(_sea_spec(fixed=False), "tiny")
    d = _step(m, 0.05, [100.0, 0.0])
    np.testing.assert_allclose(
        d.sensor(N.NUT_POS).data[0], PAPER_SEA.screw_ratio * d.sensor(N.MOTOR_POS).data[0], atol=1e-9
    )


def test_text_reads_back_to_the_same_model():
    spec = add_scene(_sea_spec(), BENCH_SCENE, 320, 240)
    a = compile_spec(spec, "tiny")
    b = mujoco.MjModel.from_xml_string(spec_text(spec))
    for name in ("body_inertia", "jnt_stiffness", "dof_damping", "eq_data", "actuator_gear", "geom_quat"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_scene_alone_compiles():
    m = scene_spec(BENCH_SCENE, 320, 240).compile()
    assert m.ngeom == 1 and m.ncam == 2 and m.vis.global_.offwidth == 320
