"""The exo built from URDF: compiles, steps without warnings, everything named, r(q), bad URDFs."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.cli import main as cli_main
from seasim.errors import SeasimError
from seasim.exo import EXO_DIR, EXO_URDF, load_exo
from seasim.exo.model.anthropometry import Anthropometry
from seasim.exo.model.poses import pose_qpos
from seasim.exo.model.shipped import EXO_MOUNTS, EXO_SEA_NAMES
from seasim.urdf.importer import import_urdf
from seasim.urdf.mount import SEAMount
from seasim.urdf.reader import load_urdf

ARM = """<robot name="arm2">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.15 0 0"/><mass value="{m}"/>
    <inertia ixx="0.001" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="package://arm2/meshes/upper.stl"/></geometry></visual></link>
  <link name="fore"><inertial><origin xyz="0.12 0 0"/><mass value="1.0"/>
    <inertia ixx="0.001" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="2" effort="10" velocity="1"/></joint>
</robot>
"""


def _warnings(d):
    return [mujoco.mjtWarning(i).name for i, w in enumerate(d.warning) if w.number]


def _all_named(m):
    kinds = {
        "body": (m.nbody, mujoco.mjtObj.mjOBJ_BODY),
        "joint": (m.njnt, mujoco.mjtObj.mjOBJ_JOINT),
        "geom": (m.ngeom, mujoco.mjtObj.mjOBJ_GEOM),
        "site": (m.nsite, mujoco.mjtObj.mjOBJ_SITE),
        "sensor": (m.nsensor, mujoco.mjtObj.mjOBJ_SENSOR),
        "actuator": (m.nu, mujoco.mjtObj.mjOBJ_ACTUATOR),
        "equality": (m.neq, mujoco.mjtObj.mjOBJ_EQUALITY),
        "tendon": (m.ntendon, mujoco.mjtObj.mjOBJ_TENDON),
    }
    unnamed = []
    for kind, (n, obj) in kinds.items():
        for i in range(1 if kind == "body" else 0, n):  # body 0 is the world
            if not mujoco.mj_id2name(m, obj, i):
                unnamed.append((kind, i))
    return unnamed


@pytest.fixture(scope="module")
def exo_with_person():
    return load_exo(person=True)


def test_shipped_exo_builds_steps_and_names_everything(exo_with_person):
    m, exo = exo_with_person
    assert exo.names == EXO_SEA_NAMES and len(exo.names) == 6
    assert _all_named(m) == []
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 2000)
    assert _warnings(d) == []
    assert np.all(np.isfinite(d.qpos))
    # every SEA has the names the runtime looks up
    for name in exo.names:
        for suf in (
            "spring_pos",
            "spring_vel",
            "nut_pos",
            "nut_vel",
            "motor_pos",
            "motor_vel",
            "ee_pos",
            "ee_vel",
            "joint_pos",
            "joint_vel",
        ):
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{name}_{suf}") >= 0
        for act in ("motor", "disturbance"):
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{name}_{act}") >= 0


def test_committed_exo_xml_is_what_the_builder_writes(exo_with_person):
    _, exo = exo_with_person
    assert (EXO_DIR / "exo.xml").read_text() == exo.xml


def test_moment_arm_matches_mujoco_geometry_at_three_angles(exo_with_person):
    m, exo = exo_with_person
    d = mujoco.MjData(m)
    for i, mount in enumerate(EXO_MOUNTS):
        j = load_urdf(EXO_URDF).joints[mount.joint]
        for q in np.linspace(j.lower, j.upper, 5)[1:4]:
            lengths = []
            for dq in (-1e-5, 0.0, 1e-5):
                pose_qpos(m, exo, {mount.joint: q + dq}, d)
                a = d.site(mount.prefix + "proximal_pin").xpos
                b = d.site(mount.prefix + "distal_pin").xpos
                lengths.append(np.linalg.norm(b - a))
                if dq == 0.0:  # the analytic pose closes the loop: rod end on its pin
                    assert np.linalg.norm(d.site(mount.prefix + "rod_end").xpos - b) < 1e-9
            qv = np.zeros(6)
            qv[i] = q
            assert lengths[1] == pytest.approx(exo.arms.length(qv)[i], abs=1e-9)
            r_fd = (lengths[2] - lengths[0]) / 2e-5
            assert exo.arms.r(qv)[i] == pytest.approx(r_fd, rel=1e-5)
            assert 0.015 < abs(r_fd) < 0.07
    # r_into (the controller's allocation-free version) is the same function
    q = np.linspace(-0.3, 0.4, 6)
    out, w1, w2 = np.zeros(6), np.zeros(6), np.zeros(6)
    np.testing.assert_allclose(exo.arms.r_into(q, out, w1, w2), exo.arms.r(q), rtol=1e-12)


def test_anthropometry_scales_with_mass_and_height():
    a, b = Anthropometry(), Anthropometry(mass=90.0, height=1.9)
    assert a.segment("thigh").mass == pytest.approx(7.5)
    assert a.segment("leg").length == pytest.approx(0.246 * 1.75)
    assert b.segment("foot").mass == pytest.approx(0.0145 * 90)
    assert b.segment("thigh").inertia[0] > a.segment("thigh").inertia[0]
    with pytest.raises(SeasimError, match="Anthropometry.mass"):
        Anthropometry(mass=5.0).validate()


def test_other_urdf_layout_builds_and_steps(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(ARM.format(m=1.5))
    notes = []
    import_urdf(urdf, ["shoulder", "elbow"], tmp_path / "out", warn=notes.append)
    assert (tmp_path / "out" / "robot.xml").is_file() and (tmp_path / "out" / "scene.xml").is_file()
    assert len(notes) == 1 and "upper.stl" in notes[0]  # unresolved mesh -> primitive, warned
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "out" / "scene.xml"))
    assert _all_named(m) == []
    d = mujoco.MjData(m)
    d.ctrl[m.actuator("elbow_motor").id] = 100.0
    mujoco.mj_step(m, d, 3000)
    assert _warnings(d) == []
    assert abs(d.joint("elbow").qpos[0]) > 1e-4  # the SEA moves the joint


@pytest.mark.parametrize(
    "case, field",
    [
        ("missing_joint", "--sea joint"),
        ("malformed", "urdf"),
        ("zero_mass", "urdf link 'upper' mass"),
    ],
)
def test_bad_urdf_names_the_element_and_writes_nothing(tmp_path, case, field):
    urdf = tmp_path / "arm.urdf"
    joints = ["shoulder", "elbow"]
    if case == "missing_joint":
        urdf.write_text(ARM.format(m=1.5))
        joints = ["shoulder", "wrist"]
    elif case == "malformed":
        urdf.write_text(ARM.format(m=1.5)[:-30])
    else:
        urdf.write_text(ARM.format(m=0.0))
    out = tmp_path / "out"
    with pytest.raises(SeasimError) as exc:
        import_urdf(urdf, joints, out)
    assert exc.value.field == field
    if case == "missing_joint":
        assert "wrist" in str(exc.value) and "elbow" in str(exc.value)
    assert not out.exists()
    rc = cli_main(["import-urdf", str(urdf), "--sea", ",".join(joints), "--out", str(out)])
    assert rc == 2 and not out.exists()


def test_mount_errors_name_the_mount():
    kin = load_urdf(EXO_URDF)
    with pytest.raises(SeasimError, match="mount joint"):
        SEAMount("elbow_l", (0, 0, 0), (0, 0, 0)).validate(kin)
    with pytest.raises(SeasimError, match="pins"):
        SEAMount("knee_l", (-0.03, 0.07, -0.129), (-0.03, 0.0, -0.052)).validate(kin)
