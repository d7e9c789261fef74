"""Cuff interaction torque (seasim.exo.setup.cuff_torques) and exo weight compensation in exo_transparency."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.exo import load_exo
from seasim.exo.builder import pose_qpos
from seasim.exo.person_tree import CUFFS
from seasim.exo.setup import cuff_torques
from seasim.scenarios import parse_options, run_scenario


def test_cuff_torque_is_the_torque_of_the_bind_about_the_exo_joint():
    """Legs hanging under gravity, motors off: each cuff's bind puts minus that torque on the exo's joint.

    About the exo's joint, not the person's: the person's segments turn a little against the exo's (the
    strap deflects), so the person's own joint sits up to ~2 cm away (3 % difference at the left knee)."""
    m, exo = load_exo(person=True)
    d = mujoco.MjData(m)
    pose_qpos(m, exo, {"hip_l": 0.4, "knee_l": 0.6, "ankle_l": 0.1, "hip_r": -0.1, "knee_r": 0.3}, d)
    mujoco.mj_step(m, d, 3000)
    mujoco.mj_forward(m, d)
    cols = {f"sensor/{m.sensor(i).name}": np.array([d.sensor(i).data[0]]) for i in range(m.nsensor)
            if m.sensor(i).name.startswith("cuff_")}
    tq = cuff_torques(cols, exo)
    assert set(tq) == {f"{c}_{s}" for c in CUFFS for s in "lr"}
    J = np.zeros((d.nefc, m.nv))
    mujoco.mju_sparse2dense(J, d.efc_J, d.efc_J_rownnz, d.efc_J_rowadr, d.efc_J_colind) \
        if d.efc_J.size != d.nefc * m.nv else np.copyto(J, d.efc_J.reshape(d.nefc, m.nv))
    loaded = 0
    for side in "lr":
        for cuff, joint in zip(CUFFS, ("hip", "knee", "ankle")):
            eq = m.equality(f"cuff_{cuff}_{side}_bind").id
            rows = np.flatnonzero((d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (d.efc_id == eq))
            dof = m.jnt_dofadr[m.joint(f"{joint}_{side}").id]
            tau_mj = -float(J[rows, dof] @ d.efc_force[rows])       # minus the bind's generalised force on the exo joint
            # the strap's own 0.05 kg (0.5 N) is the only difference
            assert tq[f"{cuff}_{side}"][0] == pytest.approx(tau_mj, rel=0.01, abs=0.2), (cuff, side)
            loaded += abs(tau_mj) > 0.5
    assert loaded >= 3                                                # the cuffs carry load


def _transparency(tmp_path, *args):
    o = parse_options("exo_transparency", ["--out", str(tmp_path), "--cycles", "0.25", "--period", "8", "--no-drive",
                                           *args])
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
