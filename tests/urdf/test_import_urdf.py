"""import-urdf on what real URDFs contain: one test per failure class of issue 14 (and 18's URDF items)."""

from __future__ import annotations

import json
import os

import mujoco
import numpy as np
import pytest
import trimesh

from seasim.cli import main as cli_main
from seasim.errors import SeasimError
from seasim.urdf.importer import ImportOptions, import_urdf
from seasim.urdf.mount import default_geometry
from seasim.urdf.reader import load_urdf

INERTIA = '<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/>'


def link(name, mass=1.0, inertia=0.01, body="", xyz="0 0 -0.2"):
    inert = (
        f'<inertial><origin xyz="{xyz}"/><mass value="{mass}"/>{INERTIA.format(i=inertia)}</inertial>'
        if mass is not None
        else ""
    )
    return f'<link name="{name}">{inert}{body}</link>'


def joint(name, parent, child, kind="revolute", xyz="0 0 -0.4", axis="0 1 0", limit='lower="-1" upper="1"', extra=""):
    lim = f'<limit {limit} effort="100" velocity="5"/>' if limit else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}"/><axis xyz="{axis}"/>{lim}{extra}</joint>'
    )


def box(size="0.06 0.06 0.4", xyz="0 0 -0.2", collision=True):
    g = f'<origin xyz="{xyz}"/><geometry><box size="{size}"/></geometry>'
    return f"<visual>{g}</visual>" + (f"<collision>{g}</collision>" if collision else "")


def mesh(filename, scale=None, xyz="0 0 -0.2", both=True):
    sc = f' scale="{scale}"' if scale else ""
    g = f'<origin xyz="{xyz}"/><geometry><mesh filename="{filename}"{sc}/></geometry>'
    return f"<visual>{g}</visual>" + (f"<collision>{g}</collision>" if both else "")


def leg(body_upper=None, body_lower=None, extra_links="", extra_joints="", root="pelvis", knee="", name="leg"):
    """pelvis -> hip -> thigh -> knee -> shank (0.4 m links)."""
    return (
        f'<robot name="{name}">'
        + link(root, 2.0, 0.02, box("0.2 0.2 0.1", "0 0 0"), "0 0 0")
        + link("thigh", 2.0, 0.02, body_upper if body_upper is not None else box())
        + link("shank", 1.5, 0.01, body_lower if body_lower is not None else box())
        + joint("hip", root, "thigh", xyz="0 0 -0.05")
        + joint("knee", "thigh", "shank", limit='lower="0" upper="1.5"' if not knee else knee)
        + extra_links
        + extra_joints
        + "</robot>"
    )


def write(tmp_path, text, name="robot.urdf", sub=""):
    d = tmp_path / sub if sub else tmp_path
    d.mkdir(parents=True, exist_ok=True)
    p = d / name
    p.write_text(text)
    return p


def run(tmp_path, urdf, sea=("knee",), warn=None, note=None, **kw):
    opts = ImportOptions(sea=tuple(sea), **kw)
    return import_urdf(urdf, opts, tmp_path / "out", warn=warn or (lambda m: None), note=note or (lambda m: None))


def mesh_geoms(model):
    return int(np.sum(model.geom_type == mujoco.mjtGeom.mjGEOM_MESH))


def step_unpowered(model, seconds=1.0):
    model.opt.enableflags = int(model.opt.enableflags) | int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    e0 = float(d.energy.sum())
    mujoco.mj_step(model, d, int(round(seconds / model.opt.timestep)))
    warns = [mujoco.mjtWarning(i).name for i, w in enumerate(d.warning) if w.number]
    return warns, float(d.energy.sum()) - e0


# ------------------------------------------------------------------ meshes
def _box_file(path, extents=(0.06, 0.06, 0.4), shift=0.03):
    path.parent.mkdir(parents=True, exist_ok=True)
    m = trimesh.creation.box(extents)
    m.apply_translation((shift, 0, 0))  # off-centre: mirroring is visible
    m.export(str(path))
    return path


@pytest.mark.parametrize("ext", ["stl", "obj", "dae"])
def test_meshes_reach_the_model_one_asset_per_file(tmp_path, ext):
    _box_file(tmp_path / "pkg" / "meshes" / f"thigh.{ext}")
    _box_file(tmp_path / "pkg" / "meshes" / f"shank.{ext}", (0.05, 0.05, 0.3))
    urdf = write(
        tmp_path, leg(mesh(f"../meshes/thigh.{ext}"), mesh(f"package://pkg/meshes/shank.{ext}")), sub="pkg/urdf"
    )
    res = run(tmp_path, urdf)
    assert res.urdf_mesh_geoms == 4 and res.mesh_geoms == 4 and mesh_geoms(res.model) == 4
    assert res.model.nmesh == 2  # visual + collision share one asset
    assert res.warnings == ()
    assert sorted(p.name for p in (tmp_path / "out" / "meshes").iterdir()) == ["shank.stl", "thigh.stl"]


