"""seasim/ExoAssist-v0: the Gymnasium contract, determinism, randomisation, the vector env."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import seasim.envs  # noqa: E402,F401  (registers the environments)
from seasim.errors import SeasimError  # noqa: E402


def _rollout(env, seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(5)
    obs = [env.reset(seed=seed)[0]]
    for _ in range(n):
        obs.append(env.step(rng.uniform(-1, 1, 6).astype(np.float32))[0])
    return np.array(obs)


@pytest.fixture(scope="module")
def env():
    e = gym.make("seasim/ExoAssist-v0", cycles=0.25)
    yield e
    e.close()


def test_check_env(env):
    from gymnasium.utils.env_checker import check_env

    check_env(env.unwrapped, skip_render_check=True)


def test_same_seed_same_actions_bit_identical(env):
    a = _rollout(env, 4, 30)
    assert a.shape == (31, 38) and np.all(np.isfinite(a))
    assert np.array_equal(a, _rollout(env, 4, 30))


def test_episode_reward_and_bad_action(env):
    env.reset(seed=0)
    with pytest.raises(SeasimError, match="action"):
        env.step(np.full(6, np.nan))
    n, done = 0, False
    while not done:
        _, r, term, trunc, info = env.step(np.zeros(6))
        assert r <= 0.0 and not info["diverged"]
        done, n = term or trunc, n + 1
    assert trunc and n == 40 and info["human_torque_rms_Nm"] > 0


def test_randomized_sea():
    e = gym.make("seasim/ExoAssist-v0", cycles=0.1, randomize=True)
    _, info = e.reset(seed=1)
    assert info["scale"] != (1.0, 1.0, 1.0)
    for _ in range(16):
        obs, r, term, trunc, _ = e.step(np.zeros(6))
    assert np.all(np.isfinite(obs)) and not term


def test_async_vector_env_two_workers():
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make("seasim/ExoAssist-v0", cycles=0.1)] * 2)
    try:
        obs, _ = envs.reset(seed=[0, 1])
        for _ in range(20):
            obs, r, *_ = envs.step(envs.action_space.sample())
        assert obs.shape == (2, 38) and np.all(np.isfinite(obs))
    finally:
        envs.close()
