"""``seasim bench``: speed figures measured in one process and one run.

Every figure whose target is a ratio is measured as interleaved pairs (a chunk without, then a
chunk with the controller, repeated), and the ratio reported is the median of the pairs'
ratios: on a shared, noisy machine both halves of a pair see the same load, and the median
drops the pairs a burst of other work hit. Physics and controller-update times are the CPU time
of the calling thread (``time.thread_time``): the work is single-threaded and never waits, so
on an idle machine that is the wall time, and on a shared one it leaves out the time other
processes took the core (the wall-clock figures are reported too, under ``wall_clock``).
Sweep throughput and render rate are wall-clock (several processes, or the GL driver's threads).

What is measured (keys of :data:`KEYS`):

- ``bench_step_us`` / ``exo_step_us``: microseconds per physics step of MuJoCo's own loop,
  ``mj_step(m, d, nstep)`` with no callback and the motor commands held constant;
- ``bench_step_ctrl_us`` / ``exo_step_ctrl_us``: the same with the controllers in the control
  callback at the default rate (2 kHz, physics 10 kHz), stepping as :func:`seasim.runtime.simulate`
  does (:meth:`seasim.runtime.ControlLoop.step`); ``*_overhead_ratio`` their ratio;
  ``exo_realtime_factor`` simulated seconds per wall second with the controllers;
- ``ctrl_update_us_1`` / ``ctrl_update_us_6``: one complete control update at a sample instant
  (sensors -> force controller -> saturation -> ``d.ctrl`` -> log) on the bench (1 SEA) and the
  exo (6 SEAs), physics frozen;
- ``design_s``: CPU seconds to design the H-infinity force and impedance controllers
  (``design_force`` + ``design_impedance``, paper weights, 2 kHz, without their reports);
- ``sweep_runs_per_s_1`` / ``_2``, ``sweep_efficiency_2``: a 64-sample Monte Carlo of the
  ``step`` study (m, b, k uniform in [0.5, 1.5]) through :func:`seasim.sweep.run_many` with 1
  and 2 workers, pool start-up included; efficiency = (rate_2 / rate_1) / 2, median of 5
  interleaved pairs; ``extra`` has the share of the CPUs the sweep got and its CPU per run;
- ``render_fps_640x480``: off-screen frames per second of the bench scene at 640x480;
- ``cli_list_s``: wall seconds of ``python -m seasim.cli list`` in a fresh process (a first look).

Every part measures what its key names or raises: a failing design, exo model or controller
stops the benchmark instead of a stand-in being timed. Only the render frame rate is ``null``
(with a note) where the machine has no off-screen OpenGL.
"""

from __future__ import annotations

import os
import platform
import statistics
import time

import mujoco
import numpy as np

from ..errors import check
from ..model import names as N
from .env_bench import ENV_KEYS, env_figures
from .native_bench import NATIVE_KEYS, NATIVE_TARGETS, native_figures
from .task_bench import BENCH_RATE_HZ, STEP_N, cli_list_s, design_s, render_fps, sweep

__all__ = ["KEYS", "NATIVE_KEYS", "TARGETS", "run_benchmark", "BENCH_RATE_HZ"]

KEYS = (
    "bench_step_us",
    "bench_step_ctrl_us",
    "bench_overhead_ratio",
    "exo_step_us",
    "exo_step_ctrl_us",
    "exo_overhead_ratio",
    "exo_realtime_factor",
    "ctrl_update_us_1",
    "ctrl_update_us_6",
    "design_s",
    "sweep_runs_per_s_1",
    "sweep_runs_per_s_2",
    "sweep_efficiency_2",
    "render_fps_640x480",
    "cli_list_s",
    *ENV_KEYS,
)
"""The figures ``seasim bench --json`` prints, in order."""

TARGETS = {
    "exo_overhead_ratio": ("<=", 1.25),
    "bench_overhead_ratio": ("<=", 1.5),
    "sweep_efficiency_2": (">=", 0.9),
    "design_s": ("<=", 0.5),
    "cli_list_s": ("<=", 1.0),  # issue 31: `seasim list` in under a second
    "env_sea_force_steps_per_s": (">=", 2000.0),  # issue 27: env steps per CPU second at a 100 Hz policy
    "env_exo_assist_steps_per_s": (">=", 700.0),
    **NATIVE_TARGETS,
}
"""Issue 7's and issue 16's targets (checked by ``seasim bench``, never by unit tests)."""