def test_mesh_scale_and_mirroring_are_honoured(tmp_path):
    _box_file(tmp_path / "meshes" / "part.stl", (60.0, 60.0, 400.0), 30.0)  # millimetres
    urdf = write(
        tmp_path,
        leg(
            mesh("meshes/part.stl", "0.001 0.001 0.001", both=False),
            mesh("meshes/part.stl", "-0.001 0.001 0.001", both=False),
        ),
    )
    res = run(tmp_path, urdf)
    m = res.model
    assert m.nmesh == 2
    ids = [int(m.geom_dataid[m.geom(g).id]) for g in ("thigh_visual0", "shank_visual0")]
    for k, _sign in zip(ids, (1, -1)):
        v = m.mesh_vert[m.mesh_vertadr[k] : m.mesh_vertadr[k] + m.mesh_vertnum[k]]
        assert sorted(np.ptp(v, axis=0)) == pytest.approx([0.06, 0.06, 0.4], rel=1e-5)  # 400 mm -> 0.4 m
    # mirrored copy: the off-centre box sits on the other side of the geom frame
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert d.geom_xpos[m.geom("thigh_visual0").id][0] - d.xpos[m.body("thigh").id][0] == pytest.approx(0.03)
    assert d.geom_xpos[m.geom("shank_visual0").id][0] - d.xpos[m.body("shank").id][0] == pytest.approx(-0.03)


def test_missing_mesh_becomes_the_promised_box_with_one_warning(tmp_path):
    urdf = write(tmp_path, leg(mesh("package://nowhere/a.stl"), mesh("meshes/b.dae")))
    notes = []
    res = run(tmp_path, urdf, warn=notes.append)
    mesh_notes = [n for n in notes if "mesh" in n]
    assert len(mesh_notes) == 1 and "4 mesh geom(s)" in mesh_notes[0]
    m = res.model
    for g in ("thigh_visual0", "thigh_collision0", "shank_visual0"):
        gid = m.geom(g).id
        assert m.geom_type[gid] == mujoco.mjtGeom.mjGEOM_BOX
        assert m.geom_size[gid].min() > 0.005
    # the collision stand-in collides with the floor (class sole)
    assert m.geom_contype[m.geom("shank_collision0").id] == 2


@pytest.mark.parametrize("how", ["ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH", "--package-path", "above"])
def test_package_uris_resolve_through_declared_paths(tmp_path, monkeypatch, how):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    ws = tmp_path / "ws"
    if how == "AMENT_PREFIX_PATH":
        pkg = ws / "share" / "leg_description"
    else:
        pkg = ws / "src" / "leg_description"
    _box_file(pkg / "meshes" / "thigh.stl")
    (pkg / "package.xml").write_text("<package><name>leg_description</name></package>")
    robot = tmp_path / "robots" if how != "above" else ws / "src" / "leg_urdf" / "urdf"
    urdf = write(robot, leg(mesh("package://leg_description/meshes/thigh.stl")))
    kw = {}
    if how == "ROS_PACKAGE_PATH":
        monkeypatch.setenv("ROS_PACKAGE_PATH", str(ws / "src"))
    elif how == "AMENT_PREFIX_PATH":
        monkeypatch.setenv("AMENT_PREFIX_PATH", str(ws))
    elif how == "--package-path":
        kw["package_paths"] = (str(pkg),)
    res = run(tmp_path, urdf, **kw)
    assert res.mesh_geoms == 2 and res.warnings == ()


