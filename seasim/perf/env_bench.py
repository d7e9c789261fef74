"""``seasim bench``'s Gymnasium environment figures (:func:`seasim.envs.speed.bench_figures`), null without the rl extra."""

from __future__ import annotations

__all__ = ["ENV_KEYS", "env_figures"]

ENV_KEYS = ("env_sea_force_steps_per_s", "env_exo_assist_steps_per_s", "env_sea_force_vector_speedup_2")
"""The figures, in the order ``seasim bench --json`` prints them."""


def env_figures(quick: bool, notes: list, extra: dict) -> dict:
    """The environments' figures (:data:`ENV_KEYS`); their wall-clock rates go into ``extra``."""
    try:
        from ..envs.speed import bench_figures
    except ImportError as exc:  # gymnasium is not installed
        notes.append(f"environments not measured: {exc} (pip install -e '.[rl]')")
        return dict.fromkeys(ENV_KEYS)
    figures, walls = bench_figures(100 if quick else 2000)
    extra.update(walls)
    return figures
