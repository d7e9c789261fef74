"""MyoLeg (myo-sim) inside the exo, issue 23 stage one: the composed model, the fit, the knee misalignment,
``exo_gait --person myoleg`` and the one-line error without myo-sim."""

from __future__ import annotations

import json
import sys

import mujoco
import numpy as np
import pytest

from seasim.exo.model.myoleg import MYO_INSTALL, knee_misalignment

FIT_TOL_M = 2e-3  # the exo's joint centres vs MyoLeg's, standing pose (the lateral residual of straight exo legs)


@pytest.fixture(scope="module")
def composed():
    pytest.importorskip("myo_sim")
    from seasim.exo.model.myoleg import measure_bones
    from seasim.exo.model.myoleg_build import load_myoleg_exo

    bones = measure_bones()
    model, exo = load_myoleg_exo(bones=bones)
    return model, exo, bones


def test_composed_compiles_steps_and_names(composed):
    model, exo, _ = composed
    n_muscles = int(np.sum(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE))
    assert n_muscles == 80
    for obj, n in (
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, model.njnt),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu),
        (mujoco.mjtObj.mjOBJ_EQUALITY, model.neq),
        (mujoco.mjtObj.mjOBJ_SENSOR, model.nsensor),
    ):
        unnamed = [
            i for i in range(1 if obj == mujoco.mjtObj.mjOBJ_BODY else 0, n) if not mujoco.mj_id2name(model, obj, i)
        ]
        assert not unnamed, (obj, unnamed)
    from seasim.exo.model.myoleg_build import myoleg_pose

    data = mujoco.MjData(model)
    myoleg_pose(model, exo, {}, data)
    for _ in range(int(round(1.0 / model.opt.timestep))):
        mujoco.mj_step(model, data)
    assert all(data.warning[i].number == 0 for i in range(len(data.warning)))
    assert np.all(np.isfinite(data.qpos))
    for s in "lr":  # the renamed sagittal joints and the cuff sites on MyoLeg's bones
        for j in ("hip", "knee", "ankle"):
            assert model.joint(f"human_{j}_{s}").id >= 0
        assert model.body(int(model.site(f"human_thigh_{s}_cuff").bodyid[0])).name == f"myo_femur_{s}"
        assert model.body(int(model.site(f"human_shank_{s}_cuff").bodyid[0])).name == f"myo_tibia_{s}"


def test_fitted_joint_centres_on_myoleg(composed):
    model, exo, _ = composed
    from seasim.exo.model.myoleg_build import myoleg_pose

    data = mujoco.MjData(model)
    myoleg_pose(model, exo, {}, data)
    for s in "lr":
        for exo_j, bone in (("hip", "femur"), ("knee", "tibia"), ("ankle", "talus")):
            err = np.linalg.norm(
                data.xanchor[model.joint(f"{exo_j}_{s}").id] - data.xpos[model.body(f"myo_{bone}_{s}").id]
            )
            assert err < FIT_TOL_M, (exo_j, s, err)
    # the cuffs are relaxed standing: each person site on its exo cuff pin
    for s in "lr":
        for c in ("thigh", "shank", "foot"):
            d = (
                data.site_xpos[model.site(f"cuff_{c}_{s}_pin").id]
                - data.site_xpos[model.site(f"human_{c}_{s}_cuff").id]
            )
            assert np.linalg.norm(d) < 1e-6


def _coupled_qpos(model, qpos):
    for i in range(model.neq):
        if model.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT and model.eq_obj2id[i] >= 0:
            x = qpos[model.jnt_qposadr[model.eq_obj2id[i]]]
            qpos[model.jnt_qposadr[model.eq_obj1id[i]]] = np.polyval(model.eq_data[i][:5][::-1], x)


def test_knee_misalignment_against_compiled_model(composed):
    """The knee centre's distance from the exo's knee hinge line, from the compiled composed model's
    kinematics (MuJoCo's anchors and axes), against :func:`knee_misalignment` of the standalone measurement."""
    model, exo, bones = composed
    angles = np.radians(np.arange(0.0, 71.0, 5.0))
    got = []
    data = mujoco.MjData(model)
    kid, tib = model.joint("knee_l").id, model.body("myo_tibia_l").id
    for a in angles:
        qpos = model.qpos0.copy()
        qpos[model.jnt_qposadr[kid]] = a
        qpos[model.jnt_qposadr[model.joint("human_knee_l").id]] = a
        _coupled_qpos(model, qpos)
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        r = data.xpos[tib] - data.xanchor[kid]
        axis = data.xaxis[kid]
        got.append(np.linalg.norm(r - np.dot(r, axis) * axis))
    want = knee_misalignment(bones, angles, "l")
    np.testing.assert_allclose(got, want, atol=3e-4)
    assert 2e-3 < max(want) < 2e-2  # a real misalignment, mm, not zero


def test_exo_gait_person_myoleg_writes_metrics(tmp_path):
    pytest.importorskip("myo_sim")
    from seasim.cli import main

    args = ["run", "exo_gait", "--person", "myoleg", "--cycles", "1", "--period", "0.5", "--rtf-s", "0"]
    assert main([*args, "--out", str(tmp_path)]) == 0
    m = json.loads(next(tmp_path.rglob("metrics.json")).read_text())
    assert m["person"] == "myoleg" and m["mujoco_warnings"] == []
    km = m["knee_misalignment_mm"]
    assert 0 < km["rms"] <= km["max"] < 20
    assert set(m["cuffs"]) == {f"{c}_{s}" for s in "lr" for c in ("thigh", "shank", "foot")}


def test_missing_myo_sim_one_line_exit_2(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "myo_sim", None)  # import myo_sim raises ImportError
    from seasim.cli import main

    rc = main(["run", "exo_gait", "--person", "myoleg", "--cycles", "1"])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and MYO_INSTALL in err and "myo-sim" in err
