"""LocalNav-v0 throughput on one core: the native vector env, the single Python env, and a
pure-Python (numpy) loop of the same task for scale.

    taskset -c 1 python python/benchmarks/local_nav_throughput.py [--seconds 5] [--envs 16]

One step = one 0.2 s action (20 physics steps at 100 Hz, one 360-beam scan), 6 moving obstacles.
Prints steps per wall second of each and their ratios; random actions, fixed seeds.
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

import fhdrl
from fhdrl.envs import LocalNavEnv
from fhdrl.vector import LocalNavVectorEnv


def time_single(seconds: float) -> float:
    env = LocalNavEnv(dynamic_obstacles=6)
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for a in rng.uniform(-1, 1, size=(256, 2)).astype(np.float32):
            _, _, terminated, truncated, _ = env.step(a)
            steps += 1
            if terminated or truncated:
                env.reset()
    return steps / (time.perf_counter() - start)


def time_vector(seconds: float, n: int) -> float:
    env = LocalNavVectorEnv(n, dynamic_obstacles=6, threads=1)
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(rng.uniform(-1, 1, size=(n, 2)).astype(np.float32))
        steps += n
    return steps / (time.perf_counter() - start)


class PurePythonNav:
    """The same task in numpy: an 8 m walled room with boxes, a unicycle robot integrated at 100 Hz,
    6 discs bouncing at 0.3 m/s, a 360-beam 3.5 m lidar cast against segments and discs, 24 sectors."""

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)
        self.angles = np.linspace(0, 2 * math.pi, 360, endpoint=False)
        self.reset()

    def reset(self):
        r = self.rng
        walls = [((0, 0), (8, 0)), ((8, 0), (8, 8)), ((8, 8), (0, 8)), ((0, 8), (0, 0))]
        for _ in range(r.integers(2, 7)):
            x, y, s = r.uniform(1, 7), r.uniform(1, 7), r.uniform(0.3, 1.2)
            c = [(x, y), (x + s, y), (x + s, y + s), (x, y + s)]
            walls += [(c[i], c[(i + 1) % 4]) for i in range(4)]
        seg = np.array(walls, dtype=float)
        self.p, self.d = seg[:, 0], seg[:, 1] - seg[:, 0]
        self.discs = r.uniform(1, 7, size=(6, 2))
        self.disc_v = r.normal(size=(6, 2))
        self.disc_v *= 0.3 / np.linalg.norm(self.disc_v, axis=1, keepdims=True)
        self.pose = np.array([r.uniform(1, 7), r.uniform(1, 7), r.uniform(-math.pi, math.pi)])
        self.goal = r.uniform(1, 7, size=2)
        self.t = 0.0
        return self.observe()

    def scan(self):
        x, y, yaw = self.pose
        dirs = np.stack([np.cos(self.angles + yaw), np.sin(self.angles + yaw)], axis=1)
        # Ray-segment intersections (rays x segments).
        denom = dirs[:, None, 0] * self.d[None, :, 1] - dirs[:, None, 1] * self.d[None, :, 0]
        qp = self.p[None, :, :] - np.array([x, y])[None, None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (qp[..., 0] * self.d[None, :, 1] - qp[..., 1] * self.d[None, :, 0]) / denom
            u = (qp[..., 0] * dirs[:, None, 1] - qp[..., 1] * dirs[:, None, 0]) / denom
        t = np.where((t > 0) & (u >= 0) & (u <= 1), t, np.inf)
        ranges = t.min(axis=1)
        # Ray-disc intersections, radius 0.15 m.
        oc = self.discs[None, :, :] - np.array([x, y])[None, None, :]
        b = (oc * dirs[:, None, :]).sum(-1)
        disc = b * b - (oc * oc).sum(-1) + 0.15**2
        hit = np.where(disc >= 0, b - np.sqrt(np.maximum(disc, 0)), np.inf)
        hit = np.where(hit > 0, hit, np.inf)
        ranges = np.minimum(ranges, hit.min(axis=1))
        return np.where(ranges <= 3.5, ranges, np.inf)

    def observe(self):
        s = np.minimum(self.scan(), 3.5).reshape(24, 15).min(axis=1) / 3.5
        dx, dy = self.goal - self.pose[:2]
        return np.concatenate([s, [math.hypot(dx, dy) / 5, math.atan2(dy, dx) - self.pose[2], 0, 0]]).astype(np.float32)

    def step(self, action):
        v, w = (action[0] + 1) / 2 * 0.26, action[1] * 1.82
        for _ in range(20):
            self.pose += 0.01 * np.array([v * math.cos(self.pose[2]), v * math.sin(self.pose[2]), w])
            self.discs += 0.01 * self.disc_v
            out = (self.discs < 0.5) | (self.discs > 7.5)
            self.disc_v[out] *= -1
        self.t += 0.2
        obs = self.observe()
        done = obs[:24].min() * 3.5 < 0.22 or np.linalg.norm(self.goal - self.pose[:2]) < 0.3
        return obs, -0.01, done, self.t >= 60.0


def time_pure_python(seconds: float) -> float:
    env = PurePythonNav(1)
    rng = np.random.default_rng(0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, done, truncated = env.step(rng.uniform(-1, 1, size=2))
        steps += 1
        if done or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=5.0, help="wall seconds per measurement")
    parser.add_argument("--envs", type=int, default=16, help="sub-envs of the vector env")
    args = parser.parse_args()
    print(f"fhdrl {fhdrl.__version__}: LocalNav-v0, 6 dynamic obstacles, one step = 0.2 s; steps per wall second")
    pure = time_pure_python(args.seconds)
    single = time_single(args.seconds)
    vector = time_vector(args.seconds, args.envs)
    print(f"  pure-Python numpy loop    {pure:10.0f}  1.0x")
    print(f"  LocalNavEnv (single)      {single:10.0f}  {single / pure:.1f}x")
    print(f"  LocalNavVectorEnv({args.envs:2d}, 1 thread) {vector:6.0f}  {vector / pure:.1f}x")


if __name__ == "__main__":
    main()
