"""``seasim bench``'s native figures: the C control callback against the Python one and bare physics.

Measured in one run as interleaved triples per rig and rate: a chunk of bare ``mj_step`` (the
commands held), a chunk with the Python callback, a chunk with the native callback
(:mod:`seasim.native`), repeated; each ratio is the median over the repetitions of (controlled
chunk / the bare chunk of the same repetition), CPU time of the thread as in
:mod:`seasim.perf.benchmark`. Keys (``None`` with a note when no C compiler is found):

- ``native_bench_step_ctrl_us``, ``native_bench_overhead_ratio``: the rig (1 SEA, H-infinity
  force law) at 2 kHz; ``*_10khz``: at 10 kHz, with the Python path's ratio
  ``bench_overhead_ratio_10khz`` beside it;
- ``native_exo_step_ctrl_us``, ``native_exo_overhead_ratio``: the exo (joint impedance + six
  force loops) at 2 kHz; ``native_exo_overhead_ratio_10khz`` and ``exo_overhead_ratio_10khz`` (Python)
  at the exo scenarios' 10 kHz default; ``native_exo_realtime_factor_10khz``;
- ``native_trace_max_rel_diff``: the largest ``max |native - python| / max |python|`` over every
  column of a rig force run (0.2 s, 2 kHz, 10 N step) and an exo run (0.05 s, 10 kHz) made both
  ways with :func:`seasim.runtime.simulate`.
"""

from __future__ import annotations

import statistics
import time

import mujoco
import numpy as np

__all__ = ["NATIVE_KEYS", "NATIVE_TARGETS", "native_figures", "trace_max_rel_diff"]

NATIVE_KEYS = (
    "native_bench_step_ctrl_us",
    "native_bench_overhead_ratio",
    "bench_overhead_ratio_10khz",
    "native_bench_overhead_ratio_10khz",
    "native_exo_step_ctrl_us",
    "native_exo_overhead_ratio",
    "exo_overhead_ratio_10khz",
    "native_exo_overhead_ratio_10khz",
    "native_exo_realtime_factor_10khz",
    "native_trace_max_rel_diff",
)

NATIVE_TARGETS = {
    "native_bench_overhead_ratio": ("<=", 1.05),
    "native_exo_overhead_ratio_10khz": ("<=", 1.10),
    "native_trace_max_rel_diff": ("<=", 1e-12),
}
"""Issue 16's targets."""


def step_triples(m, channels, make_controller, chunk: int, repeats: int, rate_hz: float, step_n: float = 10.0):
    """Interleaved (bare, Python, native) chunks: ``{variant: (median us per step, median ratio to bare)}``."""
    from ..runtime import ControlLoop

    d_bare = mujoco.MjData(m)
    d_bare.ctrl[channels.motor_ids] = step_n
    sps = round(1.0 / (rate_hz * m.opt.timestep))
    loops = {}
    for native in ("off", "on"):
        d = mujoco.MjData(m)
        controller, refs = make_controller(m, d)
        loops[native] = ControlLoop(
            m, d, controller, channels, rate_hz, refs, n_log=(repeats + 1) * chunk // sps + 2, native=native
        )
    if loops["on"].native is None:
        raise RuntimeError(loops["on"].native_note)
    cpu = time.thread_time
    times = {"bare": [], "off": [], "on": []}
    for r in range(repeats + 1):  # the first triple warms up and is dropped
        t = cpu()
        mujoco.mj_step(m, d_bare, chunk)
        tb = cpu() - t
        row = {"bare": tb}
        for native, loop in loops.items():
            with loop:
                t = cpu()
                loop.step(chunk)
                row[native] = cpu() - t
        if r:
            for key, value in row.items():
                times[key].append(value / chunk * 1e6)
    for loop in loops.values():
        assert loop.updates == (repeats + 1) * chunk // sps, (loop.updates, loop.native_note)
    return {
        v: (statistics.median(times[v]), statistics.median(c / b for b, c in zip(times["bare"], times[v])))
        for v in ("bare", "off", "on")
    }


