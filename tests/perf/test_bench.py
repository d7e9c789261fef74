"""``seasim bench``, and the fast paths of the control loop against the plain ones.

No timing assertions: the speed targets are checked by ``seasim bench`` on a quiet machine.
"""

import json

import mujoco
import numpy as np
import pytest

import seasim  # noqa: F401  (first: it picks MUJOCO_GL before mujoco is imported)
from seasim.controllers.pid import PIDController, pid_runtime_ss
from seasim.perf import KEYS, TARGETS
from seasim.rig.model import RigOptions, load_rig
from seasim.runtime import ControlLoop, LinearController, SEAChannels, simulate


def test_bench_json_quick_prints_every_key(cli):
    r = cli("bench", "--json", "--quick")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    for key in KEYS:
        assert key in report
        value = report[key]
        # a figure, or null with a note saying why
        assert (isinstance(value, float) and np.isfinite(value) and value > 0) or (
            value is None and any(key.split("_")[0] in note for note in report["notes"])
        ), (key, value)
    for key in (
        "bench_step_us",
        "bench_step_ctrl_us",
        "bench_overhead_ratio",
        "ctrl_update_us_1",
        "sweep_runs_per_s_1",
        "sweep_runs_per_s_2",
        "sweep_efficiency_2",
    ):
        assert report[key] is not None, key  # these need nothing seasim lacks
    assert set(report["targets"]) == set(TARGETS)
    assert report["quick"] is True
    # the bench measured the H-infinity law, not a stand-in
    assert any(n.startswith("bench:") and "H-infinity" in n for n in report["notes"]), report["notes"]


def test_bench_fails_loudly_when_the_design_fails(monkeypatch):
    """A failing H-infinity design stops the benchmark; it never times the PID in its place."""
    import seasim.design.laws
    from seasim.errors import SeasimError
    from seasim.perf import run_benchmark

    def broken(*args, **kwargs):
        raise SeasimError("weights", "paper", "weights the synthesis can meet (test: design made to fail)")

    monkeypatch.setattr(seasim.design.laws, "force_law", broken)
    with pytest.raises(SeasimError, match="design made to fail"):
        run_benchmark(quick=True)


class GenericPID(PIDController):
    """The PID through the loop's generic path (a subclass that redefines update)."""

    def update(self, v, out):
        super().update(v, out)


class GenericLinear(LinearController):
    def update(self, v, out):
        super().update(v, out)


def _always_on(m, controller, n_steps, rate, refs, delay=1, n_log=None, forward=False):
    """The reference semantics: the callback installed for every mj_step, one step at a time."""
    d = mujoco.MjData(m)
    sps = round(1 / (rate * m.opt.timestep))
    loop = ControlLoop(
        m,
        d,
        controller,
        SEAChannels.from_model(m),
        rate,
        refs,
        delay_samples=delay,
        n_log=n_steps // sps if n_log is None else n_log,
    )
    with loop:
        for _ in range(n_steps):
            if forward:
                mujoco.mj_forward(m, d)  # a renderer: never advances the controller
            mujoco.mj_step(m, d)
    return loop, d


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4"])
@pytest.mark.parametrize("delay", [0, 1])
def test_decimated_stepping_equals_the_callback_on_every_step(integrator, delay):
    m = load_rig(opts=RigOptions(integrator=integrator))
    rate, n = 2000.0, 600
    ref = {"F_ref": np.concatenate([np.zeros(20), np.full(100, 300.0)])}  # saturates the motor
    a = simulate(m, PIDController(1, 1 / rate, 2600.0), n * m.opt.timestep, rate, ref, delay_samples=delay)
    loop, _ = _always_on(m, PIDController(1, 1 / rate, 2600.0), n, rate, ref, delay)
    b = loop.trace()
    assert len(a) == len(b) == n // 5
    for name in b.columns:
        assert a[name].tobytes() == b[name].tobytes(), name
    assert np.abs(a["sea/F_m_cmd_N"]).max() > 2600 and np.abs(a["sea/F_m_N"]).max() == 2600


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4"])
def test_fused_controllers_equal_the_generic_path(integrator):
    m = load_rig(opts=RigOptions(integrator=integrator))
    rate = 2000.0
    ref = {"F_ref": np.concatenate([np.zeros(10), np.full(300, 300.0), np.full(300, -20.0)])}
    pairs = [
        (PIDController(1, 1 / rate, 2600.0), GenericPID(1, 1 / rate, 2600.0)),
        (
            LinearController(pid_runtime_ss(dt=1 / rate), ("F_ref", "F_l")),
            GenericLinear(pid_runtime_ss(dt=1 / rate), ("F_ref", "F_l")),
        ),
    ]
    for fused, generic in pairs:
        assert fused.linear_core() is not None and generic.linear_core() is None
        a = simulate(m, fused, 0.3, rate, ref, log_states=True)
        b = simulate(m, generic, 0.3, rate, ref, log_states=True)
        assert a.columns.keys() == b.columns.keys()
        for name in a.columns:
            np.testing.assert_allclose(
                a[name], b[name], rtol=1e-9, atol=1e-9 * max(1.0, np.abs(b[name]).max()), err_msg=name
            )
        # the controller object holds the loop's final state
        np.testing.assert_allclose(fused.x, generic.x, rtol=1e-9, atol=1e-6)


