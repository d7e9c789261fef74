"""Cuff interaction torque (seasim.exo.control.cuffs.cuff_torques) and exo weight compensation in exo_transparency."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.exo import load_exo
from seasim.exo.control.cuffs import cuff_torques
from seasim.exo.model.options import CuffParams
from seasim.exo.model.person import CUFFS
from seasim.exo.model.poses import pose_qpos
from seasim.scenarios import parse_options, run_scenario

WELDED = CuffParams(rot_stiffness=200.0, rot_damping=2.0)


@pytest.mark.parametrize(
    "options", [{}, {"cuff": WELDED, "knee_misalignment": (0.01, -0.005)}], ids=["pinned", "welded+misaligned"]
)
def test_cuff_torque_is_the_torque_of_the_bind_about_the_exo_joint(options):
    """Legs hanging under gravity, motors off: each cuff's bind puts minus that torque on the exo's joint.

    About the exo's joint, not the person's: the person's segments turn a little against the exo's (the
    strap deflects), so the person's own joint sits up to ~2 cm away (3 % difference at the left knee).
    Welded cuffs add their rotational spring's moment (checked to matter: > 0.5 N m at some cuff)."""
    m, exo = load_exo(person=True, **options)
    d = mujoco.MjData(m)
    pose_qpos(m, exo, {"hip_l": 0.4, "knee_l": 0.6, "ankle_l": 0.1, "hip_r": -0.1, "knee_r": 0.3}, d)
    mujoco.mj_step(m, d, 3000)
    mujoco.mj_forward(m, d)
    cols = {
        f"sensor/{m.sensor(i).name}": np.array([d.sensor(i).data[0]])
        for i in range(m.nsensor)
        if m.sensor(i).name.startswith("cuff_")
    }
    tq = cuff_torques(cols, exo)
    assert set(tq) == {f"{c}_{s}" for c in CUFFS for s in "lr"}
    J = np.zeros((d.nefc, m.nv))
    mujoco.mju_sparse2dense(
        J, d.efc_J, d.efc_J_rownnz, d.efc_J_rowadr, d.efc_J_colind
    ) if d.efc_J.size != d.nefc * m.nv else np.copyto(J, d.efc_J.reshape(d.nefc, m.nv))
    loaded = 0
    if exo.options.cuff.welded:
        moment = max(
            abs(WELDED.rot_stiffness * d.sensor(f"cuff_{c}_{sd}_ry_pos").data[0]) for c in CUFFS for sd in "lr"
        )
        assert moment > 0.5
    for side in "lr":
        for cuff, joint in zip(CUFFS, ("hip", "knee", "ankle")):
            eq = m.equality(f"cuff_{cuff}_{side}_bind").id
            rows = np.flatnonzero((d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (d.efc_id == eq))
            dof = m.jnt_dofadr[m.joint(f"{joint}_{side}").id]
            tau_mj = -float(J[rows, dof] @ d.efc_force[rows])  # minus the bind's generalised force on the exo joint
            # the strap's own 0.05 kg (0.5 N) is the only difference
            assert tq[f"{cuff}_{side}"][0] == pytest.approx(tau_mj, rel=0.01, abs=0.2), (cuff, side)
            loaded += abs(tau_mj) > 0.5
    assert loaded >= 3  # the cuffs carry load


def _transparency(tmp_path, *args):
    o = parse_options(
        "exo_transparency", ["--out", str(tmp_path), "--cycles", "0.25", "--period", "8", "--no-drive", *args]
    )
    return run_scenario("exo_transparency", o).metrics


def test_weight_compensation_takes_the_exos_weight_off_the_cuffs(tmp_path):
    """Slow motion (8 s cycle, quasi-static): in zero-force mode the cuffs carry the exo's weight unless compensated.

    Measured (0.5 cycle): all-cuff RMS 13.0 N without, 2.1 N with; at the 1.6 s gait the dynamics dominate
    (21.3 against 21.6 N), see models/exo/README.md."""
    off = _transparency(tmp_path / "off")
    on = _transparency(tmp_path / "on", "--weight-comp")
    assert off["weight_compensation"] is False and on["weight_compensation"] is True
    assert on["zero_force"]["cuff_rms_all_N"] < 0.4 * off["zero_force"]["cuff_rms_all_N"]
    assert max(on["zero_force"]["cuff_torque_rms_Nm"].values()) < max(off["zero_force"]["cuff_torque_rms_Nm"].values())
    # the unpowered run is the same in both (the compensation acts only in zero-force mode)
    assert on["unpowered"]["cuff_rms_all_N"] == pytest.approx(off["unpowered"]["cuff_rms_all_N"], rel=1e-9)


def test_knee_misalignment_shows_only_when_the_knee_flexes():
    """The person's shank cuff site against the exo's: together at q = 0, 2 |d| sin(q/2) apart at knee flexion q."""
    d_mis = (0.01, -0.005)
    m, exo = load_exo(person=True, knee_misalignment=d_mis)
    m0, exo0 = load_exo(person=True)
    for q in (0.0, 0.8):
        gaps = []
        for mm, ee in ((m, exo), (m0, exo0)):
            d = mujoco.MjData(mm)
            pose_qpos(mm, ee, {"knee_l": q}, d)
            gaps.append(np.linalg.norm(d.site("cuff_shank_l_pin").xpos - d.site("human_shank_l_cuff").xpos))
            ankle = np.linalg.norm(d.body("foot_l").xpos - d.body("human_foot_l").xpos)
            assert ankle == pytest.approx(gaps[-1], abs=1e-9)  # the ankle moves with the shank cuff
        assert gaps[1] < 1e-9  # aligned: always together
        assert gaps[0] == pytest.approx(2 * np.hypot(*d_mis) * np.sin(q / 2), abs=1e-9)


def test_knee_misalignment_loads_the_shank_cuffs_in_the_walk(tmp_path):
    """exo_transparency, the same person and gait, with and without a 10 mm knee misalignment (forward)."""
    args = ("--cycles", "0.75", "--period", "1.6", "--no-drive")
    o = parse_options("exo_transparency", ["--out", str(tmp_path / "a"), *args])
    aligned = run_scenario("exo_transparency", o).metrics
    o = parse_options("exo_transparency", ["--out", str(tmp_path / "m"), *args, "--knee-misalignment-mm", "10,0"])
    mis = run_scenario("exo_transparency", o).metrics
    assert mis["knee_misalignment_mm"] == [10.0, 0.0] and aligned["knee_misalignment_mm"] == [0.0, 0.0]
    for side in "lr":
        assert (
            mis["zero_force"]["cuff_rms_N"][f"shank_{side}"]
            > 1.1 * aligned["zero_force"]["cuff_rms_N"][f"shank_{side}"]
        )
    assert mis["same_human_motion_within_1deg"] and aligned["same_human_motion_within_1deg"]
