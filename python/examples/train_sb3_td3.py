"""Train a TD3 policy with Stable-Baselines3 on fhdrl/LocalNav-v0 and export its actor so that
``fhdrl_explore --controller td3 --weights ACTOR`` drives with it.

    .venv/bin/pip install "./python[sb3]"        # stable-baselines3, torch, safetensors
    .venv/bin/python python/examples/train_sb3_td3.py --steps 50000 --out weights/sb3_actor.safetensors

The network is SB3's TD3 MlpPolicy with net_arch [256, 256]: its actor (Linear-ReLU-Linear-ReLU-
Linear-Tanh) is exactly an fhdrl Mlp with activations relu,relu,tanh. The observation layout goes
into the file's metadata from the env (LocalNavEnv.actor_metadata()), so the controller builds the
same observation it was trained on.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import fhdrl
from fhdrl.envs import LocalNavEnv


def export(model, env: LocalNavEnv, path: str) -> str:
    import torch.nn as nn

    linears = [m for m in model.actor.mu if isinstance(m, nn.Linear)]
    weights = [m.weight.detach().cpu().numpy() for m in linears]
    biases = [m.bias.detach().cpu().numpy() for m in linears]
    meta = env.actor_metadata()
    meta["fhdrl.trained_with"] = "stable-baselines3 TD3 via fhdrl/LocalNav-v0"
    return fhdrl.export_actor(weights, biases, path, meta)


def evaluate(path: str, episodes: int, seed: int) -> dict:
    actor = fhdrl.load_weights(path)
    env = LocalNavEnv(dynamic_obstacles=0)
    outcomes = {}
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(actor(obs))
            done = terminated or truncated
        outcomes[info["outcome"]] = outcomes.get(info["outcome"], 0) + 1
    return outcomes


def main():
    from stable_baselines3 import TD3
    from stable_baselines3.common.noise import NormalActionNoise

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=50000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="sb3_actor.safetensors")
    parser.add_argument("--eval-episodes", type=int, default=50)
    args = parser.parse_args()

    env = LocalNavEnv(dynamic_obstacles=0)
    env.reset(seed=args.seed)
    model = TD3("MlpPolicy", env, policy_kwargs={"net_arch": [256, 256]}, learning_starts=5000, batch_size=128,
                action_noise=NormalActionNoise(np.zeros(2), 0.2 * np.ones(2)), seed=args.seed, verbose=0)
    start = time.perf_counter()
    model.learn(total_timesteps=args.steps, progress_bar=False)
    wall = time.perf_counter() - start
    path = export(model, env, args.out)
    print(f"{path}: {args.steps} steps in {wall:.0f} s ({args.steps / wall:.0f} steps/s)")
    print("evaluation (odd seeds, no moving obstacles):", evaluate(path, args.eval_episodes, 10_001))


if __name__ == "__main__":
    main()
