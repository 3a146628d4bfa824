"""fhdrl: frontier exploration of unknown 2D worlds, from Python.

The C++ library (maps, frontiers, selectors, the Box2D simulator, exploration trials, the TD3
navigation env, the benchmark runner) through nanobind, with Gymnasium environments registered on
import (``fhdrl/LocalNav-v0``, ``fhdrl/Explore-v0``) and benchmarks that scale out on Dask
(:mod:`fhdrl.bench`).

Frames follow REP-103 (x forward, y left, yaw counter-clockwise); distances are metres, angles
radians. Grids are numpy views without copies: ``grid.data[y, x]`` is cell (x, y), row 0 is the
row at the map origin (the *bottom* of the map image: flip with ``numpy.flipud`` to show it like
the PGM file).
"""
from __future__ import annotations

from ._core import (  # noqa: F401  (the public C++ surface)
    Actor,
    Costmap,
    Error,
    ExplorationConfig,
    ExplorationTrial,
    FileError,
    FormatError,
    Frontier,
    FrontierScore,
    GridGeometry,
    IncrementalFrontierDetector,
    InflationConfig,
    LaserScan,
    LoadedMap,
    MapMetadata,
    MapMode,
    OccupancyGrid,
    ParameterError,
    Pose2,
    SelectResult,
    Selection,
    Selector,
    Simulation,
    TrainingConfig,
    TrialResult,
    Twist,
    controller_names,
    default_start_pose,
    inflate,
    load_map,
    load_weights,
    save_map,
    selector_names,
)
from .config import (  # noqa: F401
    config_to_yaml,
    data_path,
    exploration_config,
    shipped_map,
    shipped_weights,
    training_config,
)
from .api import as_pose, export_actor, run_trial, select  # noqa: F401
from . import envs  # noqa: E402  (registers the Gymnasium environments)
from . import bench, vector  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "Actor",
    "Costmap",
    "Error",
    "ExplorationConfig",
    "ExplorationTrial",
    "FileError",
    "FormatError",
    "Frontier",
    "FrontierScore",
    "GridGeometry",
    "IncrementalFrontierDetector",
    "InflationConfig",
    "LaserScan",
    "LoadedMap",
    "MapMetadata",
    "MapMode",
    "OccupancyGrid",
    "ParameterError",
    "Pose2",
    "SelectResult",
    "Selection",
    "Selector",
    "Simulation",
    "TrainingConfig",
    "TrialResult",
    "Twist",
    "controller_names",
    "default_start_pose",
    "inflate",
    "load_map",
    "load_weights",
    "save_map",
    "selector_names",
    "config_to_yaml",
    "data_path",
    "exploration_config",
    "shipped_map",
    "shipped_weights",
    "training_config",
    "as_pose",
    "export_actor",
    "run_trial",
    "select",
    "bench",
    "envs",
    "vector",
]
