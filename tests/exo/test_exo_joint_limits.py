"""End-stop metrics (seasim.exo.checks.joint_limits) on a tiny model whose stop torque is known, and on the exo."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.exo.checks.joint_limits import LimitRecorder

ARM = """<mujoco><compiler angle="radian"/><option gravity="0 0 0" timestep="1e-3"/>
  <worldbody><body name="arm"><joint name="elbow" type="hinge" axis="0 1 0" range="0 1" limited="true"/>
    <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
    <body name="carriage" pos="0.3 0 0"><joint name="slider" type="slide" axis="1 0 0" range="-0.01 0.01"
      limited="true"/><geom type="box" size="0.01 0.01 0.01" mass="0.5"/></body></body></worldbody>
  <actuator><motor name="tau" joint="elbow"/><motor name="push" joint="slider"/></actuator></mujoco>"""


def _run(q0, qd0, tau, push=0.0, seconds=1.0, s0=0.0):
    """Torque ``tau`` (N m) and push (N) ramped up over the first half (quasi-static), then held."""
    m = mujoco.MjModel.from_xml_string(ARM)
    d = mujoco.MjData(m)
    d.qpos[0], d.qvel[0], d.qpos[1] = q0, qd0, s0
    rec = LimitRecorder(m)
    token = object()
    n = int(round(seconds / m.opt.timestep))
    for k in range(n):
        d.ctrl[:] = min(1.0, 2.0 * (k + 1) / n) * np.array([tau, push])
        mujoco.mj_step(m, d)
        rec(m, d, token)
    return rec.metrics(), d


def test_a_constant_torque_on_the_stop_is_the_stop_torque():
    met, d = _run(0.0, 0.0, -5.0, push=3.0, s0=0.01)  # both resting on a stop
    assert met["joint_limit_peak_torque_Nm"]["elbow"] == pytest.approx(5.0, rel=1e-3)
    assert met["joint_limit_time_pct"]["elbow"] > 99.0
    assert met["joint_limit_end"]["elbow"] == "lower"
    # the slide's stop: the push (N), the upper end
    # the soft stop's impedance changes over the solimp width (1 mm) while the push ramps: 0.15 % overshoot
    assert met["slide_limit_peak_force_N"]["slider"] == pytest.approx(3.0, rel=1e-2)
    assert met["slide_limit_end"]["slider"] == "upper"
    assert met["limit_samples"] == 1000


def test_no_stop_reached_gives_zero():
    met, d = _run(0.5, 0.0, 0.0)
    assert 0.1 < d.qpos[0] < 0.9
    assert met["joint_limit_peak_torque_Nm"]["elbow"] == 0.0
    assert met["joint_limit_time_pct"]["elbow"] == 0.0
    assert met["joint_limit_end"]["elbow"] == "none"


def test_an_impact_is_a_peak_for_part_of_the_time():
    met, d = _run(0.5, -3.0, 0.0, seconds=0.5)  # swings into the lower stop and bounces off
    assert met["joint_limit_end"]["elbow"] == "lower"
    assert met["joint_limit_peak_torque_Nm"]["elbow"] > 1.0
    assert 0.0 < met["joint_limit_time_pct"]["elbow"] < 50.0