def _force_controller(n: int, f_max, rate_hz: float, notes: list):
    """The H-infinity force law (paper weights, designed once per process) for ``n`` SEAs.

    A design that fails raises: the benchmark never measures another controller in its place.
    """
    from ..design.laws import force_law

    law = force_law("hinf", "paper", rate_hz)
    return law.runtime(n, f_max), f"H-infinity (paper weights, {law.ss.nstates} states)"


# --------------------------------------------------------------------------- physics
def _bench_setup():
    from ..rig.model import load_rig
    from ..runtime import SEAChannels

    m = load_rig()
    return m, SEAChannels.from_model(m)


def _exo_setup():
    """(model, channels, exo) of the shipped exo with its default person."""
    from ..exo.model.shipped import load_exo
    from ..runtime import SEAChannels

    m, exo = load_exo()
    return m, SEAChannels.from_model(m, names=exo.names, prefixes=exo.prefixes), exo


def _exo_controller(m, d, exo, channels, rate_hz, notes):
    """The exo's controller: joint impedance around the current pose with the force loop inside."""
    from ..exo.control.cascade import ExoController

    inner, label = _force_controller(channels.n, channels.f_max, rate_hz, notes)
    mujoco.mj_forward(m, d)
    q0 = np.array([d.sensor(p + N.JOINT_POS).data[0] for p in exo.prefixes])
    ctrl = ExoController(m, d, exo, inner, stiffness=50.0, damping=2.0, q_ref=q0, f_max=channels.f_max)
    return ctrl, {}, f"ExoController (joint impedance K = 50 N m/rad, B = 2 N m s/rad, inner {label})"


