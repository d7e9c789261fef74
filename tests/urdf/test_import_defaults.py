"""Issue 25: the nine public URDFs with DEFAULT options (only ``--sea``, as a new user would), and the defaults.

Each either loads, starts above the floor (the lowest geom 1 mm up: ``--base-height auto``), and
steps 1 s unpowered without MuJoCo warnings or energy gain, with the pins ``--mount auto`` chose
noted; or it is one line naming the one flag that fixes it (``--range``, repeatable, with ranges the
search was run on), and the import with that flag then passes the same checks.
"""

from __future__ import annotations

import json
import re

import mujoco
import numpy as np
import pytest
from test_import_real import CASES
from test_import_urdf import box, joint, leg, link, run, write

from seasim.cli import main as cli_main
from seasim.errors import SeasimError
from seasim.urdf.floor import lowest_point
from seasim.urdf.importer import ImportOptions, import_urdf, with_ranges
from seasim.urdf.mount import SEAMount, moment_arms
from seasim.urdf.reader import load_urdf

NEEDS_RANGE = {
    "lower_limb_exo": (),
    "bolt_biped": ("FL_KFE", "FR_KFE"),  # URDF limits +-10 rad (573 deg): placeholders
    "solo12_quadruped": ("FL_KFE",),  # the same
    "double_pendulum": ("joint2",),  # continuous, no limit
    "panda_mimic": (),
    "simple_humanoid": (),
    "a1_quadruped": (),
    "trifinger": ("finger_middle_to_lower_joint",),  # +-180 deg
    "r2d2": ("head_swivel",),  # continuous, no limit
}
"""The SEA joints whose URDF range no linear SEA covers (>= 180 deg): the default import names a --range."""
_FLAG = re.compile(r"--range (\S+?)=(-?\d+):(-?\d+)")


def _steps_clean(folder) -> dict:
    m = mujoco.MjModel.from_xml_path(str(folder / "scene.xml"))
    m.opt.enableflags = int(m.opt.enableflags) | int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    low = lowest_point(m, d)[0]
    e0 = float(d.energy.sum())
    gain = 0.0
    for _ in range(10):
        mujoco.mj_step(m, d, int(round(0.1 / m.opt.timestep)))
        gain = max(gain, float(d.energy.sum()) - e0)
    warns = [mujoco.mjtWarning(i).name for i, w in enumerate(d.warning) if w.number]
    return {"low": low, "warns": warns, "finite": bool(np.all(np.isfinite(d.qpos))), "gain": gain, "e0": e0}


@pytest.mark.parametrize("name", list(CASES))
def test_public_urdf_with_default_options_imports_or_names_one_flag(tmp_path, name):
    urdf, kw = CASES[name]
    sea = tuple(kw["sea"])
    opts = ImportOptions(sea=sea)
    if NEEDS_RANGE[name]:
        with pytest.raises(SeasimError) as exc:
            import_urdf(urdf, opts, tmp_path / "m", warn=lambda m: None, note=lambda m: None)
        msg = str(exc.value)
        assert "\n" not in msg and "180 deg or more" in msg and not (tmp_path / "m").exists()
        fix = msg.split("; give ")[-1]
        flags = _FLAG.findall(fix)
        assert sorted(f[0] for f in flags) == sorted(NEEDS_RANGE[name]) and "--mount" not in fix
        opts = ImportOptions(sea=sea, ranges={j: (float(lo), float(hi)) for j, lo, hi in flags})
    notes: list = []
    res = import_urdf(urdf, opts, tmp_path / "m", warn=lambda m: None, note=notes.append)
    assert tuple(notes) == res.notes
    got = _steps_clean(tmp_path / "m")
    assert got["low"] == pytest.approx(0.001, abs=1e-6)  # --base-height auto: lowest geom 1 mm up
    assert got["warns"] == [] and got["finite"]
    assert got["gain"] <= 1e-3 + 1e-4 * abs(got["e0"])
    pins = [n for n in notes if n.startswith("--mount auto ")]
    assert [n.split()[2].rstrip(":") for n in pins] == list(sea)
    meta = json.loads((tmp_path / "m" / "seasim.json").read_text())
    kin = with_ranges(load_urdf(urdf), opts.ranges)
    mounts = [SEAMount(m["joint"], tuple(m["proximal"]), tuple(m["distal"])) for m in meta["mounts"]]
    for m in mounts:
        m.validate(kin)  # one sign, |r| > 5 mm, within the nut travel
        j = kin.joints[m.joint]
        q = np.linspace(j.lower, j.upper, 201)
        r = moment_arms(kin, [m]).r(q[:, None]).ravel()
        assert np.all(np.abs(r) >= 0.005) and (np.all(r > 0) or np.all(r < 0))