def trace_max_rel_diff(a, b) -> float:
    """``max |b - a| / max |a|`` over the columns of two traces (a column of zeros: its max |b - a|)."""
    worst = 0.0
    for name in a.columns:
        x, y = np.asarray(a[name], float), np.asarray(b[name], float)
        scale = float(np.max(np.abs(x))) if x.size else 0.0
        diff = float(np.max(np.abs(x - y))) if x.size else 0.0
        worst = max(worst, diff / scale if scale > 0 else diff)
    return worst


def native_figures(rig, exo_setup, force_controller, exo_controller, quick: bool, notes: list) -> dict:
    """The :data:`NATIVE_KEYS` figures (see module docstring); ``rig = (model, channels)``,
    ``exo_setup = (model, channels, exo)`` or None, the controller factories of :mod:`.benchmark`."""
    from ..native.callback import available
    from ..runtime import simulate

    out = dict.fromkeys(NATIVE_KEYS)
    why = available()
    if why is not None:
        notes.append(f"native_*: null: {why}")
        return out
    m, ch = rig
    chunk, repeats = (500, 2) if quick else (5000, 15)
    for rate, suffix in ((2000.0, ""), (10000.0, "_10khz")):

        def bench_ctrl(model, data, rate=rate):
            return force_controller(ch.n, ch.f_max, rate, notes)[0], {"F_ref": np.full(1, 10.0)}

        r = step_triples(m, ch, bench_ctrl, chunk, repeats, rate)
        if suffix:
            out["bench_overhead_ratio_10khz"], out["native_bench_overhead_ratio_10khz"] = r["off"][1], r["on"][1]
        else:
            out["native_bench_step_ctrl_us"], out["native_bench_overhead_ratio"] = r["on"]
    ref = np.r_[np.zeros(10), np.full(390, 10.0)]
    pair = [
        simulate(
            m, force_controller(ch.n, ch.f_max, 2000.0, notes)[0], 0.2, 2000.0, {"F_ref": ref}, channels=ch, native=nat
        )
        for nat in ("off", "on")
    ]
    worst = trace_max_rel_diff(*pair)
    if exo_setup is not None:
        m6, ch6, exo = exo_setup
        ex_chunk, ex_rep = (200, 2) if quick else (2000, 11)
        for rate, suffix in ((2000.0, ""), (10000.0, "_10khz")):

            def exo_ctrl(model, data, rate=rate):
                c, refs, _ = exo_controller(model, data, exo, ch6, rate, notes)
                return c, refs

            r = step_triples(m6, ch6, exo_ctrl, ex_chunk, ex_rep, rate)
            if suffix:
                out["exo_overhead_ratio_10khz"], out["native_exo_overhead_ratio_10khz"] = r["off"][1], r["on"][1]
                out["native_exo_realtime_factor_10khz"] = m6.opt.timestep / (r["on"][0] * 1e-6)
            else:
                out["native_exo_step_ctrl_us"], out["native_exo_overhead_ratio"] = r["on"]
        traces = []
        for nat in ("off", "on"):
            d = mujoco.MjData(m6)
            c, refs, _ = exo_controller(m6, d, exo, ch6, 10000.0, notes)
            traces.append(simulate(m6, c, 0.05, 10000.0, refs, channels=ch6, data=d, native=nat))
        worst = max(worst, trace_max_rel_diff(*traces))
        notes.append(
            "native: interleaved (bare, Python, native) chunks; the exo at 2 kHz and 10 kHz with the "
            "joint impedance + force-loop cascade of exo_* "
        )
    out["native_trace_max_rel_diff"] = worst
    notes.append(
        "native_trace_max_rel_diff: rig H-infinity force run (0.2 s, 2 kHz) and exo run (0.05 s, 10 kHz), "
        "Python vs native callback, max over columns of max|diff| / max|python|"
    )
    return out
