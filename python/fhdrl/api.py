"""Friendly entry points over the bindings: poses from tuples, one-call selection and trials, and
exporting an actor (e.g. trained in PyTorch) that fhdrl_explore --controller td3 loads."""
from __future__ import annotations

import os
from typing import Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from ._errors import parameter_error
from .config import exploration_config

PoseLike = Union[_core.Pose2, Sequence[float]]


def as_pose(pose: PoseLike) -> _core.Pose2:
    """A Pose2 from a Pose2 or (x, y[, yaw]) in the map frame (metres, radians)."""
    if isinstance(pose, _core.Pose2):
        return pose
    values = [float(v) for v in pose]
    if len(values) not in (2, 3) or not all(np.isfinite(values)):
        raise parameter_error("pose", f"must be finite (x, y) or (x, y, yaw), got {pose!r}")
    return _core.Pose2(*values)


def _grid(map_or_grid: Union[str, os.PathLike, _core.OccupancyGrid, _core.LoadedMap]) -> _core.OccupancyGrid:
    if isinstance(map_or_grid, _core.OccupancyGrid):
        return map_or_grid
    if isinstance(map_or_grid, _core.LoadedMap):
        return map_or_grid.grid
    return _core.load_map(str(map_or_grid)).grid


def select(map: Union[str, os.PathLike, _core.OccupancyGrid, _core.LoadedMap], pose: PoseLike,
           selector: str = "fh", config: Optional[_core.ExplorationConfig] = None,
           costmap: Optional[_core.Costmap] = None) -> _core.SelectResult:
    """Frontiers of ``map`` (a YAML path or a grid) seen from ``pose``, scored by ``selector`` (any of
    ``selector_names()``) with the config's heuristic, detector and inflation: what fhdrl_frontiers
    prints. ``result.frontiers[i]`` has ``result.scores[i]``; ``result.chosen`` is the goal's index."""
    config = config if config is not None else exploration_config()
    return _core.Selector(selector, config).select(_grid(map), as_pose(pose), costmap)


def run_trial(map: Union[str, os.PathLike, _core.OccupancyGrid, _core.LoadedMap], selector: str = "fh",
              controller: str = "classical", seed: int = 1, config: Optional[_core.ExplorationConfig] = None,
              overrides: Optional[Mapping[str, object]] = None, start: Optional[PoseLike] = None,
              weights: str = "") -> _core.ExplorationTrial:
    """Runs one exploration trial to its end (the GIL is released) and returns it: ``trial.result``
    holds the metrics, ``trial.explored`` the robot's map. The same seed gives the same trial."""
    if config is None:
        config = exploration_config(overrides={"heuristic.selector": selector, **(overrides or {})})
    else:
        config.selector = selector
    trial = _core.ExplorationTrial(_grid(map), config, None if start is None else as_pose(start), seed, controller,
                                   weights)
    trial.run()
    return trial


def export_actor(weights: Sequence[np.ndarray], biases: Sequence[np.ndarray], path: Union[str, os.PathLike],
                 metadata: Mapping[str, str], activations: Optional[Sequence[str]] = None) -> str:
    """Writes an actor as fhdrl loads it: ``weights[i]`` of shape (out, in) and ``biases[i]`` (out,)
    (PyTorch's nn.Linear layout) to safetensors with tensor names ``layers.<i>.weight/bias`` and the
    architecture plus ``metadata`` (the observation layout: ``LocalNavEnv.actor_metadata()``) in
    ``__metadata__``. Activations default to relu for hidden layers and tanh for the output.
    Needs the ``safetensors`` package; checks the file by loading it back."""
    from safetensors.numpy import save_file

    if len(weights) != len(biases) or not weights:
        raise parameter_error("weights", "need one bias per weight matrix, at least one layer")
    sizes = [int(weights[0].shape[1])] + [int(w.shape[0]) for w in weights]
    for i, (w, b) in enumerate(zip(weights, biases)):
        if w.ndim != 2 or w.shape[1] != sizes[i] or b.shape != (w.shape[0],):
            raise parameter_error(f"layers.{i}", f"weight {w.shape} and bias {b.shape} do not chain from {sizes[i]} inputs")
    acts = list(activations) if activations is not None else ["relu"] * (len(weights) - 1) + ["tanh"]
    tensors = {}
    for i, (w, b) in enumerate(zip(weights, biases)):
        tensors[f"layers.{i}.weight"] = np.ascontiguousarray(w, dtype=np.float32)
        tensors[f"layers.{i}.bias"] = np.ascontiguousarray(b, dtype=np.float32)
    meta = {str(k): str(v) for k, v in metadata.items()}
    meta.update({"fhdrl.layer_sizes": ",".join(map(str, sizes)), "fhdrl.activations": ",".join(acts)})
    path = str(path)
    tmp = path + ".tmp"
    save_file(tensors, tmp, metadata=meta)
    try:
        _core.load_weights(tmp)
    except Exception:
        os.remove(tmp)
        raise
    os.replace(tmp, path)
    return path
