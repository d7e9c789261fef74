"""Divergence: diagnosis (time, SEA, quantity, last good state), energy bound, partial traces kept by the runner."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from shared import NaNAfter, nan_run_force

from seasim.controllers.pid import PIDController
from seasim.errors import SimulationDiverged
from seasim.params import PAPER_SEA
from seasim.rig.model import load_rig
from seasim.runtime import SEAChannels, simulate
from seasim.runtime.divergence import _sea_of_joint


@pytest.fixture(autouse=True)
def _cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working folder


def test_diagnosis_names_time_sea_quantity_and_last_good_state():
    m = load_rig()
    with pytest.raises(SimulationDiverged) as info:
        simulate(m, NaNAfter(1, 1e-3, 2600.0), 1.0, 1000.0, {"F_ref": np.ones(1000)})
    e = info.value
    assert e.sea == "sea" and e.quantity == "mujoco warning mjWARN_BADCTRL" and "'motor'" in str(e)
    assert 0.2 <= e.time <= 0.3 and e.last_good_time < e.time and e.time - e.last_good_time <= 0.05 + 1e-9
    d = mujoco.MjData(m)
    mujoco.mj_setState(m, d, e.last_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    assert d.time == pytest.approx(e.last_good_time) and np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
    tr = e.trace
    assert not tr.complete and tr.meta["diverged"]["sea"] == "sea" and tr.meta["diverged"]["quantity"] == e.quantity
    assert e.diagnosis()["last_good_time_s"] == e.last_good_time


def test_energy_bound_stops_a_run_that_gains_more_than_the_sources_supply():
    m = load_rig()
    ref = {"F_ref": np.full(400, 2000.0)}
    # the spring ends up storing 0.5 F^2 / K_s = 25 J: more than a 1 W "source" gives in 0.2 s
    with pytest.raises(SimulationDiverged) as info:
        simulate(m, PIDController(1, 5e-4, 2600.0), 0.2, 2000.0, ref, max_power_W=1.0)
    assert info.value.quantity == "mechanical energy" and info.value.sea == "sea"
    # the physical bound, F_max V_max, lets the same run through
    tr = simulate(m, PIDController(1, 5e-4, 2600.0), 0.2, 2000.0, ref, max_power_W=PAPER_SEA.f_max * PAPER_SEA.v_max)
    assert tr.complete


def test_exo_joints_map_to_their_sea():
    from seasim.exo import load_exo

    model, exo = load_exo(person=True)
    ch = SEAChannels.from_model(model, exo.names, exo.prefixes)
    for name, prefix in zip(exo.names, exo.prefixes):
        j = model.joint(prefix + "spring").id
        assert _sea_of_joint(model, ch, j) == name
    human = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "human_knee_l")
    assert _sea_of_joint(model, ch, human) is None
    bench = load_rig()
    assert _sea_of_joint(bench, SEAChannels.from_model(bench), bench.joint("spring").id) == "sea"


def test_scenario_keeps_the_partial_trace_and_exits_3(tmp_path, monkeypatch, capsys):
    import seasim.scenarios.force_disturbance as fd
    from seasim.scenarios import main
    from seasim.trace import load_trace

    out = tmp_path / "out"
    out.mkdir()
    (out / "metrics.json").write_text('{"earlier": true}')
    monkeypatch.setattr(fd, "run_force", nan_run_force)
    rc = main("force_disturbance", ["--out", str(out), "--duration", "0.5"])
    err = capsys.readouterr().err
    assert rc == 3 and "diverged" in err and "SEA sea" in err and "Traceback" not in err
    assert json.loads((out / "metrics.json").read_text()) == {"earlier": True}  # earlier output intact
    tr = load_trace(out / "force_disturbance_incomplete.npz")
    assert not tr.complete and 0.1 <= tr.t[-1] < 0.2
    info = json.loads((out / "incomplete.json").read_text())
    assert info["complete"] is False and info["sea"] == "sea" and info["quantity"].startswith("mujoco warning")


def test_ctrl_c_keeps_the_partial_trace_and_exits_130(tmp_path, monkeypatch, capsys):
    import seasim.scenarios.force_disturbance as fd
    from seasim.rig.force_run import run_force
    from seasim.scenarios import main
    from seasim.trace import load_trace

    class CtrlC:
        period_s = 0.05

        def __call__(self, model, data, loop):
            if data.time >= 0.2:
                raise KeyboardInterrupt

    def interrupted(law, p, F_ref, w=None, observers=(), **kw):
        return run_force(law, p, F_ref, w, observers=[CtrlC()], **kw)

    out = tmp_path / "out"
    monkeypatch.setattr(fd, "run_force", interrupted)
    rc = main("force_disturbance", ["--out", str(out), "--duration", "1"])
    assert rc == 130 and "interrupted" in capsys.readouterr().err
    tr = load_trace(out / "force_disturbance_incomplete.npz")
    assert not tr.complete and tr.meta["stop_reason"] == "interrupted" and tr.t[-1] < 0.25
    assert json.loads((out / "incomplete.json").read_text())["stop_reason"] == "interrupted"
