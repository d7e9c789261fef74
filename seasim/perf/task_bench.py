"""``seasim bench``'s figures of the work around the physics: design, sweeps, rendering.

Each returns its seconds (or frames per second) and writes what it measured beside into ``extra`` /
``notes``; :func:`seasim.perf.benchmark.run_benchmark` calls them between its physics pairs.
"""

from __future__ import annotations

import os
import statistics
import time

import mujoco

from ..controllers.laws import SCENARIO_RATE_HZ

__all__ = ["cli_list_s", "design_s", "cpu_s", "sweep", "rows_differ", "render_fps", "BENCH_RATE_HZ", "STEP_N"]

BENCH_RATE_HZ = SCENARIO_RATE_HZ
"""Control rate of the benchmark runs, Hz (physics at 10 kHz; the scenarios' default too)."""
STEP_N = 10.0
"""Force step of the benchmark runs, N."""


def design_s(notes: list, repeats: int, extra: dict):
    """CPU seconds to design the force and the impedance controller (median of ``repeats``)."""
    from ..design import design_force, design_impedance
    from ..params import PAPER_SEA

    def timed(fn, **kw):
        t = time.thread_time()
        d = fn(PAPER_SEA, "paper", BENCH_RATE_HZ, analyse=False, **kw)
        return time.thread_time() - t, d

    force, imp, fixed = [], [], []
    for _ in range(repeats):
        tf, df = timed(design_force)
        ti, di = timed(design_impedance)
        force.append(tf)
        imp.append(ti)
        fixed.append(
            timed(design_force, order=df.k_discrete.nstates)[0]
            + timed(design_impedance, order=di.k_discrete.nstates)[0]
        )
    extra.update(
        {
            "design_force_s": statistics.median(force),
            "design_impedance_s": statistics.median(imp),
            "design_fixed_order_s": statistics.median(fixed),
        }
    )
    notes.append(
        "design_s: design_force + design_impedance (paper weights, 2 kHz, analyse=False: the "
        "controllers without their report), automatic order selection; design_fixed_order_s: the "
        "same with the order given (the order selection's re-analysis of each candidate is most of the time)"
    )
    return statistics.median(f + i for f, i in zip(force, imp))


def cli_list_s(notes: list, repeats: int) -> float:
    """Median wall seconds of ``python -m seasim.cli list`` in a fresh process (issue 31: a first
    look under 1 s), interpreter start-up and ``import seasim`` included."""
    import subprocess
    import sys
    from pathlib import Path

    root = str(Path(__file__).resolve().parents[2])  # the folder holding the seasim package
    env = dict(os.environ, PYTHONPATH=root + os.pathsep + os.environ.get("PYTHONPATH", ""))
    times = []
    for _ in range(repeats + 1):  # the first run warms the file cache and is dropped
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "seasim.cli", "list"], check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t)
    notes.append(f"cli_list_s: wall time of `python -m seasim.cli list`, median of {repeats}")
    return statistics.median(times[1:])


def cpu_s() -> float:
    """CPU seconds of this process and its finished children (pool workers are joined)."""
    import resource

    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def sweep(samples: int, duration_s: float, notes: list, extra: dict, repeats: int = 1, hinf: bool = True):
    from ..sweep import parse_spec, run_many, run_row

    controller = "pid"
    if hinf:
        from ..design.laws import force_law

        force_law("hinf", "paper", BENCH_RATE_HZ)  # designed here, inherited by the workers
        controller = "hinf"
    uniform = {"distribution": "uniform", "low": 0.5, "high": 1.5}
    spec = parse_spec(
        {
            "scenario": "step",
            "seed": 1,
            "samples": samples,
            "options": {"controller": controller, "duration_s": duration_s},
            "parameters": {"m": uniform, "b": uniform, "k": uniform},
        }
    )
    tasks = [(spec.scenario, {p: r[p] for p in spec.parameter_names}, spec.options, spec.metrics) for r in spec.rows()]
    run_row(tasks[0])  # imports and caches, before any fork
    pairs, results, acct = [], [], {1: [], 2: []}
    for _ in range(repeats):  # interleaved (1 worker, 2 workers) pairs
        rates = []
        for workers in (1, 2):
            c0, t = cpu_s(), time.perf_counter()
            results.append(run_many(run_row, tasks, workers=workers, progress=False))
            wall, cpu = time.perf_counter() - t, cpu_s() - c0
            rates.append(len(tasks) / wall)
            acct[workers].append((cpu / (workers * wall), cpu / len(tasks)))
        pairs.append(rates)
    for w in (1, 2):  # the share of its CPUs the sweep got, and the CPU seconds per run
        extra[f"sweep_cpu_share_{w}"] = statistics.median(a for a, _ in acct[w])
        extra[f"sweep_cpu_s_per_run_{w}"] = statistics.median(b for _, b in acct[w])
    if any(rows_differ(results[0], r) for r in results[1:]):
        notes.append("sweep: the rows with 1 and 2 workers differ (they must not)")
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if (cpus or 1) < 2:
        notes.append(f"sweep: this process may use {cpus} CPU: 2 workers cannot run in parallel")
    notes.append(
        f"sweep: {samples} runs of {duration_s:g} s simulated, step study with the "
        f"{'H-infinity law' if controller == 'hinf' else 'PID'}, m, b, k uniform in [0.5, 1.5]; "
        "extra.sweep_cpu_share_W is the share of its W CPUs the sweep's processes got (below 1: other "
        "processes had the cores), extra.sweep_cpu_s_per_run_W the CPU seconds per run; "
        "efficiency ~ (share_2 / share_1) * (cpu_per_run_1 / cpu_per_run_2)"
    )
    if repeats > 1:
        notes.append(f"sweep: medians of {repeats} interleaved (1 worker, 2 workers) pairs")
    return (
        statistics.median(p[0] for p in pairs),
        statistics.median(p[1] for p in pairs),
        statistics.median(p[1] / p[0] / 2 for p in pairs),
    )


def rows_differ(a: list, b: list) -> bool:
    import json

    return json.dumps(a, sort_keys=True) != json.dumps(b, sort_keys=True)


def render_fps(frames: int, notes: list):
    from ..rig.model import load_rig
    from ..viz.render import OffscreenRenderer

    m = load_rig(width=640, height=480)
    d = mujoco.MjData(m)
    try:
        r = OffscreenRenderer(m, 640, 480)
        render = r.render
    except Exception as exc:
        notes.append(
            f"render_fps_640x480: null: no off-screen OpenGL here ({type(exc).__name__}: {exc}; "
            f"MUJOCO_GL={os.environ.get('MUJOCO_GL')})"
        )
        return None
    try:
        d.ctrl[0] = STEP_N
        mujoco.mj_forward(m, d)
        render(d)  # first frame: context warm-up
        t = time.perf_counter()
        for _ in range(frames):
            mujoco.mj_step(m, d, 10)
            mujoco.mj_forward(m, d)
            render(d)
        fps = frames / (time.perf_counter() - t)
    finally:
        r.close()
    notes.append(f"render: bench scene, MUJOCO_GL={os.environ.get('MUJOCO_GL')}, one mj_forward per frame")
    return fps


# --------------------------------------------------------------------------- all