def test_auto_mount_is_deterministic_and_explicit_mounts_keep_the_scaled_rule(tmp_path):
    urdf = write(tmp_path, leg())

    def meta():
        return json.loads((tmp_path / "out" / "seasim.json").read_text())

    run(tmp_path, urdf)
    a = meta()
    run(tmp_path, urdf)
    assert a["mounts"] == meta()["mounts"]
    run(tmp_path, urdf, mounts={"knee": (0.06, 0.25, 0.0)})
    m = meta()["mounts"][0]
    assert np.linalg.norm(np.array(m["proximal"]) - [0, 0, -0.4]) == pytest.approx(0.25)
    run(tmp_path, urdf, mounts={"knee": "auto"})
    assert meta()["mounts"] == a["mounts"]


def test_no_placement_on_tiny_links_names_mount(tmp_path):
    tiny = leg(box("0.005 0.005 0.005", "0 0 -0.4"), box("0.005 0.005 0.005", "0 0 0"))
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, write(tmp_path, tiny))
    msg = str(exc.value)
    assert "no pins on links 'thigh' and 'shank'" in msg and "--mount knee=RHO,HOUSING,LATERAL" in msg


def test_mimic_on_a_fixed_joint_and_tool_tags_are_ignored_with_a_note(tmp_path):
    toe = link("toe", 0.2, 0.001, box("0.05 0.05 0.05", "0 0 0"))
    fixed = joint("toe_j", "shank", "toe", kind="fixed", limit="", extra='<mimic joint="knee"/>')
    tags = (
        '<gazebo reference="thigh"><mu1>0.5</mu1></gazebo><transmission name="t"><type>x</type></transmission>'
        '<ros2_control name="r" type="system"><hardware><plugin>x</plugin></hardware></ros2_control>'
    )
    text = leg(extra_links=toe, extra_joints=fixed).replace("</robot>", tags + "</robot>")
    res = run(tmp_path, write(tmp_path, text))
    assert any("<mimic>" in n and "toe_j -> knee" in n for n in res.warnings)
    assert any("<gazebo> x1" in n and "<ros2_control> x1" in n and "<transmission> x1" in n for n in res.warnings)
    assert not [i for i in range(res.model.neq) if (res.model.equality(i).name or "").startswith("mimic_")]


def test_base_height_auto_lifts_a_world_pose_under_the_floor_and_explicit_heights_are_kept(tmp_path):
    text = leg().replace(
        '<robot name="leg">',
        '<robot name="leg"><link name="world"/>' + joint("w", "world", "pelvis", "fixed", "0 0 0.3", limit=""),
    )
    urdf = write(tmp_path, text)
    res = run(tmp_path, urdf)  # the legs hang 0.55 m below the pelvis at 0.3 m
    d = mujoco.MjData(res.model)
    mujoco.mj_resetDataKeyframe(res.model, d, 0)
    mujoco.mj_forward(res.model, d)
    assert lowest_point(res.model, d)[0] == pytest.approx(0.001, abs=1e-6)
    assert any("under the floor: lifted" in n for n in res.warnings)
    with pytest.raises(SeasimError, match="--base-height"):
        run(tmp_path, urdf, base_height=0.0)  # explicit: kept, and refused loudly
    res = run(tmp_path, urdf, base_height=0.6)
    assert json.loads((tmp_path / "out" / "seasim.json").read_text())["base_height_m"] == 0.6


def test_cli_takes_auto_and_names_the_flag_in_one_line(tmp_path, capsys):
    urdf = write(tmp_path, leg())
    rc = cli_main(
        ["import-urdf", str(urdf), "--sea", "knee", "--mount", "auto", "--base-height", "auto"]
        + ["--out", str(tmp_path / "a")]
    )
    out = capsys.readouterr()
    assert rc == 0 and "--mount auto knee: housing pin" in out.err
    free = leg(knee=" ").replace('name="knee" type="revolute"', 'name="knee" type="continuous"')
    rc = cli_main(["import-urdf", str(write(tmp_path, free, "c.urdf")), "--sea", "knee", "--out", str(tmp_path / "b")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and _FLAG.search(err[0]), err
