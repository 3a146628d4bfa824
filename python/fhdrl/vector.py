"""Native vector environments: n envs stepped in C++ on worker threads with the GIL released."""
from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _core
from .envs import _SEED_LIMIT, _training_config


class LocalNavVectorEnv(VectorEnv):
    """``num_envs`` copies of ``fhdrl/LocalNav-v0`` (same arguments) in one C++ object.

    Sub-env i reset with seed s_i gives the same transitions as ``LocalNavEnv().reset(seed=s_i)``
    followed by the same actions; ``reset(seed=s)`` seeds sub-env i with s + i (Gymnasium's rule).
    An episode that ends restarts at the env's next ``step`` (autoreset mode NEXT_STEP): that step
    returns the new episode's first observation with reward 0. ``threads`` 0: one per core.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int, config_path: Optional[Union[str, os.PathLike]] = None,
                 reward_kind: Optional[str] = None, dynamic_obstacles: Optional[int] = None,
                 overrides: Optional[Mapping[str, Any]] = None, threads: int = 0):
        self.config = _training_config(config_path, reward_kind, dynamic_obstacles, overrides)
        self._envs = _core.LocalNavVector(self.config, int(num_envs), int(threads))
        self.num_envs = self._envs.num_envs
        self.single_observation_space = spaces.Box(-1.0, 1.0, shape=(self._envs.obs_dim,), dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._np_random = None

    def reset(self, *, seed: Optional[Union[int, Sequence[int]]] = None, options: Optional[dict] = None):
        if seed is None:
            rng = np.random.default_rng()
            seeds = [int(s) for s in rng.integers(_SEED_LIMIT, size=self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
        obs = self._envs.reset(seeds)
        return obs, {}

    def step(self, actions):
        actions = np.ascontiguousarray(np.clip(np.asarray(actions, dtype=np.float32), -1.0, 1.0)
                                       .reshape(self.num_envs, 2))
        obs, rewards, terminated, truncated, outcomes = self._envs.step(actions)
        return (obs, rewards.astype(np.float64), terminated.astype(bool), truncated.astype(bool),
                {"outcome": np.asarray(outcomes, dtype=object)})

    @property
    def threads(self) -> int:
        return self._envs.threads
