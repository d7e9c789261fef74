"""seasim/SEAForce-v0: the Gymnasium contract, determinism, bad actions, divergence, the vector env."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import seasim.envs  # noqa: E402,F401  (registers the environments)
from seasim.errors import SeasimError  # noqa: E402


def _rollout(env, seed: int, n: int, action_seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(action_seed)
    obs = [env.reset(seed=seed)[0]]
    for _ in range(n):
        o, *_ = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        obs.append(o)
    return np.array(obs)


def test_check_env():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("seasim/SEAForce-v0", episode_s=0.5)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_same_seed_same_actions_bit_identical():
    a = gym.make("seasim/SEAForce-v0", episode_s=1.0)
    b = gym.make("seasim/SEAForce-v0", episode_s=1.0)
    oa, ob = _rollout(a, 7, 60), _rollout(b, 7, 60)
    assert np.array_equal(oa, ob)
    assert np.array_equal(oa, _rollout(a, 7, 60))  # reset() forgets everything
    assert not np.array_equal(oa, _rollout(a, 8, 60))  # another seed, another target


def test_native_and_python_paths_agree():
    on = gym.make("seasim/SEAForce-v0", native="auto", episode_s=0.5)
    off = gym.make("seasim/SEAForce-v0", native="off", episode_s=0.5)
    np.testing.assert_allclose(_rollout(on, 3, 40), _rollout(off, 3, 40), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("mode", ["force_ref", "motor"])
def test_modes_and_randomisation_run(mode):
    env = gym.make("seasim/SEAForce-v0", action_mode=mode, randomize=True, episode_s=0.2, controller="pid")
    obs, info = env.reset(seed=2)
    assert all(0.5 <= s <= 1.5 for s in info["scale"]) and info["scale"] != (1.0, 1.0, 1.0)
    done, n = False, 0
    while not done:
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs)) and r <= 0.0
        done, n = term or trunc, n + 1
    assert n == 20 and trunc and not term


def test_bad_actions():
    env = gym.make("seasim/SEAForce-v0", episode_s=0.2)
    env.reset(seed=0)
    with pytest.raises(SeasimError, match="action"):
        env.step(np.array([np.nan]))
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([1.0, 2.0]))
    _, _, _, _, info = env.step(np.array([7.0]))
    assert info["action_clipped"]


def test_divergence_ends_the_episode():
    env = gym.make("seasim/SEAForce-v0", episode_s=0.2)
    env.reset(seed=0)
    env.unwrapped.stepper.data.qvel[:] = np.nan  # a blown-up state
    obs, r, term, trunc, info = env.step(np.zeros(1))
    assert term and not trunc and info["diverged"] and info["reason"]
    assert np.all(np.isfinite(obs)) and np.isfinite(r)
    with pytest.raises(SeasimError, match="reset"):
        env.step(np.zeros(1))
    env.reset(seed=0)  # and the next episode runs
    assert np.isfinite(env.step(np.zeros(1))[1])


def test_async_vector_env_two_workers():
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make("seasim/SEAForce-v0", episode_s=0.2)] * 2)
    try:
        obs, _ = envs.reset(seed=[0, 1])
        assert obs.shape == (2, 8)
        for _ in range(25):  # past the end of an episode: autoreset
            obs, r, term, trunc, _ = envs.step(envs.action_space.sample())
        assert np.all(np.isfinite(obs)) and r.shape == (2,)
    finally:
        envs.close()


def test_rgb_array_frame():
    env = gym.make("seasim/SEAForce-v0", episode_s=0.2, render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    before = env.unwrapped.stepper.data.qpos.copy()
    try:
        frame = env.render()
    except SeasimError as exc:  # no off-screen OpenGL here
        pytest.skip(str(exc))
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 0
    assert np.array_equal(before, env.unwrapped.stepper.data.qpos)
    env.close()
