"""The Gymnasium environments and the native vector env."""
from __future__ import annotations

import subprocess

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import fhdrl
from fhdrl.vector import LocalNavVectorEnv


def _rollout(env, seed: int, actions: np.ndarray):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            obs, _ = env.reset()
            out.append(obs)
    return out


def test_local_nav_passes_the_env_checker():
    env = gym.make("fhdrl/LocalNav-v0", dynamic_obstacles=2)
    check_env(env.unwrapped, skip_render_check=True)


def test_explore_passes_the_env_checker(scenario1):
    env = gym.make("fhdrl/Explore-v0", map=scenario1)
    check_env(env.unwrapped, skip_render_check=True)
    # Bounded from the map (scenario I: 140 x 110 cells at 0.05 m), so the checker has nothing to warn about.
    space = env.observation_space
    assert np.all(np.isfinite(space.high))
    cells = 140 * 110
    assert space.high[0].tolist() == pytest.approx([1.0, cells * 0.05 * np.sqrt(2.0), cells * 0.0025, 1.0, 1.0,
                                                    cells * 0.05], rel=1e-6)
    obs, _ = env.reset(seed=3)
    for _ in range(5):
        assert space.contains(obs)
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            break


def test_local_nav_is_seeded_like_fhdrl_train():
    env = fhdrl.envs.LocalNavEnv(dynamic_obstacles=6)
    _, info = env.reset(seed=7)
    assert info["episode_seed"] == fhdrl._core.training_episode_seed(7, 0)
    _, info = env.reset()
    assert info["episode_seed"] == fhdrl._core.training_episode_seed(7, 1)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(150, 2)).astype(np.float32)
    a, b = _rollout(env, 7, actions), _rollout(fhdrl.envs.LocalNavEnv(dynamic_obstacles=6), 7, actions)
    for x, y in zip(a, b):
        if isinstance(x, tuple):
            assert np.array_equal(x[0], y[0]) and x[1:] == y[1:]
        else:
            assert np.array_equal(x, y)


def test_reward_kind_argument_reaches_the_env():
    paper = fhdrl.envs.LocalNavEnv(reward_kind="paper")
    assert dict(paper.config.fields())["reward.kind"] == "paper"
    with pytest.raises(fhdrl.Error, match="reward.kind"):
        fhdrl.envs.LocalNavEnv(reward_kind="nonsense")


def test_vector_env_gives_the_transitions_of_single_envs():
    n, steps = 4, 120
    vec = LocalNavVectorEnv(n, dynamic_obstacles=6, threads=2)
    singles = [fhdrl.envs.LocalNavEnv(dynamic_obstacles=6) for _ in range(n)]
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, size=(steps, n, 2)).astype(np.float32)
    obs, _ = vec.reset(seed=10)
    single_obs = [e.reset(seed=10 + i)[0] for i, e in enumerate(singles)]
    assert np.array_equal(obs, np.stack(single_obs))
    pending = [False] * n
    for t in range(steps):
        obs, rewards, terminated, truncated, _ = vec.step(actions[t])
        for i, env in enumerate(singles):
            if pending[i]:  # NEXT_STEP autoreset: this step is the reset
                o, _ = env.reset()
                r, te, tr = 0.0, False, False
                pending[i] = False
            else:
                o, r, te, tr, _ = env.step(actions[t, i])
                pending[i] = te or tr
            assert np.array_equal(obs[i], o)
            assert rewards[i] == r and terminated[i] == te and truncated[i] == tr


def test_numpy_actor_exported_with_safetensors_drives_a_trial(scenario1, tmp_path):
    env = fhdrl.envs.LocalNavEnv()
    rng = np.random.default_rng(3)
    sizes = [env.observation_space.shape[0], 32, 2]
    weights = [rng.normal(0, 0.1, size=(sizes[i + 1], sizes[i])).astype(np.float32) for i in range(2)]
    biases = [np.zeros(sizes[i + 1], np.float32) for i in range(2)]
    path = fhdrl.export_actor(weights, biases, tmp_path / "actor.safetensors", env.actor_metadata())
    actor = fhdrl.load_weights(path)
    x = rng.uniform(0, 1, size=sizes[0]).astype(np.float32)
    expected = np.tanh(weights[1] @ np.maximum(weights[0] @ x + biases[0], 0) + biases[1])
    assert np.allclose(actor(x), expected, atol=1e-5)
    config = fhdrl.exploration_config(overrides={"heuristic.selector": "nf", "loop.time_limit_s": 20.0})
    grid = fhdrl.load_map(scenario1).grid
    trial = fhdrl.ExplorationTrial(grid, config, None, 1, "td3", path)
    trial.run()
    assert trial.result.end_reason in ("time_limit", "no_frontiers")


def test_exported_actor_loads_in_fhdrl_explore(scenario1, build_dir, tmp_path):
    env = fhdrl.envs.LocalNavEnv()
    sizes = [env.observation_space.shape[0], 16, 2]
    rng = np.random.default_rng(4)
    weights = [rng.normal(0, 0.1, size=(sizes[i + 1], sizes[i])).astype(np.float32) for i in range(2)]
    biases = [np.zeros(sizes[i + 1], np.float32) for i in range(2)]
    path = fhdrl.export_actor(weights, biases, tmp_path / "actor.safetensors", env.actor_metadata())
    done = subprocess.run([str(build_dir / "fhdrl_explore"), "--map", scenario1, "--controller", "td3", "--weights",
                           path, "--time-limit", "10", "--out", str(tmp_path / "run")], capture_output=True, text=True)
    assert done.returncode in (0, 2), done.stderr  # 2: not completed within 10 s, as expected of random weights
    assert (tmp_path / "run" / "summary.json").exists()


def test_random_policy_completes_explore_episodes(scenario1):
    env = fhdrl.envs.ExploreEnv(map=scenario1, candidates=4)
    rng = np.random.default_rng(5)
    for episode in range(2):
        obs, info = env.reset(seed=11) if episode == 0 else env.reset()
        assert obs.shape == (4, fhdrl._core.EXPLORE_FEATURES)
        total, steps, terminated, truncated = 0.0, 0, False, False
        while not (terminated or truncated):
            valid = int(obs[:, 0].sum())
            obs, reward, terminated, truncated, info = env.step(int(rng.integers(max(valid, 1))))
            total += reward
            steps += 1
        assert terminated and info["completed"], info
        assert info["exploration_rate"] >= 95.0
        # Reward sums to the explored area minus 0.1 per metre (the start's first scan is before step 0).
        assert total <= info["explored_m2"] and steps > 1


def test_explore_episode_is_deterministic(scenario1):
    def episode():
        env = fhdrl.envs.ExploreEnv(map=scenario1)
        env.reset(seed=3)
        infos = []
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step(1)
            infos.append((info["time_s"], info["distance_m"]))
        return infos
    assert episode() == episode()


def test_stepping_an_ended_or_unstarted_episode_is_an_error(scenario1):
    env = fhdrl.envs.LocalNavEnv()
    env.reset(seed=1)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.array([1.0, 0.0], np.float32))
        done = terminated or truncated
    with pytest.raises(fhdrl.Error, match="reset"):
        env.step(np.array([1.0, 0.0], np.float32))
    with pytest.raises(fhdrl.Error, match="reset"):
        fhdrl.envs.ExploreEnv(map=scenario1).step(0)