# ------------------------------------------------------------------ confinement (issue 18, class 5)
@pytest.mark.parametrize(
    "filename",
    [
        "{abs}",
        "../../../secret/part.stl",
        "package://pkg/../../secret/part.stl",
        "package://../../../secret/part.stl",
        "file://{abs}",
        "meshes/link.stl",
    ],
)
def test_mesh_paths_leaving_the_package_are_refused(tmp_path, filename):
    secret = _box_file(tmp_path / "secret" / "part.stl")
    robot = tmp_path / "a" / "pkg" / "urdf"
    robot.mkdir(parents=True)
    (robot.parent / "package.xml").write_text("<package><name>pkg</name></package>")
    (robot / "meshes").mkdir()
    os.symlink(secret, robot / "meshes" / "link.stl")  # a symlink out of the package
    urdf = write(robot, leg(mesh(filename.format(abs=secret))))
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, urdf)
    assert exc.value.field == "urdf mesh" and "--allow-outside-package" in str(exc.value)
    assert not (tmp_path / "out").exists()
    res = run(tmp_path, urdf, allow_outside_package=True)  # the explicit option reads it
    assert res.mesh_geoms == 2


# ------------------------------------------------------------------ links, names, root
def test_massless_frame_links_are_merged_and_keep_their_sites(tmp_path):
    extra = (
        link("imu", None) + link("foot_frame", 0.0, 0.0, box("0.1 0.05 0.02", "0.02 0 0")) + link("camera", 0.2, 0.0)
    )
    joints = (
        joint("imu_j", "thigh", "imu", "fixed", "0.03 0 -0.1", limit="")
        + joint("foot_j", "shank", "foot_frame", "fixed", "0 0 -0.4", limit="")
        + joint("cam_j", "foot_frame", "camera", "fixed", "0.05 0 0", limit="")
    )
    urdf = write(tmp_path, leg(extra_links=extra, extra_joints=joints))
    res = run(tmp_path, urdf)
    m = res.model
    for gone in ("imu", "foot_frame", "camera"):
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, gone) == -1
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{gone}_origin") >= 0
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    cam = d.site_xpos[m.site("camera_origin").id] - d.xpos[m.body("shank").id]
    np.testing.assert_allclose(cam, [0.05, 0, -0.4], atol=1e-9)
    assert m.body_mass[m.body("shank").id] == pytest.approx(1.7)  # the camera's 0.2 kg point mass joined
    assert m.geom_bodyid[m.geom("foot_frame_visual0").id] == m.body("shank").id


def test_world_root_and_names_mujoco_accepts(tmp_path):
    text = leg(root="base/link").replace(
        '<robot name="leg">',
        '<robot name="leg"><link name="world"/>' + joint("world_j", "world", "base/link", "fixed", "0 0 1.0", limit=""),
    )
    urdf = write(tmp_path, text.replace('name="hip"', 'name="hip/pitch joint"'))
    res = run(tmp_path, urdf, base_height=0.0)
    assert res.model.body("base/link").id == 1 and res.model.joint("hip/pitch joint").id >= 0
    assert json.loads((tmp_path / "out" / "seasim.json").read_text())["base"] == "fixed"
    floating = text.replace('type="fixed"', 'type="floating"', 1)
    res = run(tmp_path, write(tmp_path, floating, "float.urdf"), base_height=0.0)
    assert res.model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE


def test_base_height_clears_the_floor_or_fails_loudly(tmp_path):
    urdf = write(tmp_path, leg())
    res = run(tmp_path, urdf)
    d = mujoco.MjData(res.model)
    mujoco.mj_forward(res.model, d)
    from seasim.urdf.floor import lowest_point

    assert lowest_point(res.model, d)[0] == pytest.approx(0.001, abs=1e-6)  # --base-height auto: 1 mm
    with pytest.raises(SeasimError, match="starts at z = -0"):
        run(tmp_path, urdf, base_height=0.5)
    res = run(tmp_path, urdf, base="free")
    assert res.model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    warns, gain = step_unpowered(res.model, 1.0)
    assert warns == [] and gain <= 1e-3  # falls 2 cm onto the floor, no energy gain


# ------------------------------------------------------------------ ranges, mounts, SEA parameters
def test_continuous_joints_use_their_limit_or_need_a_range(tmp_path):
    free_knee = leg(knee=" ").replace('name="knee" type="revolute"', 'name="knee" type="continuous"')
    urdf = write(tmp_path, free_knee)
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, urdf)
    msg = str(exc.value)
    assert exc.value.field == "--mount auto" and "180 deg or more" in msg and "-180.0, 180.0" in msg
    assert "give --range knee=" in msg and "\n" not in msg
    res = run(tmp_path, urdf, ranges={"knee": (0.0, 85.0)})
    assert res.model.jnt_range[res.model.joint("knee").id][1] == pytest.approx(np.radians(85))
    limited = free_knee.replace("<limit   effort", '<limit lower="0" upper="1.4" effort')
    res = run(tmp_path, write(tmp_path, limited, "lim.urdf"))
    assert res.model.jnt_range[res.model.joint("knee").id][1] == pytest.approx(1.4)


