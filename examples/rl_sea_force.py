"""Random search on a linear policy for ``seasim/SEAForce-v0`` (docs/rl.md).

The policy is a = clip(W @ f, -1, 1) with the features f = (target / 100 N, F_l / 100 N, v_m / 0.1 m/s, 1);
W starts at zero (the force reference held at 0 N). Basic random search (Mania et al. 2018, "ARS V1"):
per iteration, one direction delta ~ N(0, I), the mean episode reward of W + s delta and W - s delta on
the same seeds, W += a s sign(R+ - R-) delta (a fixed step along the better side). Run: ``python examples/rl_sea_force.py``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import seasim.envs  # noqa: F401  (registers seasim/SEAForce-v0)

SEEDS = (0, 1, 2)


def features(obs: np.ndarray) -> np.ndarray:
    """The policy's features of an observation (target, F_l, v_m, bias), about unit size."""
    return np.array([obs[7] / 100.0, obs[0] / 100.0, obs[4] / 0.1, 1.0])


def mean_reward(env: gym.Env, W: np.ndarray, seeds=SEEDS) -> float:
    """Mean episode reward of the linear policy ``W`` over the episodes of ``seeds``."""
    total = 0.0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            a = np.clip(W @ features(obs), -1.0, 1.0).astype(np.float32)
            obs, r, term, trunc, _ = env.step(a[None])
            total += r
            done = term or trunc
    return total / len(seeds)


def random_search(env: gym.Env, iterations: int = 15, step: float = 0.5, noise: float = 0.3, seed: int = 0):
    """``(W, [mean reward per iteration])`` of basic random search from W = 0."""
    rng = np.random.default_rng(seed)
    W = np.zeros(4)
    history = [mean_reward(env, W)]
    for _ in range(iterations):
        delta = rng.standard_normal(4)
        r_plus, r_minus = mean_reward(env, W + noise * delta), mean_reward(env, W - noise * delta)
        W = W + step * noise * np.sign(r_plus - r_minus) * delta
        history.append(mean_reward(env, W))
    return W, history


if __name__ == "__main__":
    import argparse
    import json
    from pathlib import Path

    parser = argparse.ArgumentParser(description="random search on a linear policy for seasim/SEAForce-v0")
    parser.add_argument("--iterations", type=int, default=15, help="random-search iterations (default 15)")
    parser.add_argument("--out", type=Path, default=None, help="folder for history.json (optional)")
    args = parser.parse_args()
    env = gym.make("seasim/SEAForce-v0", episode_s=0.5)
    W, history = random_search(env, iterations=args.iterations)
    print(f"mean episode reward: initial {history[0]:.3f}, final {history[-1]:.3f}; W = {np.round(W, 3)}")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "history.json").write_text(json.dumps({"mean_reward": history, "W": W.tolist()}))
