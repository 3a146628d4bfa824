"""Gymnasium environments, registered on ``import fhdrl``:

- ``fhdrl/LocalNav-v0`` (:class:`LocalNavEnv`): the TD3 local-navigation task exactly as
  ``fhdrl_train`` trains it (its NavEnv, observation builder, action scaling, reward kinds,
  termination and obstacles, from configs/td3.yaml).
- ``fhdrl/Explore-v0`` (:class:`ExploreEnv`): one exploration trial per episode; each step chooses
  one of the K nearest reachable frontiers and the controller drives until the next selection.
"""
from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core
from ._errors import parameter_error
from .config import exploration_config, shipped_map, training_config

_SEED_LIMIT = 2**63


def _training_config(config_path, reward_kind, dynamic_obstacles, overrides) -> _core.TrainingConfig:
    merged = dict(overrides or {})
    if reward_kind is not None:
        merged["reward.kind"] = reward_kind
    if dynamic_obstacles is not None:
        merged["obstacles.count"] = int(dynamic_obstacles)
    return training_config(config_path, merged)


class LocalNavEnv(gym.Env):
    """Point-goal navigation of the simulated Turtlebot3 waffle_pi among boxes and moving obstacles.

    Observation: float32 (obs_dim,), PolicyObservation's layout (min-pooled lidar sectors scaled by
    the range, goal distance and bearing, last command). Action: 2 floats in [-1, 1] (linear and
    angular speed, scaled to the robot's limits as fhdrl_train does), one per 0.2 s lidar period.

    ``reset(seed=s)`` restarts the episode stream: episode k after it is fhdrl_train's training episode
    k of a run seeded s (``training_episode_seed(s, k)``). ``config_path`` defaults to the shipped
    configs/td3.yaml; ``reward_kind`` and ``dynamic_obstacles`` override its reward.kind and
    obstacles.count; ``overrides`` any other key ("section.key": value).
    """

    metadata = {"render_modes": []}

    def __init__(self, config_path: Optional[Union[str, os.PathLike]] = None, reward_kind: Optional[str] = None,
                 dynamic_obstacles: Optional[int] = None, overrides: Optional[Mapping[str, Any]] = None):
        super().__init__()
        self.config = _training_config(config_path, reward_kind, dynamic_obstacles, overrides)
        self._env = _core.LocalNav(self.config)
        self._stream: Optional[int] = None
        self._episode = 0
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(self._env.obs_dim,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        if seed is not None:
            self._stream, self._episode = int(seed), 0
        elif self._stream is None:
            self._stream, self._episode = int(self.np_random.integers(_SEED_LIMIT)), 0
        episode_seed = _core.training_episode_seed(self._stream, self._episode)
        self._episode += 1
        obs = self._env.reset(episode_seed)
        return obs, {"episode_seed": episode_seed}

    def step(self, action):
        action = np.clip(np.asarray(action, dtype=np.float32).reshape(2), -1.0, 1.0)
        obs, reward, terminated, truncated, outcome = self._env.step(np.ascontiguousarray(action))
        return obs, float(reward), bool(terminated), bool(truncated), {"outcome": outcome}

    def actor_metadata(self) -> dict:
        """The metadata an actor trained here must carry (see :func:`fhdrl.export_actor`)."""
        return dict(self._env.actor_metadata())

    @property
    def core(self) -> _core.LocalNav:
        """The C++ env: goal, pose, elapsed, world (the arena)."""
        return self._env


class ExploreEnv(gym.Env):
    """One exploration trial per episode; the agent is the frontier selector.

    Each step is one of the loop's frontier selections (every reselect_period_s of simulated time,
    and whenever a goal ends): the observation describes the K nearest reachable, not blacklisted
    frontiers by path distance, one row each — (valid, path_distance_m, gain_m2, D, O, length_m),
    rows past the candidates zero — and the action k picks the k-th (past the last valid one: the
    last valid one). The loop's own rules still apply (hysteresis, blacklisting, termination), and
    the classical or TD3 controller drives there. Reward = newly explored area (m²) − cost_per_metre
    × metres travelled. ``terminated`` when the trial completes, ``truncated`` at its time limit;
    ``info`` carries the trial's metrics. Episode k after ``reset(seed=s)`` runs trial seed s + k.
    """

    metadata = {"render_modes": []}

    def __init__(self, map: Optional[Union[str, os.PathLike]] = None, candidates: int = 8,
                 controller: str = "classical", weights: str = "", cost_per_metre: float = 0.1,
                 config: Optional[_core.ExplorationConfig] = None, overrides: Optional[Mapping[str, Any]] = None):
        super().__init__()
        self.map_path = str(map) if map is not None else shipped_map("scenario1")
        self.ground_truth = _core.load_map(self.map_path).grid
        self.config = config if config is not None else exploration_config(overrides=overrides)
        self.candidates, self.controller, self.weights = int(candidates), controller, weights
        if self.candidates < 1:
            raise parameter_error("candidates", f"must be >= 1, got {candidates}")
        self.cost_per_metre = float(cost_per_metre)
        # Finite bounds from the map: no path on the grid is longer than every cell crossed
        # diagonally, no gain larger than the map, no frontier longer than its cells; D and O are in [0, 1].
        g = self.ground_truth.geometry
        cells, res = float(g.width) * float(g.height), float(g.resolution)
        row_high = np.array([1.0, cells * res * np.sqrt(2.0), cells * res * res, 1.0, 1.0, cells * res],
                            dtype=np.float32)
        self.observation_space = spaces.Box(np.zeros((self.candidates, _core.EXPLORE_FEATURES), dtype=np.float32),
                                            np.tile(row_high, (self.candidates, 1)), dtype=np.float32)
        self.action_space = spaces.Discrete(self.candidates)
        self._session: Optional[_core.ExploreSession] = None
        self._stream: Optional[int] = None
        self._episode = 0

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        if seed is not None:
            self._stream, self._episode = int(seed), 0
        elif self._stream is None:
            self._stream, self._episode = int(self.np_random.integers(2**31)), 0
        trial_seed = self._stream + self._episode
        self._episode += 1
        self._session = None  # ends the previous trial's thread first
        self._session = _core.ExploreSession(self.ground_truth, self.config, trial_seed, self.controller,
                                             self.weights, self.candidates)
        return self._session.features(), self._info(trial_seed)

    def step(self, action):
        if self._session is None:
            raise _core.Error("ExploreEnv.step: call reset() first")
        trial = self._session.trial
        area, distance = self._session.explored_m2, trial.distance
        self._session.choose(int(action))
        reward = (self._session.explored_m2 - area) - self.cost_per_metre * (trial.distance - distance)
        finished = self._session.finished
        completed = finished and trial.result.completed
        return (self._session.features(), float(reward), bool(completed), bool(finished and not completed),
                self._info())

    def _info(self, trial_seed: Optional[int] = None) -> dict:
        trial = self._session.trial
        r = trial.result
        info = {"time_s": trial.time, "distance_m": trial.distance, "exploration_rate": trial.exploration_rate,
                "completed": r.completed, "end_reason": r.end_reason, "collisions": r.collisions,
                "goals": r.goals, "explored_m2": self._session.explored_m2}
        if trial_seed is not None:
            info["trial_seed"] = trial_seed
        return info

    @property
    def trial(self) -> _core.ExplorationTrial:
        """The running trial (its map, costmap, frontiers, goal and plan)."""
        return self._session.trial

    def close(self):
        self._session = None


gym.register(id="fhdrl/LocalNav-v0", entry_point="fhdrl.envs:LocalNavEnv")
gym.register(id="fhdrl/Explore-v0", entry_point="fhdrl.envs:ExploreEnv")