def test_runs_past_the_log_keep_controlling():
    m = load_rig()
    rate = 2000.0
    ref = {"F_ref": np.full(400, 10.0)}
    for make in (lambda: PIDController(1, 1 / rate, 2600.0), lambda: GenericPID(1, 1 / rate, 2600.0)):
        full, d_full = _always_on(m, make(), 2000, rate, ref, n_log=400)
        short, d_short = _always_on(m, make(), 2000, rate, ref, n_log=7)
        assert full.updates == short.updates == 400
        np.testing.assert_allclose(d_short.qpos, d_full.qpos, rtol=1e-9, atol=1e-12)
        assert len(short.trace()) == 7
        np.testing.assert_array_equal(short.trace()["sea/F_l_N"], full.trace()["sea/F_l_N"][:7])


def test_renderer_forward_calls_and_other_data_never_advance_the_loop():
    m = load_rig()
    rate = 2000.0
    ref = {"F_ref": np.full(200, 10.0)}
    plain, _ = _always_on(m, PIDController(1, 1 / rate, 2600.0), 1000, rate, ref)
    d = mujoco.MjData(m)
    other = mujoco.MjData(m)
    loop = ControlLoop(m, d, PIDController(1, 1 / rate, 2600.0), SEAChannels.from_model(m), rate, ref, n_log=200)
    with loop:
        for _ in range(20):
            loop.step(50)
            for _ in range(2):
                mujoco.mj_forward(m, d)
            mujoco.mj_step(m, other, 3)  # another simulation in the same process
    # the forward calls at t = 0.1 s are the first callback at sample 200 (the committed state),
    # which the next mj_step would otherwise have run: one more update, the same 200 before it
    assert plain.updates == 200 and loop.updates == 201
    for name in plain.trace().columns:
        assert loop.trace()[name].tobytes() == plain.trace()[name].tobytes(), name
    assert not np.any(other.ctrl)


def test_six_sea_loop_updates_every_sea_in_one_step():
    exo = pytest.importorskip("seasim.exo")
    try:
        m, model = exo.load_exo(person=False)
    except Exception as exc:  # the exo is built by another part of seasim
        pytest.skip(f"exo model not available: {exc}")
    ch = SEAChannels.from_model(m, names=model.names, prefixes=model.prefixes)
    rate = 2000.0
    refs = {"F_ref": np.tile(np.linspace(5, 30, ch.n), (100, 1))}
    fused = simulate(m, PIDController(ch.n, 1 / rate, ch.f_max), 0.05, rate, refs, channels=ch)
    generic = simulate(m, GenericPID(ch.n, 1 / rate, ch.f_max), 0.05, rate, refs, channels=ch)
    for name in generic.columns:
        np.testing.assert_allclose(
            fused[name], generic[name], rtol=1e-9, atol=1e-9 * max(1.0, np.abs(generic[name]).max()), err_msg=name
        )
    assert len({round(fused[f"{s}/F_ref_N"][-1], 6) for s in ch.names}) == ch.n