def test_mount_geometry_scales_to_small_robots_and_can_be_given(tmp_path):
    small = (
        leg()
        .replace("0 0 -0.4", "0 0 -0.12")
        .replace('size="0.06 0.06 0.4"', 'size="0.03 0.03 0.12"')
        .replace('xyz="0 0 -0.2"', 'xyz="0 0 -0.06"')
    )
    urdf = write(tmp_path, small)
    kin = load_urdf(urdf)
    assert default_geometry(kin, "knee") == pytest.approx((0.24 * 0.096, 0.096, 0.0))  # 80 % of the 0.12 m thigh
    run(tmp_path, urdf, mounts={"knee": default_geometry(kin, "knee")})
    meta = json.loads((tmp_path / "out" / "seasim.json").read_text())
    A = np.array(meta["mounts"][0]["proximal"])
    assert np.linalg.norm(A - [0, 0, -0.12]) == pytest.approx(0.096, abs=1e-9)
    run(tmp_path, urdf)  # --mount auto fits the small links too
    with pytest.raises(SeasimError, match="proximal pin"):
        run(tmp_path, urdf, mounts={"knee": (0.05, 0.4, 0.0)})  # a housing pin beyond the thigh
    run(tmp_path, urdf, mounts={"knee": (0.025, 0.1, 0.02)})
    meta = json.loads((tmp_path / "out" / "seasim.json").read_text())
    assert meta["mounts"][0]["proximal"][1] == pytest.approx(0.02)


def test_sea_params_file(tmp_path):
    urdf = write(tmp_path, leg())
    f = tmp_path / "sea.toml"
    f.write_text("[sea]\nk_s = 200000.0\n[joint.knee]\nf_max = 1200.0\n")
    run(tmp_path, urdf, sea=("hip", "knee"), sea_params=str(f))
    meta = json.loads((tmp_path / "out" / "seasim.json").read_text())
    assert [m["params"]["k_s"] for m in meta["mounts"]] == [200000.0, 200000.0]
    assert [m["params"]["f_max"] for m in meta["mounts"]][1] == 1200.0
    f.write_text("[sea]\nk_s = -1.0\n")
    with pytest.raises(SeasimError, match="k_s"):
        run(tmp_path, urdf, sea_params=str(f))
    f.write_text("[sea]\nspring = 3\n")
    with pytest.raises(SeasimError, match="sea.toml: sea.spring"):
        run(tmp_path, urdf, sea_params=str(f))


# ------------------------------------------------------------------ mimic, <mujoco>, xacro
def test_mimic_joints_become_joint_equalities(tmp_path):
    extra = link("toe", 0.2, 0.001, box("0.05 0.05 0.05", "0 0 0"))
    joints = joint("toe_j", "shank", "toe", xyz="0 0 -0.4", extra='<mimic joint="knee" multiplier="0.5" offset="0.1"/>')
    res = run(tmp_path, write(tmp_path, leg(extra_links=extra, extra_joints=joints)))
    m = res.model
    e = m.equality("mimic_toe_j")
    assert m.eq_type[e.id] == mujoco.mjtEq.mjEQ_JOINT
    np.testing.assert_allclose(m.eq_data[e.id][:2], [0.1, 0.5])


def test_mujoco_block_passed_through_or_refused(tmp_path):
    block = (
        '<mujoco><compiler meshdir="../meshes/" balanceinertia="true"/>'
        '<contact><exclude body1="pelvis" body2="thigh"/></contact></mujoco>'
    )
    notes = []
    res = run(tmp_path, write(tmp_path, leg().replace("</robot>", block + "</robot>")), warn=notes.append)
    assert res.model.nexclude == 1 and any("compiler" in n for n in notes)
    bad = leg().replace("</robot>", '<mujoco><option timestep="0.1"/></mujoco></robot>')
    with pytest.raises(SeasimError, match=r"urdf <mujoco> child = '<option>'"):
        run(tmp_path, write(tmp_path, bad, "bad.urdf"))


def test_unexpanded_xacro_has_a_clear_message(tmp_path):
    text = (
        leg()
        .replace('size="0.06 0.06 0.4"', 'size="${w} 0.06 0.4"')
        .replace('<robot name="leg">', '<robot name="leg" xmlns:xacro="http://www.ros.org/wiki/xacro">')
    )
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, write(tmp_path, text, "leg.urdf.xacro"))
    assert "unexpanded xacro (${w})" in str(exc.value) and "--xacro" in str(exc.value)