def _step_pair(m, channels, make_controller, chunk: int, repeats: int, rate_hz: float):
    """Interleaved (bare, controlled) chunks: medians of each and of the pairs' ratios."""
    from ..runtime import ControlLoop

    d_bare = mujoco.MjData(m)
    d_bare.ctrl[channels.motor_ids] = STEP_N  # the commands held constant, as after a step
    d = mujoco.MjData(m)
    controller, refs = make_controller(m, d)
    sps = round(1.0 / (rate_hz * m.opt.timestep))
    n_log = (repeats + 1) * chunk // sps + 2
    loop = ControlLoop(m, d, controller, channels, rate_hz, refs, n_log=n_log)
    bare, ctrl, wall = [], [], []
    cpu, clock = time.thread_time, time.perf_counter
    for r in range(repeats + 1):  # the first pair warms up and is dropped
        w, t = clock(), cpu()
        mujoco.mj_step(m, d_bare, chunk)
        tb, wb = cpu() - t, clock() - w
        with loop:
            w, t = clock(), cpu()
            loop.step(chunk)
            tc, wc = cpu() - t, clock() - w
        if r:
            bare.append(tb / chunk * 1e6)
            ctrl.append(tc / chunk * 1e6)
            wall.append((wb / chunk * 1e6, wc / chunk * 1e6))
    check(loop.updates == (repeats + 1) * chunk // sps, "bench", loop.updates, "one update per control period")
    ratio = statistics.median(c / b for b, c in zip(bare, ctrl))
    wall_fig = {
        "step_us": statistics.median(b for b, _ in wall),
        "step_ctrl_us": statistics.median(c for _, c in wall),
        "overhead_ratio": statistics.median(c / b for b, c in wall),
    }
    return statistics.median(bare), statistics.median(ctrl), ratio, wall_fig


def _update_us(m, channels, controller, refs, rate_hz: float, count: int) -> float:
    """Microseconds of one control update at a sample instant (physics frozen)."""
    from ..runtime import ControlLoop

    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    loop = ControlLoop(m, d, controller, channels, rate_hz, refs, n_log=count + 1)
    cb, period, t0 = loop._callback, 1.0 / rate_hz, d.time

    def noop(m_, d_):
        pass

    best = []
    for fn in (cb, noop):
        d.time = t0
        loop.reset()
        t = time.thread_time()
        for k in range(count):
            d.time = t0 + k * period
            fn(m, d)
        best.append(time.thread_time() - t)
        if fn is cb:
            check(loop.updates == count, "bench", loop.updates, "one update per call")
    return max(best[0] - best[1], 0.0) / count * 1e6


# --------------------------------------------------------------------------- design, sweep, render
def run_benchmark(quick: bool = False, progress=None) -> dict:
    """Measure every figure of :data:`KEYS` (``quick``: tiny sizes, for tests; the numbers then
    mean little). ``progress(message)`` is called before each part."""
    say = progress or (lambda message: None)
    notes: list[str] = []
    rate = BENCH_RATE_HZ
    out = dict.fromkeys(KEYS)
    chunk, repeats = (500, 2) if quick else (5000, 15)

    say("bench: physics with and without the controller")
    m, ch = _bench_setup()
    labels = {}

    def bench_ctrl(model, data):
        c, labels["bench"] = _force_controller(ch.n, ch.f_max, rate, notes)
        return c, {"F_ref": np.full(1, STEP_N)}

    wall = {}
    out["bench_step_us"], out["bench_step_ctrl_us"], out["bench_overhead_ratio"], wall["bench"] = _step_pair(
        m, ch, bench_ctrl, chunk, repeats, rate
    )
    notes.append(
        f"bench: fixed-load SEA bench, dt = {m.opt.timestep:g} s, "
        f"{mujoco.mjtIntegrator(m.opt.integrator).name.removeprefix('mjINT_')}, "
        f"{labels['bench']} at {rate:g} Hz, 10 N step"
    )
    ctrl1, _ = _force_controller(ch.n, ch.f_max, rate, notes)
    # at rest with F_ref = 0: the common, unsaturated path (frozen physics with an error would wind up)
    out["ctrl_update_us_1"] = _update_us(m, ch, ctrl1, {"F_ref": np.zeros(1)}, rate, 300 if quick else 20000)

    say("exo: physics with and without the controllers")
    m6, ch6, exo = _exo_setup()

    def exo_ctrl(model, data):
        c, refs, labels["exo"] = _exo_controller(model, data, exo, ch6, rate, notes)
        return c, refs

    ex_chunk, ex_rep = (200, 2) if quick else (2000, 11)
    out["exo_step_us"], out["exo_step_ctrl_us"], out["exo_overhead_ratio"], wall["exo"] = _step_pair(
        m6, ch6, exo_ctrl, ex_chunk, ex_rep, rate
    )
    out["exo_realtime_factor"] = m6.opt.timestep / (out["exo_step_ctrl_us"] * 1e-6)
    notes.append(
        f"exo: the shipped exo with the default person, {m6.nq} qpos, dt = {m6.opt.timestep:g} s, "
        f"{labels['exo']} at {rate:g} Hz"
    )
    ctrl6, _ = _force_controller(ch6.n, ch6.f_max, rate, notes)
    out["ctrl_update_us_6"] = _update_us(m6, ch6, ctrl6, {"F_ref": np.zeros(1)}, rate, 300 if quick else 20000)

    say("native: bare, Python and C control callbacks, interleaved")
    out.update(native_figures((m, ch), (m6, ch6, exo), _force_controller, _exo_controller, quick, notes))

    say("design")
    extra: dict = {}
    out["design_s"] = design_s(notes, 1 if quick else 5, extra)

    say("sweep: 1 and 2 workers")
    out["sweep_runs_per_s_1"], out["sweep_runs_per_s_2"], out["sweep_efficiency_2"] = sweep(
        4 if quick else 64, 0.05 if quick else 0.4, notes, extra, 1 if quick else 5, hinf=not quick
    )

    say("render")
    out["render_fps_640x480"] = render_fps(3 if quick else 60, notes)

    say("cli: seasim list in a fresh process")
    out["cli_list_s"] = cli_list_s(notes, 1 if quick else 5)

    say("gymnasium environments")
    out.update(env_figures(quick, notes, extra))

    targets = {}
    for key, (op, limit) in TARGETS.items():
        value = out[key]
        met = None if value is None else (value <= limit if op == "<=" else value >= limit)
        targets[key] = {"target": f"{op} {limit:g}", "value": value, "met": met}
    out["targets"] = targets
    out["wall_clock"] = wall
    out["extra"] = extra
    out["load_average"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    out["notes"] = notes
    out["quick"] = quick
    out["machine"] = {
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "cpus": os.cpu_count(),
        "platform": platform.platform(),
    }
    return out
