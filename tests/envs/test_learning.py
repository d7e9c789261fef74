"""A learning smoke test: random search on a linear policy improves SEAForce-v0's mean episode reward."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

gym = pytest.importorskip("gymnasium")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "rl_sea_force.py"


def test_random_search_improves_by_a_third():
    spec = importlib.util.spec_from_file_location("rl_sea_force", EXAMPLE)
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    env = gym.make("seasim/SEAForce-v0", episode_s=0.5)
    W, history = ex.random_search(env)
    initial, final = history[0], history[-1]
    assert final > initial + abs(initial) / 3, (initial, final)  # the stated margin: 1/3 of the initial cost
    assert final == pytest.approx(ex.mean_reward(env, W))  # the same seeds, the same number