# ------------------------------------------------------------------ numbers and size (issue 18, 7 and 11)
@pytest.mark.parametrize(
    "old, new, field",
    [
        ('lower="0" upper="1.5"', 'lower="0" upper="inf"', "urdf joint 'knee' <limit upper>"),
        ('<inertia ixx="0.01"', '<inertia ixx="1e308"', "urdf link 'shank' <inertia ixx>"),
        ('<mass value="1.5"/>', '<mass value="nan"/>', "urdf link 'shank' <mass value>"),
        ('xyz="0 0 -0.4"', 'xyz="0 0 -1e300"', "urdf joint 'knee' <origin xyz>"),
        ('size="0.06 0.06 0.4"', 'size="0.06 0 0.4"', "urdf link 'thigh' <box size>"),
    ],
)
def test_unphysical_numbers_are_refused_naming_the_element(tmp_path, old, new, field):
    text = leg()
    assert old in text
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, write(tmp_path, text.replace(old, new, 1)))
    assert exc.value.field == field


def test_a_thousand_links_import_and_a_too_deep_chain_is_one_line(tmp_path):
    n = 1000
    links = "".join(link(f"l{i}", 0.1, 1e-4, "", "0 0 -0.005") for i in range(n))
    chain = "".join(
        joint(f"j{i}", f"l{i}", f"l{i + 1}", xyz="0 0 -0.01", limit='lower="-0.1" upper="0.1"') for i in range(n - 1)
    )
    kin = load_urdf(write(tmp_path, f'<robot name="chain">{links}{chain}</robot>'))  # no RecursionError
    assert len(kin.joints) == n - 1
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, tmp_path / "robot.urdf", sea=("j0",))
    assert exc.value.field == "urdf chain" and "at most 480" in str(exc.value)
    # the same thousand links as a tree of 20 branches of 50 links: imports, compiles, steps
    tree = "".join(
        joint(
            f"j{i}",
            "l0" if i % 50 == 0 else f"l{i}",
            f"l{i + 1}",
            xyz="0.01 0 -0.01" if i % 50 == 0 else "0 0 -0.01",
            limit='lower="-0.1" upper="0.1"',
        )
        for i in range(n - 1)
    )
    res = run(
        tmp_path,
        write(tmp_path, f'<robot name="tree">{links}{tree}</robot>', "tree.urdf"),
        sea=("j1",),
        mounts={"j1": (0.02, 0.1, 0.0)},
    )
    assert res.model.nbody >= n


def test_cli_refusals_are_one_line_exit_2(tmp_path, capsys):
    urdf = write(tmp_path, leg())
    for args, field in (
        (["--range", "knee=a:b"], "--range knee"),
        (["--mount", "knee"], "--mount"),
        (["--base", "fixed", "--base-height", "0.3"], "--base-height"),
        (["--sea-params", str(tmp_path / "none.toml")], "--sea-params"),
    ):
        rc = cli_main(["import-urdf", str(urdf), "--sea", "knee", "--out", str(tmp_path / "o")] + args)
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and field in err[0], (args, err)
    assert not (tmp_path / "o").exists()


def test_xacro_is_expanded_when_asked_and_the_package_is_there(tmp_path):
    pytest.importorskip("xacro")
    text = (
        leg()
        .replace('size="0.06 0.06 0.4"', 'size="${w} 0.06 0.4"')
        .replace(
            '<robot name="leg">',
            '<robot name="leg" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="w" '
            'value="${0.5 * 0.12}"/>',
        )
    )
    urdf = write(tmp_path, text, "leg.urdf.xacro")
    res = run(tmp_path, urdf, xacro=True)
    assert res.model.geom_size[res.model.geom("thigh_visual0").id][0] == pytest.approx(0.03)
    assert "${" not in (tmp_path / "out" / "source.urdf").read_text()


def test_a_dot_dot_package_cannot_widen_a_declared_package_path(tmp_path, monkeypatch):
    _box_file(tmp_path / "secret" / "part.stl")
    (tmp_path / "ws").mkdir()
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))  # ws/.. would be tmp_path itself
    robot = tmp_path / "a" / "pkg" / "urdf"
    urdf = write(robot, leg(mesh("package://../secret/part.stl")))
    notes = []
    res = run(tmp_path, urdf, warn=notes.append)
    assert res.mesh_geoms == 0 and any("not found" in n for n in notes)  # not read: a stand-in box
