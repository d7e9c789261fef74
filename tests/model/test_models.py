"""Every model loads, steps 1 s without MuJoCo warnings, names every element; committed = generated."""

import mujoco
import numpy as np
import pytest

from seasim.rig.model import MODELS_DIR, RigOptions, load_rig, rig_xml, scene_xml

BENCH_DIR = MODELS_DIR / "sea_bench"


def _step_without_warnings(m, seconds=1.0, ctrl=None):
    d = mujoco.MjData(m)
    if ctrl is not None:
        d.ctrl[:] = ctrl
    mujoco.mj_step(m, d, int(round(seconds / m.opt.timestep)))
    assert [w.number for w in d.warning] == [0] * len(d.warning)
    assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
    return d


def _unnamed(m):
    kinds = {
        "body": m.nbody,
        "joint": m.njnt,
        "geom": m.ngeom,
        "site": m.nsite,
        "sensor": m.nsensor,
        "actuator": m.nu,
        "equality": m.neq,
        "tendon": m.ntendon,
        "camera": m.ncam,
        "light": m.nlight,
    }
    missing = []
    for kind, count in kinds.items():
        for i in range(count):
            if kind == "body" and i == 0:
                continue  # the world body
            if not getattr(m, kind)(i).name:
                missing.append(f"{kind} {i}")
    return missing


@pytest.mark.parametrize("load", ["fixed", "free"])
@pytest.mark.parametrize("integrator", ["implicitfast", "Euler", "RK4"])
def test_bench_loads_and_steps(load, integrator):
    m = load_rig(opts=RigOptions(load=load, integrator=integrator))
    _step_without_warnings(m, ctrl=[50.0, 0.0, 0.0])


def test_committed_files_load_and_step():
    m = mujoco.MjModel.from_xml_path(str(BENCH_DIR / "scene.xml"))
    _step_without_warnings(m, ctrl=[50.0, 0.0, 0.0])
    mujoco.MjModel.from_xml_path(str(BENCH_DIR / "sea_bench.xml"))


def test_every_element_named():
    for load in ("fixed", "free"):
        assert _unnamed(load_rig(opts=RigOptions(load=load))) == []


def test_committed_model_is_what_the_generator_writes():
    # parameters and model can never disagree: regenerate with seasim.rig.model.write_default_models()
    assert (BENCH_DIR / "sea_bench.xml").read_text() == rig_xml()
    assert (BENCH_DIR / "scene.xml").read_text() == scene_xml()


def test_sensor_names_follow_joint_quantity():
    m = load_rig()
    names = {m.sensor(i).name for i in range(m.nsensor)}
    assert {"spring_pos", "nut_pos", "nut_vel", "motor_vel", "ee_pos", "ee_vel"} <= names


def test_fixture_holds_the_load():
    # paper x_l = 0: with the weld on, a 500 N motor force moves the end-effector by < 1 um
    d = _step_without_warnings(load_rig(), seconds=0.5, ctrl=[500.0, 0.0, 0.0])
    assert abs(d.sensor("ee_pos").data[0]) < 1e-6
    d = _step_without_warnings(load_rig(opts=RigOptions(load="free")), seconds=0.05, ctrl=[500.0, 0.0, 0.0])
    assert d.sensor("ee_pos").data[0] > 1e-4


def test_committed_exo_model_is_what_the_generator_writes():
    # regenerate with seasim.exo.write_exo_models()
    from seasim.exo import EXO_DIR, load_exo
    from seasim.urdf.scene import scene_xml as exo_scene_xml

    assert (EXO_DIR / "exo.xml").read_text() == load_exo()[1].xml
    assert (EXO_DIR / "scene.xml").read_text() == exo_scene_xml("exo.xml")


def test_seasim_models_checks_and_rewrites_the_committed_files(tmp_path, cli):
    """``seasim models --check`` passes on the repository; on a copy with one drifted file it names it, and
    ``seasim models --out`` rewrites the copy to what the generators write."""
    import shutil

    from seasim.rig.model import MODELS_DIR

    r = cli("models", "--check")
    assert r.returncode == 0, r.stdout + r.stderr
    copy = tmp_path / "models"
    shutil.copytree(MODELS_DIR, copy)
    (copy / "exo" / "scene.xml").write_text((copy / "exo" / "scene.xml").read_text().replace("0.6", "0.7", 1))
    r = cli("models", "--check", "--out", copy)
    assert r.returncode == 1 and "exo/scene.xml" in r.stdout and "sea_bench" not in r.stdout
    assert cli("models", "--out", copy).returncode == 0
    assert cli("models", "--check", "--out", copy).returncode == 0
