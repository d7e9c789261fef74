"""Public URDFs (tests/data/urdf, sources and licences in each README) import, load, step and run.

Each must import with its meshes in the MJCF (mesh geoms = the URDF's mesh geoms whose files exist, counted
here from the raw XML, independently of seasim's resolver), load from the written folder, step 1 s from its
start pose unpowered without MuJoCo warnings and without gaining mechanical energy, and run exo_gait
``--model DIR`` or refuse it with a one-line reason.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
from shared import DATA_URDF as DATA
from shared import PACKAGES
from shared import PUBLIC_URDFS as CASES

from seasim.cli import main as cli_main
from seasim.urdf.importer import ImportOptions, import_urdf


def _urdf_mesh_geoms(urdf: Path) -> tuple:
    """(mesh geoms, of which with an existing file), from the raw URDF."""
    total = found = 0
    for el in ET.parse(urdf).getroot().iter("mesh"):
        fn = el.get("filename", "")
        total += 1
        if fn.startswith("package://"):
            pkg, rest = fn[len("package://") :].split("/", 1)
            path = PACKAGES[pkg] / rest if pkg in PACKAGES else None
        else:
            path = Path(fn) if Path(fn).is_absolute() else urdf.parent / fn
        found += bool(path is not None and path.is_file())
    return total, found


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = {}
    for name, (urdf, kw) in CASES.items():
        d = tmp_path_factory.mktemp(name)
        notes = []
        out[name] = (import_urdf(urdf, ImportOptions(**kw), d / "model", warn=notes.append), d / "model", notes)
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_public_urdf_imports_with_its_meshes_and_steps_1s(imported, name):
    res, folder, notes = imported[name]
    total, found = _urdf_mesh_geoms(CASES[name][0])
    assert res.urdf_mesh_geoms == total
    m = mujoco.MjModel.from_xml_path(str(folder / "scene.xml"))  # loads from the written folder
    assert res.mesh_geoms == found == int(np.sum(m.geom_type == mujoco.mjtGeom.mjGEOM_MESH))
    assert len([n for n in notes if "mesh geom" in n]) == (1 if found < total else 0)
    m.opt.enableflags = int(m.opt.enableflags) | int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    e0 = float(d.energy.sum())
    energy = []
    for _ in range(10):
        mujoco.mj_step(m, d, int(round(0.1 / m.opt.timestep)))
        energy.append(float(d.energy.sum()))
    warns = [mujoco.mjtWarning(i).name for i, w in enumerate(d.warning) if w.number]
    assert warns == [] and np.all(np.isfinite(d.qpos))
    assert max(energy) - e0 <= 1e-3 + 1e-4 * abs(e0), (e0, max(energy))


def test_the_exoskeleton_keeps_its_loop_closures(imported):
    res, folder, notes = imported["lower_limb_exo"]
    m = res.model
    connects = [
        i
        for i in range(m.neq)
        if m.eq_type[i] == mujoco.mjtEq.mjEQ_CONNECT and not mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_EQUALITY, i)
    ]
    assert len(connects) == 2  # the URDF's two parallelogram closures
    assert any("fixed_bar_link" in n for n in notes)  # its massless fixed link was merged


def test_panda_mimic_finger_is_coupled(imported):
    m = imported["panda_mimic"][0].model
    assert m.eq_type[m.equality("mimic_panda_finger_joint2").id] == mujoco.mjtEq.mjEQ_JOINT


def test_exo_gait_runs_on_the_imported_humanoid(imported, tmp_path, capsys):
    _, folder, _ = imported["simple_humanoid"]
    rc = cli_main(
        [
            "run",
            "exo_gait",
            "--model",
            str(folder),
            "--cycles",
            "1",
            "--inner",
            "pid",
            "--rtf-s",
            "0",
            "--out",
            str(tmp_path / "gait"),
        ]
    )
    assert rc == 0, capsys.readouterr().err
    assert (tmp_path / "gait" / "metrics.json").is_file()


@pytest.mark.parametrize("name", [n for n in CASES if n != "simple_humanoid"])
def test_exo_gait_says_in_one_line_why_it_cannot_run(imported, tmp_path, capsys, name):
    _, folder, _ = imported[name]
    rc = cli_main(["run", "exo_gait", "--model", str(folder), "--cycles", "1", "--out", str(tmp_path / "g")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--model" in err[0] and "missing: hip_l" in err[0], err


def test_the_tutorials_xacro_source_is_refused_or_expanded(tmp_path, capsys):
    xacro_file = DATA / "urdf_tutorial/urdf/08-macroed.urdf.xacro"
    args = ["import-urdf", str(xacro_file), "--sea", "head_swivel", "--range", "head_swivel=-45:45"]
    rc = cli_main(args + ["--out", str(tmp_path / "a")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "unexpanded xacro (<xacro:property)" in err[0] and "--xacro" in err[0]
    pytest.importorskip("xacro")
    rc = cli_main(args + ["--xacro", "--out", str(tmp_path / "b")])
    assert rc == 0 and "8 of 8 mesh geom(s)" in capsys.readouterr().out
