"""Shipped files and configs built from YAML files plus Python overrides."""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Mapping, Optional

from . import _core
from ._errors import file_error, parameter_error

_PACKAGE = Path(__file__).absolute().parent


def data_path(*parts: str) -> str:
    """A file the package ships: ``data_path("maps", "scenario1.yaml")``, ``data_path("weights", ...)``,
    ``data_path("configs", "default.yaml")``. FileError when it is not there."""
    roots = {"maps": _PACKAGE / "data" / "maps", "weights": _PACKAGE / "weights", "configs": _PACKAGE / "configs"}
    if not parts or parts[0] not in roots:
        raise parameter_error("data_path", f"must start with one of {sorted(roots)}, got {parts!r}")
    path = roots[parts[0]].joinpath(*parts[1:])
    if not path.exists():
        raise file_error(str(path), "not shipped with the package")
    return str(path)


def shipped_map(name: str = "scenario1") -> str:
    """The YAML of a shipped map: scenario1, scenario2 or scenario3 (the paper's scenarios I-III)."""
    return data_path("maps", f"{name}.yaml")


def shipped_weights() -> str:
    """The shipped TD3 actor (safetensors)."""
    return data_path("weights", "td3_actor.safetensors")


def _yaml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_scalar(v) for v in value) + "]"
    if isinstance(value, (int, str)):
        return json.dumps(value)
    raise parameter_error("overrides", f"cannot write {value!r} ({type(value).__name__}) as YAML")


def _nested(items: Mapping[str, str]) -> dict:
    tree: dict = {}
    for key, text in items.items():
        parts = key.split(".")
        if len(parts) < 2 or not all(parts):
            raise parameter_error(key, 'overrides are named "section.key" (e.g. "loop.time_limit_s")')
        node = tree
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise parameter_error(key, "overrides a value with a section")
        node[parts[-1]] = text
    return tree


def _yaml_text(tree: dict, indent: int = 0) -> str:
    lines = []
    for key, value in tree.items():
        if isinstance(value, dict):
            lines.append(" " * indent + f"{key}:")
            lines.append(_yaml_text(value, indent + 2))
        else:
            lines.append(" " * indent + f"{key}: {value}")
    return "\n".join(lines)


def _overrides_yaml(overrides: Optional[Mapping[str, Any]]) -> Optional[str]:
    if not overrides:
        return None
    return _yaml_text(_nested({k: _yaml_scalar(v) for k, v in overrides.items()})) + "\n"


def exploration_config(path: Optional[os.PathLike | str] = None,
                       overrides: Optional[Mapping[str, Any]] = None) -> _core.ExplorationConfig:
    """The exploration defaults, then the YAML file at ``path``, then ``overrides``:
    ``{"heuristic.selector": "tour", "loop.time_limit_s": 600}``. Keys are configs/default.yaml's;
    a typo is a FormatError naming it."""
    return _core.ExplorationConfig.load(None if path is None else str(path), _overrides_yaml(overrides))


def training_config(path: Optional[os.PathLike | str] = None,
                    overrides: Optional[Mapping[str, Any]] = None) -> _core.TrainingConfig:
    """fhdrl_train's config: the shipped configs/td3.yaml unless ``path`` is given, then ``overrides``
    (e.g. ``{"reward.kind": "paper", "obstacles.count": 6}``)."""
    if path is None:
        path = data_path("configs", "td3.yaml")
    return _core.TrainingConfig.load(str(path), _overrides_yaml(overrides))


def config_to_yaml(config: _core.ExplorationConfig) -> str:
    """Every field of a config as YAML text that exploration_config(overrides=...) or a file reads back
    to the same config (used to ship a config to Dask workers)."""
    items = {key: (text if text != "" else "''") for key, text in config.fields()}
    return _yaml_text(_nested(items)) + "\n"
