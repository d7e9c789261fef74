"""Environment steps per second, for ``seasim bench`` (:mod:`seasim.perf.benchmark`).

:func:`steps_per_s` times one environment in this process: ``steps`` policy steps with seeded random
actions (episode resets included, as training pays for them), per CPU second of the calling thread
(the native callback runs in that thread) and per wall second. :func:`vector_speedup` is the wall-clock
rate of a :class:`gymnasium.vector.AsyncVectorEnv` with ``workers`` processes over the single
environment's wall rate, measured in the same call (both see the same machine load).
"""

from __future__ import annotations

import time
from typing import Any

import gymnasium as gym
import numpy as np

__all__ = ["steps_per_s", "vector_speedup", "bench_figures"]


def _run(env: gym.Env, steps: int) -> None:
    env.action_space.seed(0)
    env.reset(seed=0)
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            env.reset()


def steps_per_s(env_id: str, steps: int, **options: Any) -> tuple[float, float]:
    """``(steps per CPU second, steps per wall second)`` of ``gymnasium.make(env_id, **options)``."""
    env = gym.make(env_id, **options)
    try:
        _run(env, min(steps, 20))  # warm-up: designs, native build, first frames of the caches
        cpu, wall = time.thread_time(), time.perf_counter()
        _run(env, steps)
        cpu, wall = time.thread_time() - cpu, time.perf_counter() - wall
    finally:
        env.close()
    return steps / max(cpu, 1e-9), steps / max(wall, 1e-9)


def vector_speedup(env_id: str, steps: int, workers: int = 2, **options: Any) -> float:
    """Wall-clock env steps/s of ``workers`` asynchronous copies over one copy's, measured back to back."""
    single = steps_per_s(env_id, steps, **options)[1]
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make(env_id, **options)] * workers)
    try:
        envs.reset(seed=list(range(workers)))
        envs.action_space.seed(0)
        for _ in range(10):
            envs.step(envs.action_space.sample())
        wall = time.perf_counter()
        for _ in range(steps // workers):
            envs.step(envs.action_space.sample())
        wall = time.perf_counter() - wall
    finally:
        envs.close()
    return float((steps // workers) * workers / max(wall, 1e-9) / single) if np.isfinite(single) else float("nan")


def bench_figures(steps: int) -> tuple[dict, dict]:
    """``seasim bench``'s environment figures and their wall-clock companions (``extra``).

    ``env_sea_force_steps_per_s``, ``env_exo_assist_steps_per_s`` (per CPU second, ``steps`` and
    ``steps / 4`` policy steps) and ``env_sea_force_vector_speedup_2`` (2 workers).
    """
    sea_cpu, sea_wall = steps_per_s("seasim/SEAForce-v0", steps)
    exo_cpu, exo_wall = steps_per_s("seasim/ExoAssist-v0", max(steps // 4, 50))
    out = {
        "env_sea_force_steps_per_s": sea_cpu,
        "env_exo_assist_steps_per_s": exo_cpu,
        "env_sea_force_vector_speedup_2": vector_speedup("seasim/SEAForce-v0", steps),
    }
    return out, {"env_sea_force_steps_per_wall_s": sea_wall, "env_exo_assist_steps_per_wall_s": exo_wall}
